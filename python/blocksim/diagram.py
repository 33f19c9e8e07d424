"""The Python face of a diagram: building, loading, saving, simulating, notebook display."""
from __future__ import annotations

import builtins
import inspect
import json
import os
import shutil
import subprocess
import warnings
from typing import Any, Iterable, Mapping

from . import _core
from .blocks import BlockType
from .handles import BlockPorts, BlockRef

# How messages name an entry of simulate(params=...) ("%" stands for its key).
_PARAMS_SYNTAX = 'params={"%": ...}'
_SOLVER_ALIASES = {"BDF": "bdf", "Adams": "adams", "bdf": "bdf", "adams": "adams"}


class Diagram:
    """Blocks by name and their connections, plus default simulation settings.

    Every block, built-in or plugin, is created through the registry:
    ``pid = d.add("PID", "pid", kp=17, ki=200)``; Python-defined blocks (subclasses of
    ``blocksim.Block``) go in with ``d.add_block(name, block)``. Adding returns a handle, the
    block's name with its ports as attributes: ``d.connect(ref.y, pid.r)``; ``d["pid"]`` gives
    it again.
    """

    _document: Any  # the parsed file, between _from_core and load()

    def __init__(self, description: str = ""):
        self._d = _core.Diagram()
        self.options: dict[str, Any] = _core.default_options()
        self.description = description
        self.parameters: dict[str, Any] = {}
        self.metadata: Any = None  # the file's free "metadata" (layout, figure panels, ...)
        self._source: tuple | None = None  # (kind, payload, base_dir) when loaded
        self._python_blocks: dict[str, Any] = {}
        self.plugins: list[str] = []  # the plugin libraries the file listed (resolved paths)
        self.notes: list[str] = []  # what loading noted (a Simulink name, loaded as blocksim's)

    # --- building ---
    def add(self, type: str | builtins.type[BlockType] | BlockType, name: str,
            **params: Any) -> BlockRef:
        """Add a block of a registered type and return its handle (the name, a ``str``, whose
        attributes are its ports: ``pid.u`` is "pid.u").

        ``type`` is a type's name ("PID"), a class of ``blocksim.blocks`` (``blocksim.blocks.PID``)
        or an instance of one holding parameters (``blocksim.blocks.PID(kp=2)``; ``params``
        add to them). ``blocksim.block_types()`` lists the types, ``blocksim.describe("PID")`` or
        ``help(blocksim.blocks.PID)`` documents one. Simulink's names such as "TransferFcn" are
        accepted with a warning."""
        if isinstance(type, BlockType):
            params = {**type.params, **params}
            type = type.type_name
        elif inspect.isclass(type) and issubclass(type, BlockType):
            type = type.type_name
        self._d.add(type, name, params)
        if self._d.block_type(name) != type:
            warnings.warn(f'"{type}" is Simulink\'s name; added as {self._d.block_type(name)}',
                          stacklevel=2)
        self._source = None
        return BlockRef(name, self)

    def add_block(self, name: str, block: "_core.Block", type: str | None = None) -> BlockRef:
        """Add a Python-defined block (a ``blocksim.Block`` subclass instance); returns its
        handle."""
        self._d.add_block(name, block, type or block.__class__.__name__)
        self._python_blocks[name] = block
        self._source = None
        return BlockRef(name, self)

    def add_subsystem(self, name: str, diagram: "Diagram") -> BlockRef:
        """Add ``diagram`` (copied) as a block; its Inport/Outport blocks become the ports.
        Returns its handle."""
        self._d.add_subsystem(name, diagram._d)
        self._source = None
        return BlockRef(name, self)

    def set_params(self, name: str, **params) -> None:
        """Change parameters of block ``name`` in place: the block is re-created with them and
        its connections checked again (the diagram is unchanged when that fails)."""
        self._d.set_params(name, params)
        self._source = None

    def connect(self, src: str, *dsts: str) -> None:
        """Connect output ``src`` ("block.port", or a handle's port: ``ref.y``) to one or more
        inputs."""
        if not dsts:
            raise TypeError("connect(src, dst, ...) needs at least one destination")
        for dst in dsts:
            self._d.connect(src, dst)
        self._source = None

    def disconnect(self, *ports: str) -> None:
        """Remove a connection: ``disconnect(dst)`` the one into input ``dst``,
        ``disconnect(src, dst)`` the one from ``src`` to ``dst`` (an error when ``dst`` is
        driven by something else). Raises DiagramError when there is no such connection."""
        if len(ports) not in (1, 2):
            raise TypeError("disconnect(dst) or disconnect(src, dst)")
        self._d.disconnect(*ports)
        self._source = None

    def remove(self, *names: str) -> None:
        """Remove the named blocks and every connection into or out of them, in one pass
        (``d.remove("a", "b")``). DiagramError, with a "did you mean", for an unknown name, and
        then nothing is removed."""
        self._d.remove([str(n) for n in names])
        for name in names:
            self._python_blocks.pop(str(name), None)
        self._source = None

    # --- inspection ---
    @property
    def blocks(self) -> list[str]:
        return self._d.block_names()

    def block(self, name: str) -> BlockRef:
        """The handle of block ``name`` (also ``d[name]``); DiagramError for an unknown name."""
        self._d.block_type(name)  # checks the name, with a "did you mean" hint
        return BlockRef(name, self)

    __getitem__ = block

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and self._d.has_block(name)

    def block_type(self, name: str) -> str:
        return self._d.block_type(name)

    def ports(self, name: str) -> BlockPorts:
        """Block ``name``'s inputs and outputs, each a dict port name -> width, in order."""
        p = self._d.ports(name)
        return BlockPorts(dict(p["inputs"]), dict(p["outputs"]))

    def block_params(self, name: str) -> dict:
        return self._d.block_params(name)

    @property
    def connections(self) -> list[tuple[str, str]]:
        return self._d.connections()

    # --- running ---
    def simulate(self, t_end: float | None = None, dt: float | None = None, *,
                 params: Mapping[str, Any] | None = None, **options) -> "_core.Result":
        """Simulate and return a Result.

        ``t_end`` and ``dt`` (the output step, also ``dt=`` by keyword) are shortcuts; every
        other keyword is a simulation setting, listed below from the engine's table (the same
        settings as the "simulation" object of a diagram file). ``params`` overrides diagram
        parameters ("Kp") or block parameters ("pid.kp") for this run. ``initial_state`` (a
        Snapshot such as ``r.final_state``, or the path of a saved one) continues a run from it,
        at its time; ``x0={"block": [...]}`` sets blocks' initial continuous states.

        Raises ParamError (a ValueError) for a bad setting, SolverError (with ``.result``, the
        partial result) when the run fails or its timeout is spent, and Interrupted (a
        KeyboardInterrupt, with ``.result``) on Ctrl-C. Releases the GIL while it runs.

        Settings:
        """
        diagram, opts = self._run_setup(t_end, dt, params=params, **options)
        return _core.simulate(diagram, opts)

    def _run_setup(self, t_end: float | None = None, dt: float | None = None, *,
                   params: Mapping[str, Any] | None = None, **options) -> tuple:
        """(the core diagram, the settings dict) that ``simulate`` with these arguments runs."""
        opts = dict(self.options)
        if t_end is not None:
            opts["t_end"] = t_end
        if dt is not None:
            opts["output_step"] = dt
        if "solver" in options:
            options["solver"] = _SOLVER_ALIASES.get(options["solver"], options["solver"])
        if "dt" in options:
            options["output_step"] = options.pop("dt")
        opts.update(options)
        state = opts.get("initial_state")
        if isinstance(state, (str, os.PathLike)):
            opts["initial_state"] = state = _core.Snapshot.load(os.fspath(state))
        if isinstance(state, _core.Snapshot) and "t_start" not in options:
            opts["t_start"] = state.t  # a continuation starts where its snapshot was taken
        diagram = self._d
        if params:
            diagram = self._with_overrides(params)._d
        return diagram, opts

    def compile(self) -> "_core.Model":
        """The compiled model, for repeated runs with ``blocksim._core.simulate_model``
        (compiled for this diagram's settings: ``algebraic_loops`` decides how loops are)."""
        return _core.Model(self._d, dict(self.options))

    def _with_overrides(self, params: Mapping[str, Any]) -> "Diagram":
        """A copy with ``params`` applied: block parameters ("pid.kp") are set in place on a
        copy (any diagram, Python blocks too); diagram parameters ("Kp") are re-evaluated from
        the document parsed at load, without reading the file again."""
        diagram_params = {k: v for k, v in params.items() if "." not in k}
        if diagram_params:
            if self._python_blocks or not self._source:
                raise _core.DiagramError(
                    "params= with diagram parameters needs a diagram loaded from a file or dict "
                    "(without Python-defined blocks); set block parameters (\"block.param\") "
                    "instead")
            _, (origin, doc), base_dir = self._source
            copy = _from_core(*_core.load_json(doc, origin, base_dir, dict(params), False,
                                               _PARAMS_SYNTAX), report_notes=False)
            copy._source = self._source
            return copy
        copy = Diagram(self.description)
        copy.__dict__.update({k: v for k, v in self.__dict__.items() if k != "_d"})
        copy._d = self._d.copy()
        for target, value in params.items():
            try:  # read as a file's "params" are: expressions of self.parameters, text as is
                _core.set_block_parameter(copy._d, target, value, dict(self.parameters))
            except _core.Error as e:  # say which entry of params= it was
                raise builtins.type(e)(_PARAMS_SYNTAX.replace("%", target) + ": " + str(e)) \
                    from None
        return copy

    # --- saving and display ---
    def to_dict(self) -> dict:
        return self._d.to_json(self.options, self.description)

    def save(self, path: str | os.PathLike) -> None:
        """Write the diagram (parameters evaluated, subsystems inline) as JSON, whole or not at
        all (a blocksim.Error names the path and the reason)."""
        _core.write_file(os.fspath(path), (json.dumps(self.to_dict(), indent=2) + "\n").encode())

    def to_dot(self) -> str:
        return self._d.to_dot()

    def _repr_svg_(self) -> str | None:
        """A picture of the diagram in Jupyter (needs Graphviz's ``dot``)."""
        dot = shutil.which("dot")
        if not dot:
            return None
        r = subprocess.run([dot, "-Tsvg"], input=self.to_dot(), capture_output=True, text=True,
                           timeout=30)
        return r.stdout if r.returncode == 0 else None

    def __repr__(self) -> str:
        return (f"<blocksim.Diagram {len(self.blocks)} blocks, {len(self.connections)} "
                f"connections{': ' + self.description[:60] if self.description else ''}>")


