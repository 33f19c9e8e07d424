#!/usr/bin/env bash
# Builds the parts of SUNDIALS blocksim uses (CVODE, CVODES, KINSOL, the serial vector, dense,
# band, sparse and KLU solvers), static and position-independent, at -O3, from Debian's own
# source package (the same 6.4.1 and Debian patches as libsundials-dev, which Debian compiles
# without optimisation: docs/design.md, "SUNDIALS from source"). Installs into a cached prefix
# ($BLOCKSIM_SUNDIALS_PREFIX, from build-env.sh: its name holds the version and a hash of this
# script, so a change of version or flags builds anew and an unchanged one is reused).
# --print-prefix: print the prefix on stdout (after building it if needed); messages go to stderr.
set -euo pipefail
cd "$(dirname "$0")/.."
source .ci/build-env.sh
prefix=$BLOCKSIM_SUNDIALS_PREFIX
print() { if [ "${1:-}" = "--print-prefix" ]; then echo "$prefix"; fi; }
if [ -f "$prefix/.complete" ]; then print "$@"; exit 0; fi
exec 3>&1 1>&2  # progress on stderr; stdout (fd 3) only for --print-prefix

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
# The source package comes from the same suites as the binary packages: a deb-src entry for
# each deb entry of the system's sources (deb822 or one-line format).
if ! apt-get source --print-uris -qq "sundials=$BLOCKSIM_SUNDIALS_VERSION" > /dev/null 2>&1; then
  if [ -f /etc/apt/sources.list.d/debian.sources ]; then
    sed 's/^Types: deb$/Types: deb-src/' /etc/apt/sources.list.d/debian.sources |
      $SUDO tee /etc/apt/sources.list.d/blocksim-deb-src.sources > /dev/null
  fi
  if [ -f /etc/apt/sources.list ]; then
    sed -n 's/^deb /deb-src /p' /etc/apt/sources.list |
      $SUDO tee /etc/apt/sources.list.d/blocksim-deb-src.list > /dev/null
  fi
  $SUDO apt-get update -qq
fi
bash .ci/apt-install.sh dpkg-dev libsuitesparse-dev cmake ninja-build

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "== SUNDIALS $BLOCKSIM_SUNDIALS_VERSION from Debian's source package, $BLOCKSIM_SUNDIALS_CFLAGS, into $prefix"
(cd "$work" && apt-get source -qq "sundials=$BLOCKSIM_SUNDIALS_VERSION" > /dev/null 2>&1) || {
  echo "sundials.sh: apt-get source sundials=$BLOCKSIM_SUNDIALS_VERSION failed" >&2
  exit 1
}
src=$(find "$work" -maxdepth 1 -mindepth 1 -type d -name 'sundials-*' | head -n 1)
# CMAKE_BUILD_TYPE=Release with its flags replaced by $BLOCKSIM_SUNDIALS_CFLAGS (SUNDIALS' own
# Release flags, -O3 -DNDEBUG: docs/design.md, "SUNDIALS from source").
# The compiler launcher is left out: these objects are built once per prefix.
env -u CMAKE_C_COMPILER_LAUNCHER -u CMAKE_CXX_COMPILER_LAUNCHER \
  cmake -S "$src" -B "$work/build" -G Ninja \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_FLAGS_RELEASE="$BLOCKSIM_SUNDIALS_CFLAGS" \
  -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_INSTALL_LIBDIR=lib \
  -DBUILD_SHARED_LIBS=OFF -DBUILD_STATIC_LIBS=ON -DCMAKE_POSITION_INDEPENDENT_CODE=ON \
  -DBUILD_ARKODE=OFF -DBUILD_CVODE=ON -DBUILD_CVODES=ON -DBUILD_IDA=OFF -DBUILD_IDAS=OFF \
  -DBUILD_KINSOL=ON -DBUILD_FORTRAN_MODULE_INTERFACE=OFF -DEXAMPLES_ENABLE_C=OFF \
  -DEXAMPLES_ENABLE_CXX=OFF -DEXAMPLES_INSTALL=OFF -DSUNDIALS_INDEX_SIZE=64 \
  -DENABLE_KLU=ON -DKLU_INCLUDE_DIR=/usr/include/suitesparse \
  -DKLU_LIBRARY_DIR="/usr/lib/$(gcc -print-multiarch)" > "$work/configure.log" 2>&1 || {
  cat "$work/configure.log"
  exit 1
}
cmake --build "$work/build" -j"$(nproc)" > "$work/build.log" 2>&1 || {
  tail -n 40 "$work/build.log"
  exit 1
}
rm -rf "$prefix"
cmake --install "$work/build" > /dev/null 2>&1
touch "$prefix/.complete"
print "$@" >&3
