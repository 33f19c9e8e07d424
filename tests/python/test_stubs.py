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


def test_the_diagram_api_type_checks(tmp_path):
    """The Python-level API (handles, blocksim.blocks, describe, Diagram) is annotated and
    agrees with the stubs; the other modules are checked only where these import them."""
    files = ["blocksim/blocks.py", "blocksim/block_docs.py", "blocksim/handles.py",
             "blocksim/diagram.py"]
    r = subprocess.run([sys.executable, "-m", "mypy", "--follow-imports=silent",
                        "--cache-dir", str(tmp_path), *files],
                       capture_output=True, text=True, timeout=300, cwd=ROOT / "python")
    assert r.returncode == 0, r.stdout + r.stderr
