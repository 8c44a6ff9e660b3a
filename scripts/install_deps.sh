#!/usr/bin/env bash
# Installs skylut's build and test dependencies from Debian 12 packages. Idempotent and quick
# when everything is present: apt-get runs only if a package is missing.
set -euo pipefail
packages=(
  cmake ninja-build g++ pkg-config git python3
  nlohmann-json3-dev libcli11-dev libglm-dev
  libopenexr-dev libopenimageio-dev openimageio-tools
  ocl-icd-opencl-dev opencl-headers pocl-opencl-icd clinfo
  glslang-dev glslang-tools spirv-tools
  libvulkan-dev mesa-vulkan-drivers vulkan-tools
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-15 libclang-common-15-dev  # .ci/fuzz.sh: clang and its libFuzzer runtime
  libglfw3-dev libimgui-dev libstb-dev libgl-dev xvfb  # skylut view (tools/viewer/) and its display tests
  chromium  # the WebGL2 example's browser test (examples/webgl/, CTest label web)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present" >&2
  exit 0
fi
echo "install_deps: installing ${missing[*]}" >&2
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
