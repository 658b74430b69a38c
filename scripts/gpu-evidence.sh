#!/usr/bin/env bash
# Hardware evidence: run every workload on a real GPU and write the bundles to $OUT.
# Needs node, the built project (scripts/setup.sh), a Chromium and an NVIDIA Vulkan driver.
# The Vulkan loader can travel as Debian packages in .gl/ (unpacked into / here).
set -uo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-out/gpu-evidence}"
mkdir -p "$out"

if [ -d .gl ] && ls .gl/*.deb >/dev/null 2>&1; then
  for f in .gl/*.deb; do dpkg -x "$f" /; done
  ldconfig
fi
if ! ldconfig -p | grep -q libvulkan; then echo "gpu-evidence: no Vulkan loader (libvulkan) found" | tee "$out/gpu-evidence.log"; exit 2; fi
nvidia_icd=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
if [ -f "$nvidia_icd" ]; then
  export VK_DRIVER_FILES="$nvidia_icd" __EGL_VENDOR_LIBRARY_FILENAMES=/usr/local/nvidia/share/glvnd/egl_vendor.d/10_nvidia.json
fi
command -v node >/dev/null || { echo "gpu-evidence: node is not installed" | tee "$out/gpu-evidence.log"; exit 2; }
[ -x "${CHROME_PATH:-/usr/bin/chromium}" ] || { echo "gpu-evidence: no Chromium at ${CHROME_PATH:-/usr/bin/chromium}" | tee "$out/gpu-evidence.log"; exit 2; }
[ -f dist/server/cli/cli.js ] || { echo "gpu-evidence: run scripts/setup.sh first" | tee "$out/gpu-evidence.log"; exit 2; }

nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv >"$out/nvidia-smi.csv" 2>&1 || true
node bin/render-evidence.js run workloads --out "$out/bundles" --hardware-gpu 2>&1 | tee "$out/gpu-evidence.log"
code=${PIPESTATUS[0]}
# Bundles are folders; the device tool returns files two levels deep at most: pack them.
tar -C "$out" -czf "$out/bundles.tar.gz" bundles && rm -rf "$out/bundles"
exit "$code"
