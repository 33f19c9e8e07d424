"""The example notebooks run top to bottom; a failing cell fails the test."""
import os
import shutil

import nbformat
import pytest
from nbclient import NotebookClient

from conftest import ROOT

NOTEBOOKS = sorted((ROOT / "examples" / "notebooks").glob("*.ipynb"))


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_runs(path, tmp_path, monkeypatch):
    """Runs in a folder of its own (as from examples/notebooks/); its figures go to BLOCKSIM_OUT
    (by default out/notebooks/ of the repository), none next to the notebook."""
    nb = nbformat.read(path, as_version=4)
    here, figures = tmp_path / "notebook", tmp_path / "out"
    here.mkdir()
    monkeypatch.setenv("BLOCKSIM_ROOT", str(ROOT))
    monkeypatch.setenv("BLOCKSIM_OUT", str(figures))
    monkeypatch.setenv("MPLBACKEND", os.environ.get("MPLBACKEND", "Agg"))
    NotebookClient(nb, timeout=120, kernel_name="python3", resources={"metadata": {"path": str(here)}}).execute()
    assert not list(here.iterdir()), "a notebook wrote next to itself"
    pngs = list(figures.glob("*.png"))
    assert pngs, "each notebook saves its figure under BLOCKSIM_OUT"
    out = ROOT / "out" / "notebooks"
    out.mkdir(parents=True, exist_ok=True)
    for p in pngs:  # kept for looking at
        shutil.copy(p, out / p.name)


def test_there_are_three_notebooks():
    assert {p.name for p in NOTEBOOKS} >= {"quickstart.ipynb", "json_sweep.ipynb", "python_block.ipynb",
                                           "e2_brake_step_by_step.ipynb"}
