#!/usr/bin/env bash
# Sets everything up, then runs the main job: the paper reproduction (python -m blocksim.paper),
# which writes figures and report.md to out/paper/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/setup.sh
source .ci/build-env.sh  # the package build reuses build/'s objects through ccache
echo "== Python package (pip install .)"
.venv/bin/python -m pip install -q .
echo "== paper reproduction"
MPLBACKEND=Agg .venv/bin/python -m blocksim.paper --out out/paper
echo "report: out/paper/report.md"
