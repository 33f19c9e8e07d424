"""Shared paths for the Python tests: the source tree and the built CLI; and Ctrl-C as an
interactive session has it."""
import os
import pathlib
import signal

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("BLOCKSIM_BUILD_DIR", ROOT / "build"))
CLI = BUILD / "core" / "blocksim"

# The Ctrl-C tests send SIGINT to this process (and to CLI children). A suite started with
# SIGINT ignored (a background job of a non-interactive shell, nohup) inherits SIG_IGN, which
# Python then leaves in place: the signals would be lost and those tests fail. With Python's
# own handler installed, children exec'd from here start with the default action again.
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)


@pytest.fixture(scope="session")
def cli():
    if not CLI.exists():
        pytest.fail(f"{CLI} not built; run .ci/setup.sh")
    return str(CLI)
