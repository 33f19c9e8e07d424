#!/usr/bin/env bash
# Sets everything up, then runs the whole test suite: formatting, the C++ tests (Release and
# ASan+UBSan builds) and the Python tests.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/setup.sh

echo "== clang-format check"
bash .ci/check-format.sh

echo "== C++ tests (Release)"
# BLOCKSIM_TEST_PYTHON: the Parquet writer's test reads its file back with pyarrow.
BLOCKSIM_TEST_PYTHON="$PWD/.venv/bin/python" ctest --test-dir build --output-on-failure -j"$(nproc)"

echo "== C++ tests (AddressSanitizer + UBSan)"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DBLOCKSIM_SANITIZE=ON \
  -DBLOCKSIM_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-asan -j"$(nproc)" --target blocksim_tests
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1 \
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)"

echo "== fuzzing (libFuzzer, 60 s)"
FUZZ_SECONDS=60 bash .ci/fuzz.sh

echo "== Python package (a wheel built once by scikit-build-core, installed into .venv) and tests"
wheels=$(mktemp -d)
trap 'rm -rf "$wheels"' EXIT
.venv/bin/python -m pip wheel -q . -w "$wheels" --no-deps
.venv/bin/python -m pip install -q --force-reinstall --no-deps "$wheels"/blocksim-*.whl
# --timeout: a hang inside one test (even in-process, in C++) fails that test, not the whole run.
MPLBACKEND=Agg .venv/bin/python -m pytest -q --timeout=600 tests/python

echo "== installed package: the paper job from a fresh venv outside the repository"
bash .ci/installed-paper-test.sh "$wheels"

echo "== installed package: out-of-tree custom block (program + plugin)"
bash .ci/consumer-test.sh

echo "== examples"
mkdir -p out
./build/examples/dc_motor_example out/dc_motor.csv

echo "== benchmark (informational, never an assertion)"
./build/benchmarks/bench_dc_motor 21
.venv/bin/python benchmarks/python_overhead.py 21
./build/benchmarks/bench_custom_block 51
./build/benchmarks/bench_ensemble 5
./build/benchmarks/bench_lag_chain 3
./build/benchmarks/bench_loops 3
.venv/bin/python benchmarks/ensemble_dask.py 10000