def load(source: str | os.PathLike | Mapping, overrides: Mapping[str, Any] | None = None,
         base_dir: str = ".", *, allow_plugins: bool = False, **parameters) -> Diagram:
    """Load a diagram from a JSON file or a dict.

    Keyword arguments override diagram parameters (``load(path, Kp=20)``); ``overrides`` also
    takes block parameters (``{"pid.kp": 20}``). The plugin libraries a diagram lists are code:
    they are loaded only with ``allow_plugins=True`` (or when already loaded with
    ``blocksim.load_plugin``); otherwise loading fails naming the library.
    """
    ov = dict(overrides or {})
    ov.update(parameters)
    # Messages name a bad override as it was passed (one spelling per call: the keywords' when
    # only keywords were given).
    syntax = "load(..., %=...)" if parameters and not overrides else 'overrides={"%": ...}'
    if isinstance(source, Mapping):
        d = _from_core(*_core.load_json(dict(source), "<dict>", base_dir, ov, allow_plugins,
                                        syntax))
        d._source = ("dict", ("<dict>", dict(source)), base_dir)
    else:
        path = os.fspath(source)
        d = _from_core(*_core.load_file(path, ov, allow_plugins, syntax))
        # The document as parsed, so that params= re-evaluates it without reading the file again.
        d._source = ("file", (path, d._document), os.path.dirname(path) or ".")
    del d._document
    return d


def _from_core(core, options, info, report_notes: bool = True) -> Diagram:
    """The Diagram of a core load. Its notes (e.g. a Simulink name, loaded as blocksim's; one per
    name per load) are warned once, on the user's load, not on the reloads of params=."""
    if report_notes:
        for note in info.get("notes", ()):
            warnings.warn(note, stacklevel=3)
    d = Diagram(info["description"])
    d.notes = list(info.get("notes", ()))
    d._d = core
    d.options = options
    d.parameters = info["parameters"]
    d.metadata = info["metadata"]
    d.plugins = list(info["plugins"])
    d._document = info["source"]
    return d


# The settings in simulate()'s docstring come from the engine's table, like the file format's.
Diagram.simulate.__doc__ = (Diagram.simulate.__doc__ or "") + "\n".join(
    "        " + line for line in _core.simulation_settings().splitlines()[1:])
