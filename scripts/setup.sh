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
  npm ci --ignore-scripts --no-audit --no-fund
  # The packages' install scripts, run as npm ci would have: the build needs esbuild's; better-sqlite3
  # compiles from source when its prebuilt binary cannot be fetched, so it builds beside the
  # TypeScript build (its SQLite amalgamation is one compile unit, one core for half a minute).
  # SQLite and the binding are two units: node-gyp's make runs them on all cores (JOBS=max). At -O1
  # (appended after gyp's -O3, so it wins) the amalgamation compiles in half the time (61 s to 31 s
  # on 2 cores); the store runs a handful of indexed queries per job, far from its speed.
  npm rebuild esbuild msgpackr-extract webgpu --no-audit --no-fund
  JOBS=max CFLAGS="${CFLAGS:-} -O1" CXXFLAGS="${CXXFLAGS:-} -O1" npm rebuild better-sqlite3 --no-audit --no-fund &
  native=$!
  npm run build --silent
  wait "$native"
else
  npm run build --silent
fi
