"""Structured mutation fuzzing of the loader and the simulator (issue 10, item 9).

Mutants of the shipped diagrams (diagrams/**/*.json): keys deleted or duplicated, values of
another kind, extreme numbers, long strings, deep nesting, unknown block types, renamed ports,
extra and looping connections, subsystems that include themselves or odd paths, absurd
simulation settings and parameter expressions. They go through the CLI (`blocksim validate` in
batches, `blocksim run` for a sample of those that validate) and the Python API, each in a
subprocess with a timeout, so a crash or a hang is caught rather than taking pytest down.

Every input must give exit code 0, 1 or 2 (never a signal), a message that names the file for 2
and "simulation failed" for 1, and no sign of a crash or of an exception that escaped the error
hierarchy. A failing mutant is saved (the directory is in the failure message, with the JSON).

    FUZZ_SEED=123     the RNG seed (default: today's date, printed)
    FUZZ_SECONDS=45   the time budget for the whole test
    FUZZ_SAVE_DIR=d   where failing mutants are copied (default: pytest's tmp_path)
"""
import copy
import datetime
import json
import math
import os
import pathlib
import random
import re
import shutil
import subprocess
import sys
import textwrap
import time

import pytest

from conftest import CLI, ROOT

SEED = int(os.environ.get("FUZZ_SEED") or datetime.date.today().strftime("%Y%m%d"))
BUDGET = float(os.environ.get("FUZZ_SECONDS") or 45)
BATCH = 40  # files per `blocksim validate`
BATCH_TIMEOUT = 20  # seconds per subprocess
RUN_TIMEOUT = 20
MAX_TEXT = 4 << 20  # characters per mutant file
SLOW = 5  # seconds: loading one file may not take longer (a batch that does is split up)
SIM_WALL = 2  # the run's own wall-clock budget (--timeout / simulate(timeout=))

SEEDS = sorted((ROOT / "diagrams").rglob("*.json"))

# Text that means something crashed or escaped the blocksim::Error hierarchy. "internal:" is
# how the engine words its own consistency failures ("every internal step" is a normal word).
FORBIDDEN = ["terminate called", "Segmentation", "AddressSanitizer", "LeakSanitizer",
             "runtime error:", "bad_alloc", "std::", "basic_string", "vector::", "[json.exception",
             "internal:", "Aborted", "core dumped", "stack overflow", "Traceback"]


# --- JSON with what Python's json cannot write: duplicate keys, raw number text ---------------

class Raw(str):
    """Literal JSON text, written as is ("1e400", "NaN", a truncated document)."""


class Pairs(list):
    """An object as (key, value) pairs: keys may repeat."""


def dump(v):
    parts = []
    _dump(v, parts.append)
    return "".join(parts)


def _dump(v, write):
    if isinstance(v, Raw):
        write(str(v))
    elif isinstance(v, (Pairs, dict)):
        write("{")
        for i, (k, x) in enumerate(v if isinstance(v, Pairs) else v.items()):
            write(", " if i else "")
            write(json.dumps(str(k)) + ": ")
            _dump(x, write)
        write("}")
    elif isinstance(v, list):
        write("[")
        for i, x in enumerate(v):
            write(", " if i else "")
            _dump(x, write)
        write("]")
    elif isinstance(v, float) and not math.isfinite(v):
        write("NaN" if v != v else ("1e400" if v > 0 else "-1e400"))
    else:
        write(json.dumps(v))


# --- the mutator ---------------------------------------------------------------------------

WEIRD_NUMBERS = [1e308, -1e308, -1, 0, 1e-320, 5e-324, 1e-300, -0.0, 2**53, 2**53 + 1, 2**63,
                 2**64, -2**63, 123456789012345, 0.1, 1e15, 1e16, 3.5, -7, Raw("1e400"),
                 Raw("-1e400"), Raw("NaN"), Raw("Infinity"), Raw("1E+308"), Raw("0e0"),
                 Raw("-0"), Raw("1e-400"), Raw("00"), Raw("1."), Raw(".5"), Raw("+1"), True, False]
EXPRESSIONS = ["1/0", "0/0", "sqrt(-1)", "log(0)", "pi=3", "3,4", "a=1", "1,2,3", "",
               " ", "(" * 500 + "1" + ")" * 500, "(" * 300 + "1", "1e400", "1e308*10",
               "2^1e10", "-(-(-(1)))", "sin(", "max()", "min(1)", "sum(1,2)", "1?2:3",
               "nope", "nope*2", "pi", "e", "inf", "-inf", "+inf", "Infinity", "NaN", "nan",
               "1+" * 2000 + "1", "x" * 10001, "1" * 400, "\u0000", "1\u00002", "\u00e9t\u00e9",
               "rnd()", "_", "1 2", "#", "'", "\"", "\\", "$", "1==1", "1!=1", "1<2", "a<b",
               "sqrt(sqrt(sqrt(-0)))", "abs(-1e308)*2", "avg()", "1/3", "2*pi*1e-300"]
