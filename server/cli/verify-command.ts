import { verifyFolder } from '../run/calibration-bundle.js';
import { EXIT } from './exit-codes.js';
import { defineSubcommand } from './subcommand.js';

export const verifySubcommand = defineSubcommand({
  name: 'verify',
  summary: 're-hash and re-validate bundles (and calibration folders) against their envelopes',
  positionals: { usage: '<bundle-dir>...', min: 1, missing: 'needs at least one bundle or calibration folder to verify' },
  flags: {},
  async run({ positionals }) {
    let bad = 0;
    for (const dir of positionals) {
      const r = await verifyFolder(dir);
      process.stdout.write(r.ok ? `${dir}: verified\n` : `${dir}: CORRUPT\n${r.problems.map((p) => `  ${p}`).join('\n')}\n`);
      if (!r.ok) bad++;
    }
    return bad > 0 ? EXIT.failed : EXIT.ok;
  },
});
