# Render evidence for this project's own TSL material: copy to .github/workflows/render-evidence.yml
# and the example folder into the repository. Fails the job when a gate fails or the workload could
# not be measured (exit codes as `render-evidence --help` lists them).
name: render-evidence
on:
  pull_request:
  push:
    branches: [main]

jobs:
  own-graph:
    runs-on: ubuntu-24.04
    container: node:20-bookworm   # Debian, so Debian's chromium
    env:
      RENDER_EVIDENCE_PACKAGE: ${{ vars.RENDER_EVIDENCE_PACKAGE || 'render-evidence' }}
    steps:
      - uses: actions/checkout@v4

      - name: Install Debian chromium
        run: apt-get update && apt-get install -y --no-install-recommends chromium

      - name: Install render-evidence
        run: npm install --no-save "$RENDER_EVIDENCE_PACKAGE"

      - name: Run the material's workload
        run: npx --no-install render-evidence run examples/own-graph/manifest.json --out evidence --report html

      # The run's preview of the frame, to approve as the new golden image when a change is intended.
      - name: Keep the evidence and the HTML report
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: render-evidence
          path: evidence/
