#!/usr/bin/env bash
# Fuzzes what parses input with libFuzzer for a bounded time: the diagram loader
# (tests/fuzz/loader_fuzz.cpp) and the snapshot reader (tests/fuzz/snapshot_fuzz.cpp). Builds
# build-fuzz/ with clang (ASan + UBSan + libFuzzer, -O1, line tables; library and targets only), or uses
# the clang build folder FUZZ_BUILD_DIR configured with -DBLOCKSIM_FUZZ=ON (test.sh's sanitizer
# build, which also holds the C++ tests, so that the engine is compiled once for both), replays
# tests/fuzz/regressions/, then fuzzes the loader from a seed corpus of every diagram in
# diagrams/ and tests/bad_diagrams/, and the snapshot reader from tests/fuzz/snapshot_seeds/.
# Fails on any crash, sanitizer report, leak, timeout or out-of-memory; the input is left in
# BUILD/artifacts/.
#
#   FUZZ_SECONDS=60            loader fuzzing time (default 60)
#   FUZZ_SNAPSHOT_SECONDS=20   snapshot fuzzing time (default 20)
#   FUZZ_RUNS=N                stop each after N executions instead (-runs=N)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

# clang and its runtime libraries (libclang_rt.fuzzer-x86_64.a is in libclang-rt-14-dev).
bash .ci/apt-install.sh clang libclang-rt-14-dev

build=${FUZZ_BUILD_DIR:-build-fuzz}
if [ -z "${FUZZ_BUILD_DIR:-}" ]; then
  echo "== building build-fuzz/ (clang, libFuzzer + ASan + UBSan)"
  mkdir -p build-fuzz
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Debug -DBLOCKSIM_FUZZ=ON \
    -DBLOCKSIM_BUILD_TESTS=OFF -DBLOCKSIM_BUILD_BENCHMARKS=OFF > build-fuzz/configure.log 2>&1 ||
    { cat build-fuzz/configure.log; exit 1; }
fi
grep -q "^BLOCKSIM_FUZZ:BOOL=ON" "$build/CMakeCache.txt" ||
  { echo "fuzz: $build is not configured with -DBLOCKSIM_FUZZ=ON"; exit 1; }
cmake --build "$build" -j"${FUZZ_BUILD_JOBS:-$(nproc)}" --target loader_fuzz snapshot_fuzz
build=$root/$build
fuzzer=$build/tests/fuzz/loader_fuzz

# Scratch space: the corpus (seeds plus what the fuzzer finds) and the base directory from
# which fuzzed relative "file" subsystems resolve (a copy of diagrams/, so the shipped
# subsystem files are there to be included).
work=$(mktemp -d "${TMPDIR:-/tmp}/blocksim-fuzz.XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/corpus" "$work/base" "$build/artifacts"
cp -r diagrams/. "$work/base/"
n=0
while IFS= read -r -d '' f; do
  n=$((n + 1))
  cp "$f" "$work/corpus/seed_${n}_$(basename "$f")"
done < <(find diagrams tests/bad_diagrams -name '*.json' -print0 | sort -z)
echo "== seed corpus: $n files"

export BLOCKSIM_FUZZ_BASE_DIR=$work/base
# UBSan reports stop the run with a stack; leaks are detected at exit of every input.
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0
common=(-timeout=10 -rss_limit_mb=2048 -max_len=65536 -dict="$root/tests/fuzz/diagram.dict")

regressions=(tests/fuzz/regressions/*)
if [ -e "${regressions[0]}" ]; then
  echo "== replaying ${#regressions[@]} saved crash inputs (tests/fuzz/regressions/)"
  if ! "$fuzzer" "${common[@]}" "${regressions[@]}" > "$build/regressions.log" 2>&1; then
    tail -n 60 "$build/regressions.log"
    echo "fuzz: a saved crash input fails again (log: $build/regressions.log)"
    exit 1
  fi
fi

# fuzz NAME TARGET SECONDS CORPUS...: one bounded libFuzzer run; fails the script on a finding.
fuzz() {
  local name=$1 target=$2 seconds=$3
  shift 3
  local limit
  if [ -n "${FUZZ_RUNS:-}" ]; then limit=(-runs="$FUZZ_RUNS"); else limit=(-max_total_time="$seconds"); fi
  echo "== fuzzing the $name: ${limit[*]}"
  local log=$build/$name.log status=0
  "$target" "${common[@]}" "${limit[@]}" -print_final_stats=1 \
    -artifact_prefix="$build/artifacts/" "$@" > "$log" 2>&1 || status=$?
  grep -E "^#[0-9]+[[:space:]]+(DONE|INITED)|stat::number_of_executed_units|stat::average_exec_per_sec|SUMMARY|ERROR|BUG" "$log" || true
  if [ "$status" -ne 0 ]; then
    tail -n 60 "$log"
    echo "fuzz: FAILED (exit $status); the input is in $build/artifacts/, the log in $log"
    echo "minimise it: $target -minimize_crash=1 -runs=10000 $build/artifacts/crash-..."
    exit 1
  fi
}

fuzz loader "$fuzzer" "${FUZZ_SECONDS:-60}" "$work/corpus"
mkdir -p "$work/snapshots"
cp tests/fuzz/snapshot_seeds/*.json "$work/snapshots/"
fuzz snapshot-reader "$build/tests/fuzz/snapshot_fuzz" "${FUZZ_SNAPSHOT_SECONDS:-20}" \
  "$work/snapshots"
echo "fuzz: ok"
