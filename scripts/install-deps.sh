#!/usr/bin/env bash
# Installs the Debian 12 packages libtofu needs, only those missing.
# Called by `make deps` (and so by `make demo` and `make test`).
set -euo pipefail

packages=(
  cmake g++ make pkg-config     # the build
  libeigen3-dev                 # linear algebra inside the library
  libccd-dev                    # convex-hull tools
  nlohmann-json3-dev            # device configs and scene files
  libgtest-dev                  # C++ tests
  libbenchmark-dev              # bench/
  libbullet-dev                 # bench/: the peer engine (Bullet soft bodies)
  libhdf5-dev                   # recordings and checkpoints (TOFU_WITH_HDF5)
  libosmesa6-dev libpng-dev     # off-screen pictures (TOFU_WITH_OSMESA)
  libgif-dev                    # scene movies, animated GIF (TOFU_WITH_GIF)
  python3-h5py python3-matplotlib python3-numpy   # tests reading recordings, paper figures
  python3-venv python3-dev      # the Python binding (bindings/python), built by pip in build/venv
  swig mono-mcs mono-runtime    # the C# binding (TOFU_WITH_SWIG), tested with Mono
  clang libclang-rt-14-dev      # make fuzz: libFuzzer, ASan and UBSan runtimes (TOFU_BUILD_FUZZ)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
