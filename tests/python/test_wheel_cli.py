"""The wheel's `blocksim` console script runs the C++ command line installed in the package."""
import subprocess
import sys
from pathlib import Path

import pytest

import blocksim
from blocksim import _cli


def test_the_console_script_runs_the_packaged_program():
    script = Path(sys.executable).parent / "blocksim"
    if not script.exists():
        pytest.skip("blocksim is not pip-installed in this environment (no console script)")
    assert _cli.program().is_file()
    out = subprocess.run([str(script), "--version"], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "blocksim " + blocksim.__version__
    bad = subprocess.run([str(script), "run", "no-such.json"], capture_output=True, text=True)
    assert bad.returncode == 2 and "no-such.json" in bad.stderr  # the program's own exit code


def test_a_package_built_without_the_program_says_how_to_get_it(monkeypatch, tmp_path):
    monkeypatch.setattr(_cli, "program", lambda: tmp_path / "bin" / "blocksim")
    with pytest.raises(SystemExit) as e:
        _cli.main()
    assert "built without its command line" in str(e.value) and "libcli11-dev" in str(e.value)
