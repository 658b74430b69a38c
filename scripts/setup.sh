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
  # TypeScript build (its SQLite amalgamation is one compile unit, one core for most of it).
  # SQLite and the binding are two units: node-gyp's make runs them on all cores (JOBS=max).
  # Unoptimised (-O0, appended after gyp's -O3, so it wins) they build beside the TypeScript build on
  # 2 cores in 29 s, against 41 s at -O1 (the amalgamation alone: 61 s at gyp's -O3). The store runs
  # a handful of indexed queries per job, far from SQLite's speed; the container image keeps -O3.
  npm rebuild esbuild msgpackr-extract webgpu --no-audit --no-fund
  JOBS=max CFLAGS="${CFLAGS:-} -O0" CXXFLAGS="${CXXFLAGS:-} -O0" npm rebuild better-sqlite3 --no-audit --no-fund &
  native=$!
  npm run build --silent
  wait "$native"
else
  npm run build --silent
fi
