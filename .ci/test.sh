#!/usr/bin/env bash
# Sets everything up, then runs the whole test suite: formatting, the C++ tests (Release and
# ASan+UBSan builds) and the Python tests.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
# phase NAME: prints the phase's name and the minutes spent so far (the budget is 25).
phase() { printf '== [%d:%02d] %s\n' $(((SECONDS - start) / 60)) $(((SECONDS - start) % 60)) "$1"; }
phase "setup (apt packages, .venv, build/)"
bash .ci/setup.sh
source .ci/build-env.sh

phase "clang-format check"
bash .ci/check-format.sh

phase "C++ tests (Release)"
# BLOCKSIM_TEST_PYTHON: the Parquet writer's test reads its file back with pyarrow.
BLOCKSIM_TEST_PYTHON="$PWD/.venv/bin/python" ctest --test-dir build --output-on-failure -j"$(nproc)"

# One clang build instrumented for AddressSanitizer, UBSan and libFuzzer serves both the C++
# tests and the fuzzers, so that the engine is compiled once for the two (and by a second
# compiler: the Release build is g++'s).
phase "C++ tests (clang, AddressSanitizer + UBSan)"
bash .ci/apt-install.sh clang libclang-rt-14-dev
CC=clang CXX=clang++ cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DBLOCKSIM_FUZZ=ON \
  -DBLOCKSIM_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-asan -j"$(nproc)" --target blocksim_tests loader_fuzz snapshot_fuzz
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1 \
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)"

phase "fuzzing (libFuzzer, 60 s + 20 s)"
FUZZ_SECONDS=60 FUZZ_BUILD_DIR=build-asan bash .ci/fuzz.sh

phase "Python package (a wheel built once by scikit-build-core, repaired by auditwheel, installed into .venv) and tests"
wheels=$(mktemp -d)
trap 'rm -rf "$wheels"' EXIT
if command -v ccache > /dev/null; then ccache --zero-stats > /dev/null; fi
.venv/bin/python -m pip wheel -q . -w "$wheels/built" --no-deps
if command -v ccache > /dev/null; then ccache --show-stats | grep -Ei "hits|misses" || true; fi
# KLU and muParser copied into the wheel (blocksim.libs/; SUNDIALS is static inside
# libblocksim), with the manylinux tag this glibc allows.
PATH="$PWD/.venv/bin:$PATH" .venv/bin/auditwheel repair -w "$wheels" "$wheels"/built/blocksim-*.whl \
  2>&1 | tail -n 1  # (patchelf, from the venv, on PATH)
.venv/bin/python -m pip install -q --force-reinstall --no-deps "$wheels"/blocksim-*.whl
# --timeout: a hang inside one test (even in-process, in C++) fails that test, not the whole run.
MPLBACKEND=Agg .venv/bin/python -m pytest -q --timeout=600 tests/python

phase "the wheel in a fresh venv outside the repository: its libraries, the CLI, the paper job"
bash .ci/wheel-test.sh "$wheels"

phase "installed package: out-of-tree custom block (program + plugin)"
bash .ci/consumer-test.sh

phase "examples"
mkdir -p out
./build/examples/dc_motor_example out/dc_motor.csv

phase "benchmarks (informational, never an assertion)"
./build/benchmarks/bench_dc_motor 21
.venv/bin/python benchmarks/python_overhead.py 21
./build/benchmarks/bench_custom_block 51
./build/benchmarks/bench_ensemble 3
./build/benchmarks/bench_lag_chain 3
./build/benchmarks/bench_loops 3
./build/benchmarks/bench_events 3
.venv/bin/python benchmarks/ensemble_dask.py 4000
phase "done"