STRINGS = ["", " ", "x" * 300, "y" * 100000, "\u0000", "\u00e9", "\U0001f600", "../" * 50,
           "a.b.c", ".", "..", "/", "\\", "\t\n", "inf", "-inf", "nan", "true", "null",
           "0", "1e400", "None", "Subsystem", "Inport", "Outport", "$ref", "%s%n%x"]
TYPES = ["Gian", "", "pid", "PID ", " PID", "Subsystem", "Inport", "Outport", "Custom",
         "Gain\u0000", "Python", "x" * 500, "Step", "Gain", "Integrator", "TransportDelay",
         "StateSpace", "Sum", "Mux", "Demux", "Product", "TimeTable", "UnitDelay",
         "ZeroOrderHold", "PID", "DelayRobustSMC", "StepInfo", "HitCrossing", "Recorder"]
PORTS = ["u", "y", "r", "e", "V", "load", "u1", "u2", "u3", "y1", "y2", "x", "x_dot", "y_dot",
         "y_pred", "position", "velocity", "torque", "count", "t_last", "slope", "rate", "v",
         "", "0", "u.u", "y/", "*"]
FILE_PATHS = ["", ".", "..", "/", "/dev/zero", "/dev/null", "/dev/stdin", "/dev/tty",
              "/proc/self/status", "/proc/self/mem", "/etc/passwd", "/nonexistent.json",
              "subsystems", "subsystems/", "missing.json", "subsystems/../subsystems/.",
              "a\u0000b.json", "x" * 5000, "../" * 100 + "etc/hostname", "~/x.json",
              str(ROOT / "README.md"), str(ROOT / "pyproject.toml"), str(ROOT / "diagrams")]
SIM_KEYS = ["t_start", "t_end", "solver", "rtol", "atol", "max_step", "initial_step",
            "max_steps", "output_step", "output_times", "log_steps", "log_events",
            "max_consecutive_events", "max_samples", "timeout", "tend", "log"]


def nodes(v, path=()):
    """(parent, key, value) for every value under v, parents first."""
    out = []
    if isinstance(v, (Raw, Pairs)):
        return out
    if isinstance(v, dict):
        for k in list(v):
            out.append((v, k, v[k]))
            out.extend(nodes(v[k]))
    elif isinstance(v, list):
        for i, x in enumerate(v):
            out.append((v, i, x))
            out.extend(nodes(x))
    return out


def blocks_of(doc):
    """Every block object, also those of inline subsystems."""
    found = []
    for _, k, v in [(None, None, doc)] + nodes(doc):
        if isinstance(v, dict) and isinstance(v.get("blocks"), list):
            found.extend(b for b in v["blocks"] if isinstance(b, dict))
    return found


def diagrams_of(doc):
    return [v for _, _, v in [(None, None, doc)] + nodes(doc)
            if isinstance(v, dict) and "blocks" in v]


def some_value(rng, depth=0):
    kind = rng.randrange(7)
    if kind == 0:
        return rng.choice(WEIRD_NUMBERS)
    if kind == 1:
        return rng.choice(STRINGS + EXPRESSIONS)
    if kind == 2:
        return [] if depth > 1 else [some_value(rng, depth + 1) for _ in range(rng.randrange(4))]
    if kind == 3:
        return {} if depth > 1 else {rng.choice(SIM_KEYS + ["name", "type", "k"]):
                                     some_value(rng, depth + 1)}
    if kind == 4:
        return None
    if kind == 5:
        return rng.choice([True, False])
    return rng.choice(["1.0", 1, [1, 2], [[1, 0], [0, 1]], {"a": 1}, "u", "y"])


def other_kind(rng, v):
    """A value of another JSON kind than v."""
    options = [0.5, -3, "text", "2*pi", [1, 2], [[1]], {"k": 1}, {}, [], None, True]
    kinds = {type(v)}
    return rng.choice([o for o in options if type(o) not in kinds] or options)


def nested(rng, depth, inner=1):
    v = inner
    for _ in range(depth):
        v = [v] if rng.random() < 0.8 else {"a": v}
    return v


