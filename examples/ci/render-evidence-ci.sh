#!/usr/bin/env bash
# Render evidence in any CI system: install Debian's chromium, run the workloads (a static HTML report,
# results.json, junit.xml and summary.md beside the bundles), compare with the server's approved
# baselines, upload the bundles so the dashboard's history covers this run, and fail the job on a
# failed or regressed gate. Keep $OUT as the job's artifact.
#
#   WORKLOADS               manifest file or folder (default: workloads)
#   OUT                     output folder (default: evidence)
#   RENDER_EVIDENCE_SERVER  a running service (http://host:8080); unset: no baseline, no upload
#   RENDER_EVIDENCE_TOKEN   the service's write token, if it has one
#   RENDER_EVIDENCE         how to call the tool (default: npx --no-install render-evidence)
set -uo pipefail

WORKLOADS="${WORKLOADS:-workloads}"
OUT="${OUT:-evidence}"
read -r -a tool <<< "${RENDER_EVIDENCE:-npx --no-install render-evidence}"

# 1. Chromium: Debian's package, unless CHROME_PATH names one already there.
if [ -z "${CHROME_PATH:-}" ] && ! command -v chromium > /dev/null; then
  apt-get update && apt-get install -y --no-install-recommends chromium || exit 2
fi

# 2. Run, compared with the approved baselines when there is a server.
baseline=()
if [ -n "${RENDER_EVIDENCE_SERVER:-}" ]; then baseline=(--baseline "$RENDER_EVIDENCE_SERVER"); fi
"${tool[@]}" run "$WORKLOADS" --out "$OUT" --report html "${baseline[@]}"
status=$?

# 3. Upload whatever was measured, failed gates included: history shows failures too.
if [ -n "${RENDER_EVIDENCE_SERVER:-}" ]; then
  "${tool[@]}" upload "$OUT" --server "$RENDER_EVIDENCE_SERVER" || echo "upload failed: the run's result stands" >&2
fi

# 4. The run decides the job: 0 pass, 1 a gate failed, 2 not measured, 3 a gate regressed.
exit "$status"
