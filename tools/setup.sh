#!/usr/bin/env bash
# Installs every system dependency of celkit from Debian 12 packages (run as root, or it uses sudo).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools glslang-tools
  libglm-dev libglfw3-dev libeigen3-dev libstb-dev libpng-dev
  nlohmann-json3-dev libcli11-dev libtinyexr-dev libboost-graph-dev
  libgtest-dev libgmock-dev
  libimgui-dev xvfb xauth
  libpotrace-dev
  # clang and its libFuzzer runtime: the fuzz preset (tools/fuzz.sh), which CI smoke-runs
  clang libclang-rt-14-dev
  # the Python module (python/) and its tests against scipy.ndimage (Debian's /usr/bin/python3)
  pybind11-dev python3-dev python3-numpy python3-scipy
  # librsvg's rsvg-convert: the reference renderer of the SVG seam test (optional in CMake)
  librsvg2-bin
  # yardstick of `celkit bench distance` and `bench filters` (optional in CMake; 9 packages, ~35 MB, and
  # CI then builds the OpenCV code paths of the benches)
  libopencv-imgproc-dev
  # SHA-256 of the farm manifest (OpenSSL's libcrypto); a single-node Slurm for the farm test (issue 25)
  libssl-dev slurm-wlm munge
)

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${packages[@]}"
