#!/usr/bin/env bash
# Installs what is missing on a fresh Debian machine with Node 20, then builds:
# Debian chromium (when CHROME_PATH is absent), Debian redis-server (the BullMQ backend's tests
# start their own on 127.0.0.1), the npm packages from the lock file, and dist/.
set -euo pipefail
cd "$(dirname "$0")/.."

node_major=$(node -p 'process.versions.node.split(".")[0]' 2>/dev/null || echo 0)
if [ "$node_major" -lt 20 ]; then
  echo "setup: Node.js 20 or newer is required (found ${node_major})" >&2
  exit 1
fi

chrome="${CHROME_PATH:-/usr/bin/chromium}"
missing=()
if [ ! -x "$chrome" ]; then missing+=(chromium); fi
if ! command -v redis-server >/dev/null 2>&1; then missing+=(redis-server); fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian ${missing[*]}" >&2
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if [ ! -d node_modules ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  # Cached packages are used as they are (the lock file's integrity hashes still check them); only
  # what the cache lacks is fetched. Revalidating every one cost 2-5 s more.
  npm ci --ignore-scripts --no-audit --no-fund --prefer-offline
  # The install scripts the build and the tests need, run as npm ci would have. The store's SQLite
  # (libsql) is a prebuilt binary from the registry: nothing compiles here.
  npm rebuild esbuild msgpackr-extract webgpu --no-audit --no-fund
fi
npm run build --silent
