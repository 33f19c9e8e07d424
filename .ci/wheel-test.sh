#!/usr/bin/env bash
# The wheel as a user gets it: a fresh virtual environment outside the repository, no
# LD_LIBRARY_PATH, nothing from the build tree. Installs the repaired wheel (KLU and muParser
# bundled by auditwheel, SUNDIALS linked into libblocksim) and checks that every library its programs load is either in
# the installed package or a base system library (glibc, libstdc++, libgcc), so that it runs on
# a machine without the -dev packages; then runs a diagram with the `blocksim` console script and
# from Python, and the paper job (python -m blocksim.paper, as docs/paper.md documents it), which
# must write every figure and report.md. Prints the wheel's size and the install's time.
# Usage: bash .ci/wheel-test.sh WHEEL_DIR
set -euo pipefail
cd "$(dirname "$0")/.."
wheel=$(ls "$1"/blocksim-*manylinux*.whl)
repo=$(pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
unset LD_LIBRARY_PATH PYTHONPATH
cp diagrams/paper/e1_pid.json "$tmp/"
cd "$tmp"
case "$(pwd -P)" in "$repo"*) echo "temp dir inside the repository"; exit 1 ;; esac
python3 -m venv venv
venv/bin/python -m pip install -q numpy
t0=$EPOCHREALTIME
venv/bin/python -m pip install -q --no-deps "$wheel"
t1=$EPOCHREALTIME
awk -v w="$(basename "$wheel")" -v kb="$(du -k "$wheel" | cut -f1)" -v t0="$t0" -v t1="$t1" \
  'BEGIN { printf "wheel: %s, %.1f MB; pip install (numpy present) %.1f s\n", w, kb / 1024, t1 - t0 }'

# Every shared library the package's ELF files need resolves inside the package or to the base
# system (what manylinux allows); a -dev package's library (libsundials_*, libklu, libmuparser)
# found on this machine would fail here.
pkg=$(venv/bin/python -c 'import blocksim, os; print(os.path.dirname(blocksim.__file__))')
allowed='^(linux-vdso\.so|(/lib64/)?ld-linux|lib(c|m|stdc\+\+|gcc_s|pthread|dl|rt)\.so)'
site=$(dirname "$pkg")
for elf in "$pkg"/*.so* "$pkg"/bin/blocksim; do
  while read -r name _ path _; do
    case "$path" in "$site"/*) continue ;; esac
    if ! [[ "$name" =~ $allowed ]]; then
      echo "wheel: $(basename "$elf") loads $name from ${path:-nowhere}, outside the package"
      exit 1
    fi
  done < <(ldd "$elf" | sed 's/^[[:space:]]*//')
done
echo "wheel: every library needed is in the package or the base system"
# SUNDIALS is linked into libblocksim statically (the optimised build of .ci/sundials.sh), so no
# libsundials is needed at all, neither the system's nor a copy.
if ldd "$pkg"/libblocksim*.so* | grep -q sundials; then
  echo "wheel: libblocksim loads a shared SUNDIALS; the bundled static one was expected"
  exit 1
fi
echo "wheel: SUNDIALS inside libblocksim (static, optimised), no libsundials loaded"

# The console script (the C++ command line) and the Python API on the same diagram.
venv/bin/blocksim --version
venv/bin/blocksim run e1_pid.json --out e1.npz -q
venv/bin/python - <<'PY'
import numpy as np
import blocksim
cli = np.load("e1.npz")
r = blocksim.load("e1_pid.json").simulate()
assert np.array_equal(cli["t"], r.t), "the CLI and Python grids differ"
err = np.max(np.abs(cli["motor.y"] - r["motor.y"]))
assert err == 0.0, f"the CLI and Python results differ by {err}"
print(f"wheel: CLI and Python agree on E1 ({len(r.t)} samples, final position {r['motor.y'][-1]:.6f})")
PY

# The paper job from the installed package.
venv/bin/python -m pip install -q "${wheel}[paper]"
MPLBACKEND=Agg venv/bin/python -m blocksim.paper --out paper > paper.log \
  || { cat paper.log; exit 1; }
for f in e1.png e2.png e3.png e4.png e2_monte_carlo.png report.md mass_spring_damper_smc.json; do
  [ -s "paper/$f" ] || { echo "missing: paper/$f"; cat paper.log; exit 1; }
done
grep -q "^## Summary" paper/report.md
tail -n 1 paper.log
echo "wheel test: ok"