class Mutator:
    def __init__(self, rng, name, directory):
        self.rng = rng
        self.name = name  # the mutant's file name, for self-inclusion
        self.dir = directory
        self.companions = {}  # extra files the mutant refers to: name -> text
        self.log = []

    def pick(self, items):
        return self.rng.choice(items) if items else None

    def any_node(self, doc):
        return self.pick(nodes(doc))

    # Each operator returns a note of what it did, or None when it could not apply.
    def delete_key(self, doc):
        objs = [v for _, _, v in nodes(doc) if isinstance(v, dict) and v] + [doc]
        o = self.pick([x for x in objs if x])
        if not o:
            return None
        k = self.pick(list(o))
        del o[k]
        return f"delete {k!r}"

    def duplicate_key(self, doc):
        n = self.pick([(p, k, v) for p, k, v in nodes(doc) if isinstance(v, dict) and v])
        if not n:
            return None
        p, k, v = n
        pairs = Pairs(v.items())
        dk, dv = self.pick(list(pairs))
        pairs.insert(self.rng.randrange(len(pairs) + 1),
                     (dk, dv if self.rng.random() < 0.5 else some_value(self.rng)))
        p[k] = pairs
        return f"duplicate key {dk!r}"

    def swap_kind(self, doc):
        n = self.any_node(doc)
        if not n:
            return None
        p, k, v = n
        p[k] = other_kind(self.rng, v)
        return f"{k!r}: {type(v).__name__} -> {type(p[k]).__name__}"

    def weird_number(self, doc):
        nums = [(p, k) for p, k, v in nodes(doc)
                if isinstance(v, (int, float)) and not isinstance(v, bool)]
        nums = nums or [(p, k) for p, k, _ in nodes(doc)]
        p, k = self.pick(nums) or (None, None)
        if p is None:
            return None
        p[k] = self.pick(WEIRD_NUMBERS)
        return f"{k!r} = {dump(p[k])}"

    def long_string(self, doc):
        strs = [(p, k) for p, k, v in nodes(doc) if isinstance(v, str)]
        p, k = self.pick(strs) or (None, None)
        if p is None:
            return None
        n = self.rng.choice([201, 1000, 65536, 300000])
        p[k] = self.rng.choice(["a", "_", "\u00e9", "1", "(", "."]) * n
        return f"{k!r}: string of {n}"

    def deep_nest(self, doc):
        n = self.any_node(doc)
        if not n:
            return None
        p, k, _ = n
        depth = self.rng.choice([20, 100, 250, 255, 256, 257, 300])
        p[k] = nested(self.rng, depth)
        return f"{k!r}: nested {depth}"

    def block_type(self, doc):
        b = self.pick(blocks_of(doc))
        if not b:
            return None
        b["type"] = self.pick(TYPES)
        return f"type -> {b['type'][:20]!r}"

    def block_name(self, doc):
        b = self.pick(blocks_of(doc))
        if not b:
            return None
        others = [x.get("name") for x in blocks_of(doc) if isinstance(x.get("name"), str)]
        b["name"] = self.pick(others + ["", "1a", "a.b", "a/b", "x" * 300, "é", "_", "pi"])
        return f"name -> {str(b['name'])[:20]!r}"

    def connections(self, doc):
        """Renamed ports, extra, duplicated, self-looping, subsystem-port connections."""
        d = self.pick(diagrams_of(doc))
        if not d:
            return None
        cs = d.setdefault("connections", [])
        if not isinstance(cs, list):
            return None
        names = [b.get("name") for b in d.get("blocks", [])
                 if isinstance(b, dict) and isinstance(b.get("name"), str)] or ["nobody"]
        subs = [b.get("name") for b in d.get("blocks", []) if isinstance(b, dict)
                and b.get("type") == "Subsystem" and isinstance(b.get("name"), str)]
        op = self.rng.randrange(8)
        ref = lambda b: b if self.rng.random() < 0.15 else f"{b}.{self.pick(PORTS)}"  # noqa: E731
        if op == 0 and cs:  # rename a port
            i = self.rng.randrange(len(cs))
            cs[i] = [ref(self.pick(names)), ref(self.pick(names))]
            return "renamed connection"
        if op == 1 and cs:  # duplicate one
            cs.append(copy.deepcopy(self.pick(cs)))
            return "duplicated connection"
        if op == 2:  # self-loop
            b = self.pick(names)
            cs.append([f"{b}.{self.pick(['y', 'u', 'position', 'y1'])}",
                       f"{b}.{self.pick(['u', 'y', 'r', 'V', 'u1'])}"])
            return f"self-loop on {b}"
        if op == 3 and subs:  # a subsystem's ports, and paths into it
            s = self.pick(subs)
            cs.append(self.pick([[f"{s}.y", f"{s}.u"], [f"{s}.u", f"{s}.y"],
                                 [f"{s}/lag.y", f"{s}.u"], [f"{self.pick(names)}.y", f"{s}/in.u"],
                                 [s, s], [f"{s}.y", f"{s}/out.u"]]))
            return f"subsystem ports of {s}"
        if op == 4:  # many extra
            for _ in range(self.rng.randrange(1, 30)):
                cs.append([ref(self.pick(names)), ref(self.pick(names))])
            return "extra connections"
        if op == 5:  # object form with odd targets
            cs.append({"from": ref(self.pick(names)),
                       "to": self.pick([[], [ref(self.pick(names))] * 3, 7, [None], "",
                                        [ref(self.pick(names)) for _ in range(5)]])})
            return "object connection"
        if op == 6 and cs:  # delete one: an input left undriven
            del cs[self.rng.randrange(len(cs))]
            return "deleted connection"
        cs.append(self.pick([[], ["a"], ["a.y", "b.u", "c.u"], [1, 2], {"from": "a.y"},
                             {"to": "a.u"}, "a.y->b.u", None]))
        return "malformed connection"

    def subsystem_file(self, doc):
        """A subsystem that includes itself, another mutant, an odd path."""
        d = self.pick(diagrams_of(doc)) or doc
        subs = [b for b in blocks_of(doc) if b.get("type") == "Subsystem"]
        op = self.rng.randrange(5)
        if op == 0 or not subs:  # a new block including this very file
            blocks = d.setdefault("blocks", [])
            if not isinstance(blocks, list):
                return None
            blocks.append({"name": f"self{self.rng.randrange(99)}", "type": "Subsystem",
                           "file": self.pick([self.name, "./" + self.name,
                                              "../" + self.dir.name + "/" + self.name])})
            return "includes itself"
        b = self.pick(subs)
        if op == 1:  # a cycle through a companion file
            other = self.name.replace(".json", "_cycle.json")
            self.companions[other] = dump({"version": 1, "blocks": [
                {"name": "back", "type": "Subsystem", "file": self.name}]})
            b["file"] = other
            b.pop("diagram", None)
            return "cycle through a companion"
        if op == 2:  # an odd path
            b["file"] = self.pick(FILE_PATHS)
            b.pop("diagram", None)
            return f"file -> {b['file'][:30]!r}"
        if op == 3:  # a mutated copy of the included file
            src = b.get("file")
            path = (self.dir / src) if isinstance(src, str) else None
            try:
                inner = json.loads(path.read_text()) if path else {"version": 1, "blocks": []}
            except (OSError, ValueError):
                inner = {"version": 1, "blocks": []}
            sub = Mutator(self.rng, self.name, self.dir)
            note = sub.mutate(inner, ops=1)
            comp = self.name.replace(".json", f"_sub{len(self.companions)}.json")
            self.companions[comp] = dump(inner)
            self.companions.update(sub.companions)
            b["file"] = comp
            b.pop("diagram", None)
            return f"mutated included file ({note})"
        # inline the file, or give both, or neither
        src = b.get("file")
        try:
            inner = json.loads((self.dir / src).read_text()) if isinstance(src, str) else {}
        except (OSError, ValueError):
            inner = {}
        which = self.rng.randrange(3)
        if which == 0:
            b.pop("file", None)
            b["diagram"] = inner
        elif which == 1:
            b["diagram"] = inner
        else:
            b.pop("file", None)
            b.pop("diagram", None)
        return "inline/both/neither"

    def simulation(self, doc):
        s = doc.get("simulation")
        if not isinstance(s, dict):
            s = doc["simulation"] = {}
        choices = [
            {"t_start": 1, "t_end": 0.5}, {"t_end": -1}, {"t_end": 0}, {"rtol": 0}, {"rtol": 2},
            {"rtol": 1e-300}, {"atol": -1}, {"atol": 0, "rtol": 1e-15},
            {"output_step": 1e-300}, {"output_step": -1}, {"output_step": 0},
            {"max_steps": 0}, {"max_steps": -5}, {"max_steps": 1}, {"max_steps": 2.5},
            {"max_steps": 1e300}, {"t_end": 1e300, "output_step": 1e-3},
            {"t_end": 1e9, "output_step": 1e-6}, {"t_end": 1e12}, {"t_end": 1e6, "log_steps": True},
            {"t_start": -1e308, "t_end": 1e308}, {"t_start": 1e300, "t_end": 1.0000001e300},
            {"solver": "rk4"}, {"solver": 1}, {"solver": "BDF"}, {"solver": "adams"},
            {"max_step": 1e-300}, {"max_step": -1}, {"initial_step": 1e10},
            {"initial_step": 1e-300}, {"output_times": []}, {"output_times": [3, 2, 1]},
            {"output_times": [-1, 1e300]}, {"output_times": list(range(100000))},
            {"output_times": "0.1"}, {"output_times": [[0.1]]}, {"log_events": True},
            {"log_steps": 1}, {"max_consecutive_events": 0}, {"max_consecutive_events": 1},
            {"max_samples": 1}, {"max_samples": 0}, {"max_samples": 1e16},
            {"timeout": -1}, {"timeout": 1e-9}, {"timeout": 1e300}, {"log": ["nope.y"]},
            {"log": []}, {"log": "x"}, {"tend": 3}, {"t_end": "t_end"}, {"t_end": "1/0"},
            {"t_end": "2*pi"}, {"output_step": "1e-3*(((1)))"},
        ]
        change = self.pick(choices)
        s.update(copy.deepcopy(change))
        return f"simulation {change if len(str(change)) < 80 else list(change)}"

    def parameter_expression(self, doc):
        expr = self.pick(EXPRESSIONS)
        targets = []
        for d in diagrams_of(doc):
            if isinstance(d.get("parameters"), dict):
                targets += [(d["parameters"], k) for k in d["parameters"]]
        for b in blocks_of(doc):
            if isinstance(b.get("params"), dict):
                targets += [(b["params"], k) for k in b["params"]]
        op = self.rng.randrange(4)
        if op == 0 or not targets:  # a new diagram parameter
            table = doc.setdefault("parameters", {})
            if not isinstance(table, dict):
                return None
            name = self.pick(["X", "pi", "e", "sin", "_", "Kp", "a" * 300, "1x", "a.b", ""])
            table[name] = self.pick([expr, name, [expr, 1], {"x": 1}, None, True])
            return f"parameter {name[:20]!r} = {str(table[name])[:40]!r}"
        t, k = self.pick(targets)
        if op == 1:  # a chain or a cycle of names
            table = doc.setdefault("parameters", {})
            if isinstance(table, dict):
                n = self.rng.choice([2, 50, 70, 200])
                for i in range(n):
                    table[f"p{i}"] = f"p{i + 1}*1" if i + 1 < n else self.pick(["p0", "1", "p1"])
                t[k] = "p0"
                return f"parameter chain of {n}"
        if op == 2:  # an array with an expression inside
            t[k] = [expr, 1, "pi"] if self.rng.random() < 0.5 else [[expr], [1, 2]]
            return f"{k!r} = array with {expr[:40]!r}"
        t[k] = expr
        return f"{k!r} = {expr[:40]!r}"

    def many_blocks(self, doc):
        d = self.pick(diagrams_of(doc))
        bl = d.get("blocks") if d else None
        if not isinstance(bl, list) or not bl:
            return None
        b = self.pick(bl)
        n = self.rng.choice([10, 200, 3000])
        n = max(1, min(n, MAX_TEXT // 2 // max(1, len(dump(b)))))  # a few MB at most
        for i in range(n):
            c = copy.deepcopy(b)
            if isinstance(c, dict):
                c["name"] = f"copy{i}"
            bl.append(c)
        return f"{n} copies of a block"

    def tweak_number(self, doc):
        """A plausible but different number: the diagram usually still loads, and runs."""
        nums = [(p, k, v) for p, k, v in nodes(doc)
                if isinstance(v, (int, float)) and not isinstance(v, bool) and k != "version"]
        n = self.pick(nums)
        if not n:
            return None
        p, k, v = n
        p[k] = self.pick([0, -1, 1, 1e6, -1e6, 1e-12, 1e12, v * 1000, -v, v / 1000, v + 1e-9,
                          int(v) + 1 if abs(v) < 1e9 else v])
        return f"{k!r}: {v} -> {p[k]}"

    def mild_simulation(self, doc):
        s = doc.get("simulation")
        if not isinstance(s, dict):
            s = doc["simulation"] = {}
        change = self.pick([{"solver": "adams"}, {"rtol": 1e-3}, {"rtol": 1e-12, "atol": 1e-14},
                            {"max_step": 1e-4}, {"log_steps": True}, {"log_events": True},
                            {"output_times": [0.5, 0.1, 0.1, 0]}, {"initial_step": 1e-9},
                            {"t_end": 100}, {"t_start": -1}, {"t_start": 0.5},
                            {"max_steps": 50}, {"max_consecutive_events": 2},
                            {"max_samples": 10}, {"timeout": 0.01}, {"output_step": 0.3}])
        s.update(change)
        return f"simulation {change}"

    def top_level(self, doc):
        op = self.rng.randrange(6)
        if op == 0:
            doc["version"] = self.pick([2, 0, "1", 1.0, 1.5, None, [1], -1, Raw("1e400")])
            return f"version {doc['version']}"
        if op == 1:
            doc[self.pick(["conections", "Blocks", "", "version ", "block"])] = []
            return "unknown top-level key"
        if op == 2:
            doc["plugins"] = self.pick([["libnope.so"], [1], "x", ["/dev/zero"], [""]])
            return "plugins"
        if op == 3:
            doc["log"] = self.pick([["a.b.c"], [None], [""], ["pid"], "pid", [1e308],
                                    ["x" * 1000] * 50])
            return "log"
        if op == 4:
            doc["description"] = self.pick([1, None, "x" * 1000000, ["a"], {}])
            return "description"
        doc["metadata"] = nested(self.rng, 200)
        return "deep metadata"

    OPS = ["delete_key", "duplicate_key", "swap_kind", "weird_number", "long_string",
           "deep_nest", "block_type", "block_name", "connections", "connections",
           "subsystem_file", "simulation", "simulation", "parameter_expression",
           "parameter_expression", "many_blocks", "top_level"]

    MILD = ["tweak_number", "tweak_number", "mild_simulation", "simulation"]

    def mutate(self, doc, ops=None, mild=False):
        notes = []
        for _ in range(ops or self.rng.choice([1, 1, 1, 2, 2, 3])):
            for _attempt in range(5):
                note = getattr(self, self.pick(self.MILD if mild else self.OPS))(doc)
                if note:
                    notes.append(note)
                    break
        return "; ".join(notes)


class Mutant:
    def __init__(self, index, path, note, companions):
        self.index, self.path, self.note, self.companions = index, path, note, companions

    def text(self, limit=6000):
        t = self.path.read_text(errors="replace")
        return t if len(t) <= limit else t[:limit] + f"... ({len(t)} characters)"

    def names(self):
        """What a message about this file may name: its path, or a file it includes."""
        out = {str(self.path)}
        out.update(f"{self.path.parent}/{c}" for c in self.companions)
        try:
            doc = json.loads(self.path.read_text())
        except (ValueError, OSError, RecursionError):
            return out
        try:
            for b in blocks_of(doc):
                f = b.get("file")
                if isinstance(f, str):
                    # spelt as the loader joins it (pathlib would drop "./" and "//")
                    out.add(f if f.startswith("/") else f"{self.path.parent}/{f}")
        except RecursionError:
            pass
        return out


def make_mutant(base, seeds, index):
    rng = random.Random(SEED * 1_000_003 + index)
    seed = rng.choice(seeds)
    rel = seed.relative_to(ROOT / "diagrams")
    directory = base / rel.parent
    name = f"m{index}_{seed.stem}.json"
    doc = json.loads(seed.read_text())
    mild = rng.random() < 0.3  # mostly still loads: exercises the simulator too
    original = doc
    for _ in range(5):
        doc = copy.deepcopy(original)
        m = Mutator(rng, name, directory)
        note = m.mutate(doc, mild=mild)
        text = dump(doc)
        if len(text) <= MAX_TEXT and all(len(c) <= MAX_TEXT for c in m.companions.values()):
            break
    else:
        text, note, m.companions = dump(original), "unchanged (mutants too large)", {}
    if not mild and rng.random() < 0.03:  # a truncated or garbled document
        cut = rng.randrange(len(text) + 1)
        text = text[:cut] + rng.choice(["", "\u0000", "\xff", "}}}}", ",", "/*", "\ufeff"])
        note += f"; text cut at {cut}"
    path = directory / name
    path.write_text(text, errors="surrogatepass")
    for cname, ctext in m.companions.items():
        (directory / cname).write_text(ctext, errors="surrogatepass")
    return Mutant(index, path, f"seed {rel}: {note}", list(m.companions))


# --- running and judging ----------------------------------------------------------------------

def squeeze(text, limit):
    """Runs of one character shortened ("aaaa...[300000 x 'a']"), then cut to `limit`."""
    text = re.sub(r"(.)\1{40,}", lambda m: m.group(1) * 8 + f"...[{len(m.group(0))} x "
                  f"{m.group(1)!r}]", text, flags=re.S)
    return text if len(text) <= limit else text[:limit] + f"... ({len(text)} characters)"


class Findings:
    def __init__(self, save_dir):
        self.items = []  # (kind, report)
        self.save_dir = save_dir

    def add(self, what, mutant, detail):
        keep = self.save_dir / f"m{mutant.index}"
        keep.mkdir(parents=True, exist_ok=True)
        shutil.copy(mutant.path, keep / mutant.path.name)
        for c in mutant.companions:
            if (mutant.path.parent / c).exists():
                shutil.copy(mutant.path.parent / c, keep / c)
        self.items.append((what, (
            f"--- {what}: mutant {mutant.index} ({squeeze(mutant.note, 300)})\n"
            f"saved: {keep / mutant.path.name} (relative subsystem files resolve from "
            f"{mutant.path.parent}; FUZZ_SEED={SEED})\n"
            f"{textwrap.indent(squeeze(detail.strip(), 1500), '    ')}\n"
            f"JSON:\n{squeeze(mutant.text(10**6), 2500)}\n")))

    def report(self):
        kinds = {}
        for kind, text in self.items:
            kinds.setdefault(kind, []).append(text)
        lines = [f"{len(self.items)} failing mutants (FUZZ_SEED={SEED}), saved in "
                 f"{self.save_dir}:"]
        lines += [f"  {len(v):4d} x {k}" for k, v in kinds.items()]
        for k, v in kinds.items():
            lines += [""] + v[:2]
        return "\n".join(lines)


def forbidden_in(text):
    return [f for f in FORBIDDEN if f in text]


def validated(stdout):
    """Files `validate` accepted: "FILE: ok", or "FILE: ok as far as checked; ..." (blocks of
    plugin types, which validate does not load)."""
    return {m.group(1) for m in re.finditer(r"^(.*): ok(?: as far as checked;.*)?$", stdout,
                                            flags=re.M)}


def judge_validate(batch, r, findings):
    if r.returncode < 0 or r.returncode not in (0, 2):
        return False  # the caller isolates the culprit
    ok = validated(r.stdout)
    bad = forbidden_in(r.stdout + r.stderr)
    if bad:
        return False
    for m in batch:
        if str(m.path) in ok:
            continue
        if not any(n in r.stderr for n in m.names()):
            findings.add("validate: refused without naming the file", m,
                         f"exit {r.returncode}, stderr:\n{r.stderr}")
    if r.returncode == 0 and len(ok) != len(batch):
        findings.add("validate: exit 0 but not every file ok", batch[0], r.stdout + r.stderr)
    return True


def cli(args, timeout):
    """Runs the CLI; waits while another build relinks it (a missing binary or library is not
    the input's fault)."""
    for _ in range(60):
        try:
            r = subprocess.run([CLI, *args], capture_output=True, text=True, errors="replace",
                               timeout=timeout)
        except OSError:  # missing, or "text file busy" while being written
            time.sleep(1)
            continue
        if r.returncode == 127 and "error while loading shared libraries" in r.stderr:
            time.sleep(1)
            continue
        return r
    pytest.fail(f"{CLI} stayed unusable for a minute")


def validate(files, timeout):
    return cli(["validate", *map(str, files)], timeout)


def validate_batch(batch, findings):
    """Validates a batch; returns the mutants that loaded."""
    try:
        start = time.monotonic()
        r = validate([m.path for m in batch], BATCH_TIMEOUT)
        if time.monotonic() - start < SLOW and judge_validate(batch, r, findings):
            ok = validated(r.stdout)
            return [m for m in batch if str(m.path) in ok]
    except subprocess.TimeoutExpired:
        pass
    # A crash, a hang or a forbidden message: find the culprits one file at a time.
    loaded = []
    for m in batch:
        start = time.monotonic()
        try:
            r = validate([m.path], BATCH_TIMEOUT)
        except subprocess.TimeoutExpired:
            findings.add(f"validate: hang (> {BATCH_TIMEOUT} s)", m, "")
            continue
        took = time.monotonic() - start
        if took > SLOW:
            findings.add(f"validate: slow (more than {SLOW} s for one file)", m,
                         f"{took:.1f} s\nstderr:\n{r.stderr[-1500:]}")
        detail = f"exit {r.returncode}\nstdout:\n{r.stdout[-2000:]}\nstderr:\n{r.stderr[-3000:]}"
        if r.returncode < 0:
            findings.add(f"validate: killed by signal {-r.returncode}", m, detail)
        elif r.returncode not in (0, 2):
            findings.add(f"validate: exit {r.returncode}", m, detail)
        elif forbidden_in(r.stdout + r.stderr):
            findings.add(f"validate: {forbidden_in(r.stdout + r.stderr)} in the output", m, detail)
        elif r.returncode == 0:
            loaded.append(m)
        elif not any(n in r.stderr for n in m.names()):
            findings.add("validate: refused without naming the file", m, detail)
    return loaded


def cli_has_timeout():
    return "--timeout" in cli(["run", "--help"], 20).stdout


def small_output(m):
    """True when the mutant plainly logs few rows: writing millions takes long, and --timeout
    bounds the run, not the writing."""
    try:
        doc = json.loads(m.path.read_text())
        s = doc.get("simulation", {})
        span = float(s.get("t_end", 10)) - float(s.get("t_start", 0))
        step = float(s.get("output_step", 0))
        return (0 < step and span / step < 1e5 and not s.get("log_steps")
                and not s.get("log_events") and len(s.get("output_times", [])) < 1e5)
    except (ValueError, TypeError, AttributeError, RecursionError, OSError):
        return False


def run_one(m, out_dir, findings, with_timeout):
    out = out_dir / f"out{m.index}.json"
    args = ["run", str(m.path), "-q"]
    if with_timeout:
        args += ["--timeout", str(SIM_WALL)]
    write = m.index % 2 == 1 and small_output(m)  # sometimes write the results too
    try:
        r = cli(args + (["--out", str(out)] if write else []), RUN_TIMEOUT)
    except subprocess.TimeoutExpired:
        r = None
    finally:
        out.unlink(missing_ok=True)
    if r is None:
        findings.add(f"run: hang (> {RUN_TIMEOUT} s, its own --timeout {SIM_WALL} s)", m, "")
        return
    detail = f"exit {r.returncode}\nstdout:\n{r.stdout[-2000:]}\nstderr:\n{r.stderr[-3000:]}"
    if r.returncode < 0:
        findings.add(f"run: killed by signal {-r.returncode}", m, detail)
    elif r.returncode not in (0, 1, 2):
        findings.add(f"run: exit {r.returncode}", m, detail)
    elif forbidden_in(r.stdout + r.stderr):
        findings.add(f"run: {forbidden_in(r.stdout + r.stderr)} in the output", m, detail)
    elif r.returncode == 1 and "simulation failed" not in r.stderr:
        findings.add("run: exit 1 without \"simulation failed\"", m, detail)
    elif r.returncode == 2 and not any(n in r.stderr for n in m.names()):
        findings.add("run: exit 2 without naming the file", m, detail)


# The Python API, in a subprocess: load, simulate, load again from a dict. Prints one JSON line
# per file; anything but blocksim's own errors is an "escaped" exception.
API_SCRIPT = r"""
import json, os, sys, traceback
import blocksim
mine = tuple(c for c in (getattr(blocksim, n, None) for n in
             ("DiagramError", "ParamError", "SolverError", "Error")) if c)
wall = float(sys.argv[1])
def escaped(out, step, e):
    out["escaped"] = step + ": " + "".join(traceback.format_exception(type(e), e,
                                                                      e.__traceback__))[-2000:]
for path in sys.argv[2:]:
    print(json.dumps({"start": path}), flush=True)
    out = {"path": path, "steps": []}
    try:
        d = blocksim.load(path)
        out["steps"].append("loaded")
        d.simulate(timeout=wall)
        out["steps"].append("ran")
    except mine as e:
        out["steps"].append(type(e).__name__)
    except BaseException as e:
        escaped(out, "load(path)/simulate", e)
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)  # Python's json: NaN, big integers, last duplicate wins
    except (ValueError, RecursionError, UnicodeError):
        doc = None
    if doc is not None and "escaped" not in out:
        try:
            blocksim.load(doc, base_dir=os.path.dirname(path))
            out["steps"].append("loaded dict")
        except mine as e:
            out["steps"].append(type(e).__name__)
        except BaseException as e:
            escaped(out, "load(dict)", e)
    print(json.dumps(out), flush=True)
"""


def python_api(mutants, findings, deadline):
    py = ROOT / ".venv" / "bin" / "python"
    py = str(py) if py.exists() else sys.executable
    probe = subprocess.run([py, "-c", "import blocksim"], capture_output=True, text=True,
                           timeout=60, cwd="/")
    if probe.returncode != 0:
        return f"skipped: blocksim not importable by {py}: {probe.stderr.strip()[-200:]}"
    done = 0
    queue = list(mutants)
    while queue and time.monotonic() < deadline:
        batch, queue = queue[:10], queue[10:]
        by_path = {str(m.path): m for m in batch}
        try:
            r = subprocess.run([py, "-c", API_SCRIPT, str(SIM_WALL), *by_path], capture_output=True,
                               text=True, errors="replace", cwd="/",
                               timeout=BATCH_TIMEOUT + 2 * SIM_WALL * len(batch))
            lines, code, timed_out = r.stdout.splitlines(), r.returncode, False
            err = r.stderr
        except subprocess.TimeoutExpired as e:
            out = e.stdout.decode(errors="replace") if isinstance(e.stdout, bytes) else e.stdout
            lines, code, timed_out, err = (out or "").splitlines(), None, True, ""
        started, finished = None, set()
        for line in lines:
            try:
                rec = json.loads(line)
            except ValueError:
                continue
            if "start" in rec:
                started = rec["start"]
                continue
            finished.add(rec["path"])
            done += 1
            if "escaped" in rec:
                findings.add("Python API: an exception outside blocksim's errors",
                             by_path[rec["path"]], rec["escaped"])
        if started and started not in finished:  # the interpreter died or hung on this one
            what = "hang" if timed_out else f"interpreter died (exit {code})"
            findings.add(f"Python API: {what}", by_path[started], err[-3000:])
            queue = [m for m in batch if str(m.path) not in finished and str(m.path) != started] \
                + queue
        elif code not in (0, None):
            findings.add(f"Python API: exit {code}", batch[0], err[-3000:])
        if forbidden_in(err) and code == 0:
            findings.add(f"Python API: {forbidden_in(err)} on stderr", batch[0], err[-3000:])
    return f"{done} files"


def test_structured_mutants_never_crash_the_loader(cli, tmp_path):
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 5000))  # mutants nest 300+ deep
    t0 = time.monotonic()
    deadline = t0 + BUDGET
    print(f"\nfuzz: FUZZ_SEED={SEED} FUZZ_SECONDS={BUDGET:g}")
    base = tmp_path / "diagrams"
    shutil.copytree(ROOT / "diagrams", base)
    seeds = SEEDS
    save_dir = pathlib.Path(os.environ.get("FUZZ_SAVE_DIR") or tmp_path / "failing")
    findings = Findings(save_dir)

    # 1. Generate and validate in batches until half of the budget is spent.
    mutants, loaded, index = [], [], 0
    while time.monotonic() < t0 + 0.5 * BUDGET:
        batch = []
        for _ in range(BATCH):
            batch.append(make_mutant(base, seeds, index))
            index += 1
        mutants += batch
        loaded += validate_batch(batch, findings)
    t1 = time.monotonic()

    # 2. Run a sample of those that loaded (and a few that did not) until 75 %.
    rng = random.Random(SEED)
    sample = rng.sample(loaded, len(loaded)) + rng.sample(mutants, min(20, len(mutants)))
    with_timeout = cli_has_timeout()
    runs = 0
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    for m in sample:
        if time.monotonic() > t0 + 0.75 * BUDGET:
            break
        run_one(m, out_dir, findings, with_timeout)
        runs += 1
    t2 = time.monotonic()

    # 3. The Python API on a sample, until the budget is spent.
    api = python_api(rng.sample(loaded, len(loaded))[:150] + rng.sample(mutants, min(150, len(
        mutants))), findings, deadline)
    t3 = time.monotonic()

    print(f"fuzz: {len(mutants)} mutants validated ({len(loaded)} loaded) in {t1 - t0:.1f} s; "
          f"{runs} runs in {t2 - t1:.1f} s (--timeout {'yes' if with_timeout else 'no'}); "
          f"Python API: {api} in {t3 - t2:.1f} s")
    if findings.items:
        print(findings.report())
    assert not findings.items, findings.report()
    assert len(mutants) >= 200, "too few mutants in the time budget"


def test_saved_regressions_through_the_cli(cli, tmp_path):
    """Inputs that once failed (tests/fuzz/regressions/, from this test and from the libFuzzer
    target) judged the same way: validate, then run those that load."""
    files = sorted(p for p in (ROOT / "tests" / "fuzz" / "regressions").iterdir()
                   if p.is_file() and not p.name.startswith(".") and p.suffix != ".md")
    findings = Findings(tmp_path / "failing")
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    with_timeout = cli_has_timeout()
    for i, path in enumerate(files):
        m = Mutant(i, path, f"tests/fuzz/regressions/{path.name}", [])
        for loaded in validate_batch([m], findings):
            run_one(loaded, out_dir, findings, with_timeout)
    assert not findings.items, findings.report()
