#!/usr/bin/env bash
# Builds dist/ (the server, type-checked) and the page bundles. The two TypeScript projects share
# nothing to build, so they are checked side by side (a clean build: 29 s one after the other, 21 s
# together on two cores).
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
