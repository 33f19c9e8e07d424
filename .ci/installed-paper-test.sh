#!/usr/bin/env bash
# The paper job from the installed package, as docs/paper.md documents it: a fresh virtual
# environment outside the repository gets the blocksim wheel (with the plot extra), then
# `python -m blocksim.paper --out DIR` runs from a folder outside the repository and must write
# every figure and report.md. Usage: bash .ci/installed-paper-test.sh WHEEL_DIR
set -euo pipefail
cd "$(dirname "$0")/.."
wheel=$(ls "$1"/blocksim-*.whl)
repo=$(pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 -m venv "$tmp/venv"
"$tmp/venv/bin/python" -m pip install -q "${wheel}[paper]"
cd "$tmp"
case "$(pwd -P)" in "$repo"*) echo "temp dir inside the repository"; exit 1 ;; esac
MPLBACKEND=Agg "$tmp/venv/bin/python" -m blocksim.paper --out paper > paper.log \
  || { cat paper.log; exit 1; }
for f in e1.png e2.png e3.png e4.png e2_monte_carlo.png report.md mass_spring_damper_smc.json; do
  [ -s "paper/$f" ] || { echo "missing: paper/$f"; cat paper.log; exit 1; }
done
grep -q "^## Summary" paper/report.md
tail -n 1 paper.log
echo "paper job from the installed package: ok"
