#!/usr/bin/env bash
# A kernel variant for benchmarks: cuda/sph.cu compiled with extra nvcc flags (e.g.
# -DFORCES_MIN_BLOCKS_3D=9) into a fat binary, as build.rs compiles the embedded kernels (PTX for
# compute_90, then sm_90 code and that PTX in one fat binary). No GPU needed.
#
#   scripts/gpu-variant.sh OUT.fatbin [NVCC_FLAGS...]
#
# A run loads it instead of the embedded kernels with SPHYRNA_GPU_MODULE=OUT.fatbin (the
# start-up line names it; OUT.fatbin.entries, written beside it, must match the binary's
# kernel parameters), so one binary times several variants (scripts/bench-gpu-ab.sh with
# wrappers that set it). nvcc: $NVCC, else .cuda/ (scripts/install-cuda.sh), else PATH.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/gpu-variant.sh OUT.fatbin [NVCC_FLAGS...]}
shift
nvcc=${NVCC:-}
[[ -z $nvcc && -x .cuda/nvidia/cu13/bin/nvcc ]] && nvcc=.cuda/nvidia/cu13/bin/nvcc
nvcc=${nvcc:-nvcc}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$nvcc" -ptx -arch=compute_90 -O3 -std=c++17 -Icuda "$@" cuda/sph.cu -o "$tmp/sph.ptx"
"$nvcc" -fatbin -gencode 'arch=compute_90,code=[sm_90,compute_90]' "$tmp/sph.ptx" -o "$tmp/sph.fatbin"
# The kernels' parameter declarations, which sphyrna checks against its own before it loads
# the variant (SPHYRNA_GPU_MODULE).
awk '/\.entry /{on=1} on{print} on&&/\)/{on=0}' "$tmp/sph.ptx" >"$out.entries"
mv "$tmp/sph.fatbin" "$out"
echo "$out: cuda/sph.cu with $* ($(stat -c %s "$out") bytes; $(grep -c '\.entry ' "$out.entries") kernels)"
