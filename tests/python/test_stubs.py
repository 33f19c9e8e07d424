"""The type stubs of the compiled module agree with it (mypy's stubtest), and the Python
package type-checks against them."""
import subprocess
import sys

import pytest

from conftest import ROOT

pytest.importorskip("mypy")
ALLOWLIST = ROOT / "python" / "stubtest-allowlist.txt"


def test_core_stubs_match_the_module(tmp_path):
    # From elsewhere than python/, so that blocksim is the installed package (module and stubs).
    r = subprocess.run([sys.executable, "-m", "mypy.stubtest", "blocksim._core",
                        "--allowlist", str(ALLOWLIST)],
                       capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr


def test_the_package_type_checks(tmp_path):
    """Every module of the package is annotated and agrees with the stubs (third-party
    libraries without stubs, such as pandas, tqdm and control, count as Any)."""
    r = subprocess.run([sys.executable, "-m", "mypy", "--ignore-missing-imports",
                        "--cache-dir", str(tmp_path), "blocksim"],
                       capture_output=True, text=True, timeout=300, cwd=ROOT / "python")
    assert r.returncode == 0, r.stdout + r.stderr
