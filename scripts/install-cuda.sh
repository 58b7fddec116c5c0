#!/usr/bin/env bash
# Installs nvcc 13.0 from PyPI into .cuda/ (git-ignored), where build.rs finds it. Needs
# python3 with pip; no GPU needed (build.rs compiles the kernels to sm_90 machine code and
# compute_90 PTX, which the driver compiles for other cards).
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ -x .cuda/nvidia/cu13/bin/nvcc ]]; then
  echo "nvcc already in .cuda/nvidia/cu13/bin"
  exit 0
fi
python3 -m pip install --quiet --target .cuda "nvidia-cuda-nvcc==13.0.*" "nvidia-nvvm==13.0.*" \
  "nvidia-cuda-crt==13.0.*" "nvidia-cuda-runtime==13.0.*"
.cuda/nvidia/cu13/bin/nvcc --version | tail -1
