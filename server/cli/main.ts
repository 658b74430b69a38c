import { cli } from './cli.js';

// The executable entry (bin/render-evidence.js, the GPU kit's bundle): the exit code is the command's.
process.exitCode = await cli(process.argv.slice(2));
