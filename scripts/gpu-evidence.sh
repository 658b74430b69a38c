#!/usr/bin/env bash
# Hardware evidence from the kit that scripts/gpu-kit.sh packs: runs workloads with
# `--runtime dawn --hardware-gpu` on a linux-x64 machine that has a GPU driver and nothing else
# (no Node, no Chromium, no registry), and writes the bundles packed and compressed into $OUT.
#   bash scripts/gpu-evidence.sh [manifest-or-folder...]   (default: every workload in the kit)
# Environment: GPU_KIT (the kit file), OUT (default out/gpu-evidence), VK_DRIVER_FILES or
# VK_ICD_FILENAMES (a Vulkan driver of your choosing; otherwise the NVIDIA driver's).
# Needs bash, coreutils, tar, and xz or python3 (its lzma); dpkg-deb where no Vulkan loader is installed.
set -uo pipefail
cd "$(dirname "$0")/.."
kit="${GPU_KIT:-out/gpu-kit/render-evidence-gpu-kit.tar.xz}"
out="${OUT:-out/gpu-evidence}"
mkdir -p "$out"
out=$(cd "$out" && pwd)
log="$out/gpu-evidence.log"
: >"$log"
say() { echo "gpu-evidence: $*" | tee -a "$log" >&2; }
fail() { say "$*"; exit 2; }
[ -f "$kit" ] || fail "no kit at $kit: build it with scripts/gpu-kit.sh and carry it"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# xz where it is installed, else Python's lzma (a CUDA image may have only Python).
has_lzma() { command -v python3 >/dev/null && python3 -c 'import lzma' 2>/dev/null; }
unxz_to() {
  if command -v xz >/dev/null; then xz -dc "$1"
  elif has_lzma; then python3 -c 'import lzma, shutil, sys; shutil.copyfileobj(lzma.open(sys.argv[1]), sys.stdout.buffer)' "$1"
  else return 1; fi
}
xz_from_stdin() {
  if command -v xz >/dev/null; then xz -6 -T0
  elif has_lzma; then python3 -c 'import lzma, shutil, sys; shutil.copyfileobj(sys.stdin.buffer, lzma.open(sys.stdout.buffer, "wb", preset=6))'
  else return 1; fi
}
unxz_to "$kit" | tar -C "$work" -x || fail "could not unpack $kit (needs xz or python3 with lzma)"
say "kit: $(tr '\n' ';' <"$work/KIT.txt")"

# The Vulkan loader: the system's, else the kit's Debian package unpacked into the work folder.
if ldconfig -p 2>/dev/null | grep -q 'libvulkan\.so\.1'; then
  say "Vulkan loader: the system's"
else
  command -v dpkg-deb >/dev/null || fail "no Vulkan loader installed and no dpkg-deb to unpack the kit's"
  for deb in "$work"/vulkan/*.deb; do dpkg-deb -x "$deb" "$work/vulkan/root"; done
  loader_dir=$(dirname "$(find "$work/vulkan/root" -name 'libvulkan.so.1*' | head -n 1)")
  export LD_LIBRARY_PATH="$loader_dir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
  say "Vulkan loader: $(ls "$work"/vulkan/*.deb | xargs -n1 basename) in $loader_dir"
fi

# The driver: one named by the caller, else the NVIDIA ICD the driver installed, else one written for its library.
if [ -n "${VK_DRIVER_FILES:-}${VK_ICD_FILENAMES:-}" ]; then
  say "Vulkan driver: as given (VK_DRIVER_FILES=${VK_DRIVER_FILES:-} VK_ICD_FILENAMES=${VK_ICD_FILENAMES:-})"
else
  icd=""
  for d in /usr/share/vulkan/icd.d /etc/vulkan/icd.d /usr/local/nvidia/share/vulkan/icd.d /usr/local/share/vulkan/icd.d; do
    [ -f "$d/nvidia_icd.json" ] && { icd="$d/nvidia_icd.json"; break; }
  done
  if [ -z "$icd" ]; then
    lib=$(ldconfig -p 2>/dev/null | awk '/libGLX_nvidia\.so\.0/ {print $NF; exit}')
    [ -n "$lib" ] || lib=$(ls /usr/local/nvidia/lib64/libGLX_nvidia.so.0 /usr/lib/x86_64-linux-gnu/libGLX_nvidia.so.0 2>/dev/null | head -n 1)
    [ -n "$lib" ] || fail "no Vulkan driver: no nvidia_icd.json and no libGLX_nvidia.so.0 (set VK_DRIVER_FILES to another driver's ICD)"
    icd="$work/nvidia_icd.json"
    printf '{"file_format_version": "1.0.0", "ICD": {"library_path": "%s", "api_version": "1.3.0"}}\n' "$lib" >"$icd"
  fi
  export VK_DRIVER_FILES="$icd" VK_ICD_FILENAMES="$icd"
  say "Vulkan driver: $icd"
fi
# Container images keep the driver's libraries here, not always where ldconfig looks.
[ -d /usr/local/nvidia/lib64 ] && export LD_LIBRARY_PATH="/usr/local/nvidia/lib64${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
if command -v nvidia-smi >/dev/null; then
  nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv >"$out/nvidia-smi.csv" 2>&1 || true
fi

# Run. Relative manifest paths are the kit's (workloads/...) when the kit has them.
args=()
for a in "$@"; do
  if [ -e "$work/$a" ] && [ "${a#/}" = "$a" ]; then args+=("$work/$a"); else args+=("$(realpath "$a")"); fi
done
[ ${#args[@]} -gt 0 ] || args=("$work/workloads")
export RENDER_EVIDENCE_REFERENCE_CACHE="$work/reference-cache"
"$work/bin/node" "$work/dist/kit/cli.js" run "${args[@]}" --out "$work/bundles" --runtime dawn --hardware-gpu 2>&1 | tee -a "$log"
code=${PIPESTATUS[0]}
say "render-evidence run exited $code"
cp "$work/bundles/summary.md" "$out/summary.md" 2>/dev/null || true

# The device tool returns at most 8 files of 16 MiB: one compressed tar, split when it is larger.
rm -f "$out"/bundles.tar.xz*
tar -C "$work" -cf - bundles | xz_from_stdin >"$out/bundles.tar.xz" || fail "could not compress the bundles (needs xz or python3 with lzma)"
if [ "$(stat -c %s "$out/bundles.tar.xz")" -gt $((16 * 1048576)) ]; then
  split -b 15M -d "$out/bundles.tar.xz" "$out/bundles.tar.xz." && rm "$out/bundles.tar.xz"
fi
files=$(ls "$out" | wc -l)
[ "$files" -le 8 ] || say "$files files in $OUT: the device tool returns 8 at most; run fewer workloads per call"
bytes=$(cat "$out"/bundles.tar.xz* | wc -c)
[ "$bytes" -le $((60 * 1048576)) ] || say "the bundles are $bytes bytes compressed: the device tool returns 64 MiB at most; run fewer workloads per call"
say "bundles: $(cd "$out" && ls bundles.tar.xz* | tr '\n' ' ')(cat bundles.tar.xz* | xz -dc | tar -x)"
exit "$code"
