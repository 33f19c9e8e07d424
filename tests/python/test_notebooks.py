"""The example notebooks run top to bottom; a failing cell fails the test."""
import os
import shutil

import nbformat
import pytest
from nbclient import NotebookClient

from conftest import ROOT

NOTEBOOKS = sorted((ROOT / "examples" / "notebooks").glob("*.ipynb"))


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_runs(path, tmp_path):
    nb = nbformat.read(path, as_version=4)
    os.environ["BLOCKSIM_ROOT"] = str(ROOT)
    os.environ.setdefault("MPLBACKEND", "Agg")
    NotebookClient(nb, timeout=120, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    pngs = list(tmp_path.glob("*.png"))
    assert pngs, "each notebook saves its figure"
    out = ROOT / "out" / "notebooks"
    out.mkdir(parents=True, exist_ok=True)
    for p in pngs:  # kept for looking at
        shutil.copy(p, out / p.name)


def test_there_are_three_notebooks():
    assert {p.name for p in NOTEBOOKS} >= {"quickstart.ipynb", "json_sweep.ipynb", "python_block.ipynb"}
