# Sourced by setup.sh and test.sh: every build uses the same compiler and generator through
# ccache, so that the wheel's compile of the engine (build-python/, by scikit-build-core) and the
# C++ build (build/) share objects instead of compiling everything twice. CCACHE_BASEDIR makes
# the cached commands relative to the repository, so that the two build folders match.
# CCACHE_NOHASHDIR: objects with debug line tables (the ASan+UBSan build) are shared between
# clones too (ccache hashes the working folder into them otherwise: a fresh clone recompiled
# that build, 13 of CI's 25 minutes); a sanitizer's stack trace may then name the folder of the
# clone that compiled the object.
if command -v ccache > /dev/null; then
  export CCACHE_BASEDIR=$PWD
  export CCACHE_NOHASHDIR=true
  export CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-4G}
  export CMAKE_C_COMPILER_LAUNCHER=ccache CMAKE_CXX_COMPILER_LAUNCHER=ccache
fi
# Only for build folders configured from scratch: an existing one keeps its own.
export CMAKE_GENERATOR=${CMAKE_GENERATOR:-Ninja}
export CC=${CC:-gcc} CXX=${CXX:-g++}
# SUNDIALS built from Debian's source package at -O3 (.ci/sundials.sh), in a prefix named by its
# version and a hash of the script and flags, outside the clone (so that fresh clones share it).
export BLOCKSIM_SUNDIALS_VERSION=${BLOCKSIM_SUNDIALS_VERSION:-6.4.1+dfsg1-3}
export BLOCKSIM_SUNDIALS_CFLAGS=${BLOCKSIM_SUNDIALS_CFLAGS:-"-O3 -DNDEBUG"}
if [ -z "${BLOCKSIM_SUNDIALS_PREFIX:-}" ]; then
  _sundials_hash=$( (cat "$(dirname "${BASH_SOURCE[0]}")/sundials.sh"
    echo "$BLOCKSIM_SUNDIALS_VERSION $BLOCKSIM_SUNDIALS_CFLAGS") |
    sha256sum | cut -c1-12)
  export BLOCKSIM_SUNDIALS_PREFIX="${XDG_CACHE_HOME:-$HOME/.cache}/blocksim/sundials-${BLOCKSIM_SUNDIALS_VERSION}-${_sundials_hash}"
  unset _sundials_hash
fi
