# Render evidence on every pull request: copy to .github/workflows/render-evidence.yml.
# Needs a running render-evidence service (repository variable RENDER_EVIDENCE_SERVER) and its
# write token (secret RENDER_EVIDENCE_TOKEN); without them the job still runs, reports and fails
# on a failed gate, with no baseline comparison and no upload.
name: render-evidence
on:
  pull_request:
  push:
    branches: [main]

jobs:
  evidence:
    runs-on: ubuntu-24.04
    container: node:20-bookworm   # Debian, so Debian's chromium
    env:
      # The package as npm installs it: a git URL (github:OWNER/render-evidence#TAG builds it on install),
      # a tarball made with `npm pack`, or a registry name.
      RENDER_EVIDENCE_PACKAGE: ${{ vars.RENDER_EVIDENCE_PACKAGE || 'render-evidence' }}
      RENDER_EVIDENCE_SERVER: ${{ vars.RENDER_EVIDENCE_SERVER }}
      RENDER_EVIDENCE_TOKEN: ${{ secrets.RENDER_EVIDENCE_TOKEN }}
    steps:
      - uses: actions/checkout@v4

      - name: Install Debian chromium
        run: apt-get update && apt-get install -y --no-install-recommends chromium

      - name: Install render-evidence
        run: npm install --no-save "$RENDER_EVIDENCE_PACKAGE"

      # Failed gates become annotations on the manifest files, and the summary fills the job summary page.
      - name: Run workloads
        id: run
        run: |
          set +e
          baseline=()
          if [ -n "$RENDER_EVIDENCE_SERVER" ]; then baseline=(--baseline "$RENDER_EVIDENCE_SERVER"); fi
          npx --no-install render-evidence run workloads --out evidence --report html "${baseline[@]}"
          echo "status=$?" >> "$GITHUB_OUTPUT"

      - name: Keep the evidence and the HTML report
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: render-evidence
          path: evidence/

      - name: Upload bundles to the server
        if: always() && env.RENDER_EVIDENCE_SERVER != ''
        run: npx --no-install render-evidence upload evidence --server "$RENDER_EVIDENCE_SERVER"

      # 1: a gate failed, 2: not measured, 3: a gate regressed against the approved baseline.
      - name: Fail on a failed or regressed gate
        if: always()
        run: exit "${{ steps.run.outputs.status }}"
