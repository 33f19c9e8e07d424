#!/usr/bin/env bash
# The installed package as a user sees it: install blocksim into a temporary prefix, build
# examples/custom_block against it (a program and a plugin), run the program, run the plugin's
# diagram through the installed CLI, and through Python; all checked against the closed form.
set -euo pipefail
cd "$(dirname "$0")/.."
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install build --prefix "$prefix" > /dev/null
ex=examples/custom_block
rm -rf $ex/build
cmake -S $ex -B $ex/build -DCMAKE_PREFIX_PATH="$prefix" > /dev/null
cmake --build $ex/build -j"$(nproc)"
$ex/build/custom_block_demo
"$prefix/bin/blocksim" run --allow-plugins $ex/diagram.json --out $ex/build/results.csv -q
"$prefix/bin/blocksim" --plugin $ex/build/librate_limited_lag.so describe RateLimitedLag > /dev/null
.venv/bin/python $ex/check.py $ex/build/results.csv
echo "consumer test: ok"
