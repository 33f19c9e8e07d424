"""The ``blocksim`` console script of the wheel: runs the C++ command line installed with the
package (blocksim/bin/blocksim, the same program as a source build's), in place of this process,
so that its exit codes, output and Ctrl-C handling are the program's own."""
from __future__ import annotations

import os
import sys
from pathlib import Path


def program() -> Path:
    """Where the package's command-line program is."""
    return Path(__file__).resolve().parent / "bin" / "blocksim"


def main() -> None:
    exe = program()
    if not exe.is_file():
        sys.exit("blocksim: this package was built without its command line (CLI11 was not "
                 "found at build time); install CLI11 (Debian: libcli11-dev) and reinstall, or "
                 "use the Python API")
    os.execv(exe, [str(exe), *sys.argv[1:]])


if __name__ == "__main__":
    main()
