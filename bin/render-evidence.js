#!/usr/bin/env node
import { cli } from '../dist/server/cli/cli.js';

process.exitCode = await cli(process.argv.slice(2));
