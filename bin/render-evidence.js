#!/usr/bin/env node
import '../dist/server/cli/cli.js';
