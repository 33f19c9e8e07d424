# Sourced by setup.sh and test.sh: every build uses the same compiler and generator through
# ccache, so that the wheel's compile of the engine (build-python/, by scikit-build-core) and the
# C++ build (build/) share objects instead of compiling everything twice. CCACHE_BASEDIR makes
# the cached commands relative to the repository, so that the two build folders match.
if command -v ccache > /dev/null; then
  export CCACHE_BASEDIR=$PWD
  export CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-4G}
  export CMAKE_C_COMPILER_LAUNCHER=ccache CMAKE_CXX_COMPILER_LAUNCHER=ccache
fi
# Only for build folders configured from scratch: an existing one keeps its own.
export CMAKE_GENERATOR=${CMAKE_GENERATOR:-Ninja}
export CC=${CC:-gcc} CXX=${CXX:-g++}
