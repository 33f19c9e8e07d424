#!/usr/bin/env bash
# The installed package as a user sees it: the shell commands of docs/custom-blocks.md, run as
# written (tests/python/doc_commands.py), with the sources here and a temporary install prefix.
# They install blocksim from build/ (already built: the build step only checks it), build
# examples/custom_block against the installed package (a program and a plugin), run the program,
# and run the plugin's diagrams through the installed CLI; then check.py checks the CLI's results
# and the plugin from Python against the closed forms.
set -euo pipefail
cd "$(dirname "$0")/.."
prefix=$(mktemp -d)
work=$(mktemp -d)
trap 'rm -rf "$prefix" "$work"' EXIT
rm -rf examples/custom_block/build  # where this test used to build; the page copies the folder
.venv/bin/python tests/python/doc_commands.py --src "$PWD" --prefix "$prefix" --cwd "$work" \
  --then "'$PWD/.venv/bin/python' check.py lag.csv stick_slip_results.json"
echo "consumer test: ok"
