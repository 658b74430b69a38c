#!/usr/bin/env bash
# Builds dist/ (the server, type-checked with the tests) and the page bundles (the page, type-checked
# with the unit tests of its modules, tests/unit/page). The two TypeScript projects share
# nothing to build, so they are checked side by side.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=node_modules/.bin
"$bin/tsc" -b tsconfig.json &
server=$!
"$bin/tsc" -b renderer-page/tsconfig.json
wait "$server"
"$bin/esbuild" renderer-page/src/harness.ts --bundle --format=esm --target=es2022 --external:three --external:three/* \
  --outfile=renderer-page/dist/harness.js --log-level=warning
"$bin/esbuild" renderer-page/src/dawn-page.ts --bundle --platform=node --format=esm --target=node20 --external:three \
  --external:three/* --external:webgpu --outfile=renderer-page/dist/dawn-page.js --log-level=warning
node dist/schemas/export-json-schema.js
