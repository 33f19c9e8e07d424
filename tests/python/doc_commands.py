"""Runs the shell commands of docs/custom-blocks.md as a reader would, and checks what they print.

Every ```sh block right after a `<!-- test: commands -->` line runs, in the order of the page, in
one `bash -euo pipefail` started in an empty folder. The only change to them: the values of the
two `export BLOCKSIM_SRC=...` and `export PREFIX=...` lines (where the sources are, where to
install). Every line of each block after a `<!-- test: output -->` line must then be a line of
what they printed, numbers aside (timings and solver counts differ between machines).

    python tests/python/doc_commands.py --src SOURCES --prefix PREFIX --cwd EMPTY_DIR [--then CMD]

--then runs CMD in the same shell after the page's commands (in the folder they end in).
"""
import argparse
import pathlib
import re
import shlex
import subprocess
import sys

DOC = pathlib.Path(__file__).resolve().parents[2] / "docs" / "custom-blocks.md"
SETTINGS = ("BLOCKSIM_SRC", "PREFIX")  # set by the page's first commands, the test's own values
_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def marked_blocks(doc, kind):
    """The bodies of the fenced blocks right after a `<!-- test: KIND -->` line."""
    return re.findall(r"<!-- test: " + kind + r" -->\n```\w+\n(.*?)\n```", doc, re.S)


def script(doc, src, prefix):
    """The page's commands, in order, with the two settings' values replaced."""
    text = "\n".join(marked_blocks(doc, "commands"))
    for name, value in zip(SETTINGS, (src, prefix)):
        line = re.compile(r"^export " + name + r"=.*$", re.M)
        if len(line.findall(text)) != 1:
            raise ValueError(f"{DOC.name}: the commands must set {name} once (export {name}=...)")
        text = line.sub(lambda _: f"export {name}={shlex.quote(str(value))}", text)
    return text


def masked(line):
    return _NUMBER.sub("#", line.rstrip())


def missing_output(doc, printed):
    """The lines the page shows as output that are not lines of `printed`, numbers aside."""
    seen = {masked(line) for line in printed.splitlines()}
    shown = [line for block in marked_blocks(doc, "output") for line in block.splitlines()]
    return [line for line in shown if masked(line) not in seen]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--src", required=True, help="the blocksim sources (BLOCKSIM_SRC)")
    ap.add_argument("--prefix", required=True, help="where to install blocksim (PREFIX)")
    ap.add_argument("--cwd", required=True, help="an empty folder to run the commands in")
    ap.add_argument("--then", default="", help="a command to run after them, in the same shell")
    args = ap.parse_args()
    doc = DOC.read_text()
    commands = script(doc, pathlib.Path(args.src).resolve(), pathlib.Path(args.prefix).resolve())
    if args.then:
        commands += "\n" + args.then
    proc = subprocess.Popen(["bash", "-euo", "pipefail", "-c", commands], cwd=args.cwd,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    printed = []
    for line in proc.stdout:  # echoed as it comes: a build takes minutes
        sys.stdout.write(line)
        printed.append(line)
    if proc.wait() != 0:
        sys.exit(f"{DOC.name}: the commands failed (exit code {proc.returncode})")
    missing = missing_output(doc, "".join(printed))
    if missing:
        sys.exit(f"{DOC.name}: the commands did not print, numbers aside:\n  " + "\n  ".join(missing))
    print(f"{DOC.name}: the commands ran as written and printed what the page shows")


if __name__ == "__main__":
    main()
