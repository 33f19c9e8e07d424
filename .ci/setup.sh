#!/usr/bin/env bash
# Installs what blocksim needs on Debian/Ubuntu (apt packages, a Python virtual environment)
# and builds it. Idempotent: a second run only rebuilds what changed.
set -euo pipefail
cd "$(dirname "$0")/.."

APT_PACKAGES="build-essential cmake ninja-build ccache git pkg-config
  libsundials-dev libsuitesparse-dev libeigen3-dev nlohmann-json3-dev libhdf5-dev
  libgtest-dev libgmock-dev libbenchmark-dev libmuparser-dev libcli11-dev clang-format graphviz
  python3-dev python3-venv"
# shellcheck disable=SC2086
bash .ci/apt-install.sh $APT_PACKAGES

# The virtual environment is installed (mostly downloads) while blocksim builds.
echo "== Python virtual environment (.venv), in the background"
venv_log=$(mktemp)
(
  set -e
  if [ ! -x .venv/bin/python ]; then python3 -m venv .venv; fi
  stamp=.venv/.requirements-installed
  if [ ! -f "$stamp" ] || ! cmp -s python/requirements-dev.txt "$stamp"; then
    .venv/bin/python -m pip install -q --upgrade pip
    .venv/bin/python -m pip install -q -r python/requirements-dev.txt
    cp python/requirements-dev.txt "$stamp"
  fi
) > "$venv_log" 2>&1 &
venv_pid=$!

source .ci/build-env.sh
# SUNDIALS optimised (-O3) from Debian's source package, once per version and flags (cached outside the
# clone; about 20 s on two cores).
bash .ci/sundials.sh
echo "== building blocksim (build/)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build-configure.log 2>&1 || { cat build-configure.log; exit 1; }
rm -f build-configure.log
cmake --build build -j"$(nproc)"
if ! wait "$venv_pid"; then
  cat "$venv_log"
  echo "setup: installing the Python virtual environment failed"
  exit 1
fi
rm -f "$venv_log"
