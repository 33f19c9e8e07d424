cmake_minimum_required(VERSION 3.18)
project(blocksim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BLOCKSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BLOCKSIM_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(BLOCKSIM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(BLOCKSIM_BUILD_PYTHON "Build the Python module blocksim._core (set by pip install .)" OFF)
option(BLOCKSIM_FUZZ "Build the libFuzzer targets (tests/fuzz/; clang only, ASan+UBSan)" OFF)
option(BLOCKSIM_BUILD_EXAMPLES "Build the C++ examples (examples/)" ON)
option(BLOCKSIM_WITH_HDF5 "HDF5 result files (.h5) through libhdf5 (off in wheels)" ON)

# SUNDIALS: "bundled" (the default) is the static -O3 build that .ci/sundials.sh makes from
# Debian's own source package into $BLOCKSIM_SUNDIALS_PREFIX (Debian's libsundials is compiled
# without optimisation: docs/design.md, "SUNDIALS from source"); "system" is any installed
# SUNDIALS 6.4, for a distribution that builds it properly.
set(BLOCKSIM_SUNDIALS "bundled" CACHE STRING "SUNDIALS to use: bundled (.ci/sundials.sh) or system")
set_property(CACHE BLOCKSIM_SUNDIALS PROPERTY STRINGS bundled system)
set(BLOCKSIM_SUNDIALS_COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense sunmatrixband
    sunlinsolband sunmatrixsparse sunlinsolklu)
if(BLOCKSIM_SUNDIALS STREQUAL "bundled")
  set(BLOCKSIM_SUNDIALS_PREFIX "$ENV{BLOCKSIM_SUNDIALS_PREFIX}" CACHE PATH
      "the prefix .ci/sundials.sh installed SUNDIALS into")
  # The environment (.ci/build-env.sh) wins over an older cached prefix: a change of the
  # script or its flags makes a new prefix, which existing build folders must follow.
  if(DEFINED ENV{BLOCKSIM_SUNDIALS_PREFIX} AND
     NOT "$ENV{BLOCKSIM_SUNDIALS_PREFIX}" STREQUAL "${BLOCKSIM_SUNDIALS_PREFIX}")
    set(BLOCKSIM_SUNDIALS_PREFIX "$ENV{BLOCKSIM_SUNDIALS_PREFIX}" CACHE PATH
        "the prefix .ci/sundials.sh installed SUNDIALS into" FORCE)
  endif()
  set(SUNDIALS_DIR "${BLOCKSIM_SUNDIALS_PREFIX}/lib/cmake/sundials" CACHE PATH "" FORCE)
  find_package(SUNDIALS 6.4 CONFIG COMPONENTS ${BLOCKSIM_SUNDIALS_COMPONENTS}
               PATHS "${BLOCKSIM_SUNDIALS_PREFIX}" NO_DEFAULT_PATH)
  if(NOT SUNDIALS_FOUND)
    message(FATAL_ERROR "the bundled SUNDIALS is not at \"${BLOCKSIM_SUNDIALS_PREFIX}\": build it "
                        "with `bash .ci/sundials.sh` (.ci/setup.sh does; its prefix is set by "
                        "`source .ci/build-env.sh`), or configure with -DBLOCKSIM_SUNDIALS=system")
  endif()
elseif(BLOCKSIM_SUNDIALS STREQUAL "system")
  if(SUNDIALS_DIR MATCHES "/blocksim/sundials-")  # left by a bundled configuration
    unset(SUNDIALS_DIR CACHE)
  endif()
  find_package(SUNDIALS 6.4 REQUIRED CONFIG COMPONENTS ${BLOCKSIM_SUNDIALS_COMPONENTS})
else()
  message(FATAL_ERROR "BLOCKSIM_SUNDIALS must be bundled or system, got \"${BLOCKSIM_SUNDIALS}\"")
endif()
message(STATUS "SUNDIALS ${SUNDIALS_VERSION} (${BLOCKSIM_SUNDIALS}): ${SUNDIALS_DIR}")
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(muparser REQUIRED)
# The command line (core/cli, design/cli, ensemble/cli) needs CLI11, header-only. A Python build
# (SKBUILD) goes without it when it is missing: the wheel's `blocksim` command then says so.
if(SKBUILD)
  find_package(CLI11 QUIET)
else()
  find_package(CLI11 REQUIRED)
endif()
set(BLOCKSIM_WITH_CLI ${CLI11_FOUND})
# HDF5 result files (.h5): the C library, serial (Debian: libhdf5-dev, under hdf5/serial). Only
# libhdf5 itself is linked: its own dependencies (curl, crypto, szip, ...) come with it. That is
# why wheels go without (pyproject.toml): auditwheel would copy about 30 libraries, OpenSSL and
# libcurl among them, into the wheel; the Python package writes .h5 through h5py instead.
if(BLOCKSIM_WITH_HDF5)
  find_package(HDF5 REQUIRED COMPONENTS C)
  if(HDF5_C_LIBRARY_hdf5)
    set(BLOCKSIM_HDF5_LIBRARIES ${HDF5_C_LIBRARY_hdf5})
  else()
    set(BLOCKSIM_HDF5_LIBRARIES ${HDF5_C_LIBRARIES})
  endif()
endif()

# Warnings as errors on our own targets only.
add_library(blocksim_warnings INTERFACE)
target_compile_options(blocksim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Werror)
if(BLOCKSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# Fuzzing: everything instrumented for libFuzzer's coverage and the sanitizers, -O1 whatever the
# build type, with line tables only (the sanitizers' reports name file and line; full debug
# information would double the compile time); only fuzz targets link libFuzzer itself
# (tests/fuzz/CMakeLists.txt). UBSan findings abort, so that the fuzzer stops on them.
if(BLOCKSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "BLOCKSIM_FUZZ needs clang: CC=clang CXX=clang++ cmake ...")
  endif()
  add_compile_options(-O1 -gline-tables-only -fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(core)
add_subdirectory(blocks)
add_subdirectory(design)
add_subdirectory(ensemble)
if(BLOCKSIM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(BLOCKSIM_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(BLOCKSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BLOCKSIM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(BLOCKSIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
