"""Block-type documentation from the registry: ``describe()`` (the text of ``blocksim describe
TYPE``, shown as a table in Jupyter) and the docstrings of ``blocksim.blocks``."""
from __future__ import annotations

import html
import json
from typing import Any, Callable

from . import _core


def _value(v: Any) -> str:
    return json.dumps(v)  # as the registry's text shows defaults: "bdf", [1, 2], 0.5


def _port_rows(info: dict[str, Any]) -> list[tuple[str, str, str, str]]:
    """(port, direction, width, notes) at default parameters; [] when the type has none."""
    rows = [(n, "in", str(w), "optional" if optional else "")
            for n, w, optional in info["inputs"] or ()]
    rows += [(n, "out", str(w), "" if through else "no direct feedthrough")
             for n, w, through in info["outputs"] or ()]
    return rows


def _param_rows(info: dict[str, Any]) -> list[tuple[str, str, str, str, str, str]]:
    return [(p["name"], p["kind"], _value(p["default"]), p["unit"], p["allowed"], p["doc"])
            for p in info["params"]]


_PARAM_HEAD = ("parameter", "kind", "default", "unit", "allowed", "meaning")
_PORT_HEAD = ("port", "direction", "width (default parameters)", "notes")


def _table(head: tuple[str, ...], rows: list, cell: Callable[[str], str], row: Callable[[list[str], str], str],
           rule: str = "") -> str:
    """The header row, then `rule` (Markdown's |---|), then the rows."""
    return (row([cell(c) for c in head], "th") + rule
            + "".join(row([cell(c) for c in r], "td") for r in rows))


class BlockDescription(str):
    """What ``blocksim.describe(type)`` returns: the text of ``blocksim describe TYPE`` (a
    ``str``, so printing and searching it work as before), rendered as tables of parameters and
    ports in Jupyter; the same facts as data in ``.info`` (see ``blocksim._core.block_info``)."""

    info: dict[str, Any]

    def __new__(cls, type: str) -> "BlockDescription":
        info = _core.block_info(type)
        self = super().__new__(cls, info["text"])
        self.info = info
        return self

    def __reduce__(self) -> tuple:  # pickles (and copies) as the plain text
        return (str, (str(self),))

    @property
    def type(self) -> str:
        return self.info["type"]

    @property
    def summary(self) -> str:
        return self.info["doc"]

    def _repr_html_(self) -> str:
        def row(cells: list[str], tag: str) -> str:
            return "<tr>" + "".join(f"<{tag}>{c}</{tag}>" for c in cells) + "</tr>\n"

        def cell(text: str) -> str:
            return html.escape(text)

        out = f"<p><b>{cell(self.type)}</b>: {cell(self.summary)}</p>\n"
        for head, rows in ((_PARAM_HEAD, _param_rows(self.info)),
                           (_PORT_HEAD, _port_rows(self.info))):
            if rows:
                out += "<table>\n" + _table(head, rows, cell, row) + "</table>\n"
        return out

    def _repr_markdown_(self) -> str:
        def row(cells: list[str], tag: str) -> str:
            return "| " + " | ".join(cells) + " |\n"

        def cell(text: str) -> str:
            return text.replace("|", "\\|")

        out = f"**{self.type}**: {cell(self.summary)}\n\n"
        for head, rows in ((_PARAM_HEAD, _param_rows(self.info)),
                           (_PORT_HEAD, _port_rows(self.info))):
            if rows:
                out += _table(head, rows, cell, row, "|---" * len(head) + "|\n") + "\n"
        return out


def describe(type: str) -> BlockDescription:
    """A block type's summary, ports (at default parameters) and parameters: a ``str`` to print,
    a table in Jupyter. ``blocksim.block_types()`` lists the types; ``help(blocksim.blocks.PID)``
    shows the same."""
    return BlockDescription(type)


def docstring(info: dict[str, Any]) -> str:
    """The docstring of ``blocksim.blocks.<type>``, in NumPy style."""
    name = info["type"]
    lines = [f"{name}: {info['doc']}", ""]
    if info["aliases"]:
        lines += [f"Also accepted under Simulink's name: {', '.join(info['aliases'])}.", ""]
    example = ", ".join(f"{p['name']}=..." for p in info["params"][:2])
    lines += ["Add one with ``d.add(blocksim.blocks.%s, \"name\"%s)`` or ``d.add(\"%s\", ...)``."
              % (name, ", " + example if example else "", name), ""]
    if info["params"]:
        lines += ["Parameters", "----------"]
        for pname, kind, default, unit, allowed, doc in _param_rows(info):
            lines.append(f"{pname} : {kind}{', ' + unit if unit else ''}, default {default}")
            lines.append(f"    {doc}{'; allowed: ' + allowed if allowed else ''}")
        lines.append("")
    ports = _port_rows(info)
    if ports:
        lines += ["Ports (at default parameters)", "-----------------------------"]
        lines += [f"{port} : {direction}, width {width}{', ' + notes if notes else ''}"
                  for port, direction, width, notes in ports]
        lines += ["", f"States: {info['states']} continuous, {info['discrete_states']} discrete."]
    return "\n".join(lines) + "\n"
