#!/usr/bin/env bash
# Installs every system dependency of Bonnet from Debian 12 packages.
# Idempotent: when everything is already installed it only runs dpkg-query and exits.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libopenmesh-dev           # half-edge mesh structure (file readers are our own)
  libeigen3-dev             # dense/sparse linear algebra
  libsuitesparse-dev        # CHOLMOD supernodal Cholesky
  libarpack2-dev            # ARPACK-NG shift-invert Lanczos (--eigensolver arpack)
  libopenblas0-pthread libopenblas-dev  # fast BLAS for CHOLMOD and LibTorch
  libtorch-dev              # VAE (CPU)
  libhdf5-dev hdf5-tools    # tensors; h5ls/h5dump to inspect them
  nlohmann-json3-dev        # manifests and params
  catch2                    # unit tests (v2)
  libqhull-dev              # convex hull = spherical Delaunay (cvt)
  libnanoflann-dev          # k-d tree for k-NN
  libcli11-dev              # command-line parsing
  libpng-dev                # PNG output of render
  zlib1g-dev                # GIFTI GZipBase64Binary and .gii.gz
  libcgal-demo              # real test meshes (data.tar.gz)
  libcgal-dev               # self-intersection test of evaluate's validity check
  python3                   # small helper scripts (bench, report)
  chromium                  # headless browser: the HTML report test opens the page
  slurm-wlm munge           # the localhost Slurm test of pipelines/slurm (ctest -L slurm)
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
