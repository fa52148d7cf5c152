#!/usr/bin/env bash
# Installs the Debian 12 packages CGAL Polycube needs to build, test and document itself.
# Idempotent: prints nothing and changes nothing when every package is already installed.
# Usage: scripts/install-dependencies.sh [--with-docs]   (doxygen is installed by default too)
set -euo pipefail

packages=(
  cmake g++ make
  libcgal-dev        # CGAL 5.5 (header-only), pulls Boost, GMP, MPFR
  libeigen3-dev      # sparse Cholesky for the deformation, CGAL_Eigen3_support
  libboost-graph-dev # boykov_kolmogorov_max_flow (header-only use)
  libtet1.5-dev      # TetGen (AGPL-3.0-or-later), tetrahedral meshes
  libtbb-dev         # optional parallel branches / CGAL_TBB_support
  libgtest-dev       # GoogleTest
  libbenchmark-dev   # Google Benchmark (bench/)
  doxygen            # the `doc` target
  ccache             # faster rebuilds; used automatically when present
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

if ! command -v apt-get >/dev/null 2>&1; then
  echo "install-dependencies: apt-get not found; install these Debian 12 packages by hand: ${missing[*]}" >&2
  exit 1
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "install-dependencies: must run as root (or with sudo) to install: ${missing[*]}" >&2
    exit 1
  fi
fi
echo "install-dependencies: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-dependencies: done" >&2
