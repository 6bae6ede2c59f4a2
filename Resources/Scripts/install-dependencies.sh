#!/usr/bin/env bash
# Installs every Debian 12 package the project needs to build, test and run.
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config
  libinsighttoolkit5-dev libfftw3-dev  # ITK 5.2 (its FFT module links FFTW)
  libvtk9-dev libx11-dev libglew-dev  # VTK 9.1 and the targets its CMake config asks for
  libeigen3-dev
  libopencv-dev                   # OpenCV 4.6: DIS/Farneback flow, video I/O
  libtorch-dev                    # LibTorch 1.13 (CPU)
  libjemalloc-dev                 # allocator that keeps LibTorch's freed tensors for reuse
  libopenblas0-openmp             # optimised BLAS for LibTorch's matrix products (the default is the reference BLAS)
  libpugixml-dev                  # module descriptions
  zlib1g-dev                      # inflating compressed PLUS sequences to read them frame by frame
  libopenigtlink-dev              # OpenIGTLink 1.11: live frames from a PLUS server, results to Slicer
  libgloo-dev                     # Gloo headers of LibTorch's c10d ProcessGroupGloo: data-parallel training
  libgtest-dev libgmock-dev libbenchmark-dev
)

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -eq 0 ]; then
  echo "All ${#packages[@]} dependencies are installed."
  exit 0
fi
echo "Installing: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
