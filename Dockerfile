# render-evidence service or worker: Debian, Debian's chromium (SwiftShader WebGPU built in), non-root.
# libvulkan1 lets a worker use a real GPU the container runtime exposes (RENDER_EVIDENCE_GPU=hardware).
FROM node:20-bookworm-slim

# tini as PID 1: it reaps the Chromium helpers orphaned when a browser crashes (node would leave them
# as zombies) and forwards SIGTERM to the service, which then shuts down gracefully.
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends chromium ca-certificates tini libvulkan1 \
 && rm -rf /var/lib/apt/lists/*

WORKDIR /app
COPY package.json package-lock.json ./
RUN npm ci --no-audit --no-fund
COPY . .
RUN npm run build && npm prune --omit=dev

# Chromium keeps its sandbox because the service does not run as root (it needs user namespaces in
# the container; /healthz reports `sandboxed`). Its per-launch profile folders go under /tmp.
RUN useradd --create-home --uid 10001 render && mkdir -p /data /bundles && chown render /data /bundles
USER render
# `docker stop` waits 10 s before SIGKILL: the running job gets 8 s to finish, else it is requeued.
ENV HOST=0.0.0.0 PORT=8080 RENDER_EVIDENCE_DATA=/data CHROME_PATH=/usr/bin/chromium RENDER_EVIDENCE_SHUTDOWN_GRACE_MS=8000
VOLUME /data
EXPOSE 8080
HEALTHCHECK --interval=30s --timeout=5s --start-period=20s \
  CMD node -e "fetch('http://127.0.0.1:8080/healthz').then(r => process.exit(r.ok ? 0 : 1), () => process.exit(1))"
ENTRYPOINT ["/usr/bin/tini", "--"]
CMD ["node", "bin/render-evidence.js", "serve"]
