"""Shared paths for the Python tests: the source tree and the built CLI."""
import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("BLOCKSIM_BUILD_DIR", ROOT / "build"))
CLI = BUILD / "core" / "blocksim"


@pytest.fixture(scope="session")
def cli():
    if not CLI.exists():
        pytest.fail(f"{CLI} not built; run .ci/setup.sh")
    return str(CLI)
