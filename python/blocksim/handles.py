"""Block and port handles: ``pid = d.add("PID", "pid")`` is the name "pid" (a ``str``, so code
that treats it as one keeps working) whose ports are attributes: ``pid.u`` is "pid.u"."""
from __future__ import annotations

import builtins
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from . import _core

if TYPE_CHECKING:
    from .diagram import Diagram


class NoPortError(_core.DiagramError, AttributeError):
    """``pid.nope``: no such port, or the block was removed. A DiagramError that ``hasattr()``
    and ``getattr(handle, name, default)`` treat as a missing attribute."""


class NoPortKeyError(_core.DiagramError, KeyError):
    """``pid["nope"]``: no such port, or the block was removed (a DiagramError and a KeyError)."""

    def __str__(self) -> str:  # the message, not KeyError's repr of it
        return str(self.args[0]) if self.args else ""


@dataclass(frozen=True)
class BlockPorts:
    """A block's ports with their widths, in order: ``{"r": 1, "y": 1}``."""

    inputs: dict[str, int]
    outputs: dict[str, int]

    def __str__(self) -> str:
        def names(ports: dict[str, int]) -> str:
            return ", ".join(f"{n}[{w}]" for n, w in ports.items()) or "none"
        return f"inputs: {names(self.inputs)}; outputs: {names(self.outputs)}"


class PortRef(str):
    """A port as "block.port" (a ``str``), with ``.block`` and ``.port``."""

    block: "BlockRef"
    port: str

    def __new__(cls, block: "BlockRef", port: str) -> "PortRef":
        self = super().__new__(cls, f"{block}.{port}")
        self.block, self.port = block, port
        return self

    def __reduce__(self) -> tuple:  # pickles as the plain name
        return (str, (str(self),))


class BlockRef(str):
    """A block of a diagram: its name (a ``str``), with its ports as attributes (``pid.r``,
    ``pid.u``; ``pid["name"]`` for a port whose name is a ``str`` method or starts with "_").
    ``dir()`` lists the ports; the ports are read from the diagram each time, so they follow
    ``set_params``."""

    _diagram: "Diagram"

    def __new__(cls, name: str, diagram: "Diagram") -> "BlockRef":
        self = super().__new__(cls, name)
        self._diagram = diagram
        return self

    def __reduce__(self) -> tuple:  # pickles as the plain name, without the diagram
        return (str, (str(self),))

    @property
    def ports(self) -> BlockPorts:
        return self._diagram.ports(self)

    @property
    def type(self) -> str:
        return self._diagram.block_type(self)

    def _port(self, port: str, error: builtins.type[Exception]) -> PortRef:
        try:
            ports = self.ports
        except _core.Error as e:  # the block was removed: hasattr() says False, not raises
            raise error(str(e)) from None
        if port in ports.inputs or port in ports.outputs:
            return PortRef(self, port)
        raise error(f'block "{self}" ({self.type}) has no port "{port}"; {ports}')

    def __getattr__(self, port: str) -> PortRef:
        if port.startswith("_"):  # private names and protocol probes (copy, numpy, IPython)
            raise AttributeError(port)
        return self._port(port, NoPortError)

    def __getitem__(self, key: Any) -> Any:
        if isinstance(key, str):
            return self._port(key, NoPortKeyError)
        return str.__getitem__(self, key)  # indexing and slicing the name, as a str

    def __dir__(self) -> list[str]:
        try:
            ports = self.ports
        except _core.Error:
            return sorted(super().__dir__())
        return sorted(set(super().__dir__()) | set(ports.inputs) | set(ports.outputs))
