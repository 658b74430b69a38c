# The scaled-out service: one API tier, Redis (BullMQ), and N render workers sharing one bundle volume.
#   docker compose up --build --scale worker=3
# A named volume is shared by containers on one Docker host; for workers on several hosts, back
# `bundles` with a shared filesystem (NFS, CephFS, ...) mounted at the same path everywhere.
services:
  redis:
    image: redis:7-bookworm
    # The append-only file, fsynced on every write: a job is on disk before its 202.
    command: ["redis-server", "--appendonly", "yes", "--appendfsync", "always"]
    volumes: ["redis:/data"]
    healthcheck:
      test: ["CMD", "redis-cli", "ping"]
      interval: 5s

  api:
    build: .
    command: ["node", "bin/render-evidence.js", "serve", "--no-worker"]
    environment:
      RENDER_EVIDENCE_QUEUE: redis://redis:6379
      RENDER_EVIDENCE_BUNDLES: /bundles
    ports: ["8080:8080"]
    volumes: ["data:/data", "bundles:/bundles"]
    depends_on:
      redis: { condition: service_healthy }

  worker:
    build: .
    # No HTTP: claims jobs, drives its own Chromium, writes bundles to /bundles, heartbeats into Redis.
    command: ["node", "bin/render-evidence.js", "worker"]
    healthcheck: { disable: true }
    environment:
      RENDER_EVIDENCE_QUEUE: redis://redis:6379
      RENDER_EVIDENCE_BUNDLES: /bundles
      # Real GPUs: set RENDER_EVIDENCE_GPU=hardware and give the container one (NVIDIA Container
      # Toolkit, graphics capability), e.g. uncomment the `deploy` block. One worker per GPU.
      # RENDER_EVIDENCE_GPU: hardware
      # NVIDIA_DRIVER_CAPABILITIES: graphics,compute,utility
    # deploy:
    #   resources:
    #     reservations:
    #       devices: [{ driver: nvidia, count: 1, capabilities: [gpu] }]
    volumes: ["bundles:/bundles"]
    # A drained worker gets 8 s (RENDER_EVIDENCE_SHUTDOWN_GRACE_MS) before its job is released.
    stop_grace_period: 10s
    depends_on:
      redis: { condition: service_healthy }

volumes:
  redis:
  data:
  bundles:
