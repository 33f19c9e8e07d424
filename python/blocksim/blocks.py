"""One class per registered block type, for ``help()`` and completion.

``help(blocksim.blocks.PID)`` shows the type's summary, parameters (default, unit, meaning) and
ports, all from the registry; ``d.add(blocksim.blocks.PID, "pid", kp=2)`` or
``d.add(blocksim.blocks.PID(kp=2), "pid")`` adds one. Types from plugins loaded later
(``blocksim.load_plugin``) appear here too.
"""
# The module's own names would hide block types of the same name: keep them few.
import typing as _typing

from . import _core
from . import block_docs as _docs


class BlockType:
    """Base of the classes in ``blocksim.blocks``: an instance holds a block type and
    parameters, for ``Diagram.add(instance, name)`` (which checks them)."""

    type_name: _typing.ClassVar[str] = ""

    def __init__(self, **params: _typing.Any) -> None:
        self.params: dict[str, _typing.Any] = params

    @classmethod
    def describe(cls) -> "_docs.BlockDescription":
        return _docs.describe(cls.type_name)

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.params.items())
        return f"blocksim.blocks.{self.type_name}({args})"


_classes: dict[str, type[BlockType]] = {}


def _class_for(name: str) -> type[BlockType]:
    info = _core.block_info(name)  # unknown: DiagramError with a "did you mean" hint
    canonical = info["type"]  # an alias ("TransferFcn") gives its type's class
    if canonical not in _classes:
        _classes[canonical] = type(canonical, (BlockType,), {
            "__doc__": _docs.docstring(info), "__module__": __name__, "type_name": canonical})
    return _classes[canonical]


def __getattr__(name: str) -> type[BlockType]:
    if name.startswith("__"):  # import machinery and copy/pickle probes
        raise AttributeError(name)
    try:
        return _class_for(name)
    except _core.DiagramError as e:
        raise AttributeError(f"blocksim.blocks has no block type {name!r}: {e}") from None


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_core.block_types()))
