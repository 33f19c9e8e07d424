#!/usr/bin/env bash
# Sets everything up, then runs the main job. Until the paper reproduction lands (issue 6) this
# is the paper's DC-motor PI position loop (Section 3), written to out/dc_motor.csv.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/setup.sh
mkdir -p out
./build/examples/dc_motor_example out/dc_motor.csv
