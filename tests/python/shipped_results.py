"""Fingerprints of every shipped diagram's results, to prove restructurings change no bit.

    python tests/python/shipped_results.py            # compare with the stored fingerprints
    python tests/python/shipped_results.py --update   # store new ones (after a deliberate change)

A fingerprint is the SHA-256 of the time vector and every logged signal (name and raw float64
bytes, in name order), so it catches any change in the last bit. The stored file is
tests/python/data/shipped_results.json; test_shipped_results.py runs the comparison in CI.
Subsystem files (diagrams/**/subsystems/) are only run as parts of the diagrams that use them.
"""
from __future__ import annotations

import hashlib
import json
import pathlib
import sys

import numpy as np

import blocksim

ROOT = pathlib.Path(__file__).resolve().parents[2]
STORE = pathlib.Path(__file__).resolve().parent / "data" / "shipped_results.json"


def shipped_diagrams() -> list[pathlib.Path]:
    return sorted(p for p in (ROOT / "diagrams").rglob("*.json") if "subsystems" not in p.parts)


def fingerprint(result: blocksim.Result) -> str:
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(result.t, dtype=np.float64).tobytes())
    for name in sorted(result.keys()):
        h.update(name.encode())
        h.update(np.ascontiguousarray(result[name], dtype=np.float64).tobytes())
    return h.hexdigest()


def fingerprints() -> dict[str, str]:
    return {str(p.relative_to(ROOT)): fingerprint(blocksim.load(p).simulate())
            for p in shipped_diagrams()}


def differences(stored: dict[str, str], now: dict[str, str]) -> list[str]:
    out = [f"{k}: results changed" for k in sorted(now) if k in stored and stored[k] != now[k]]
    out += [f"{k}: new diagram without a stored fingerprint" for k in sorted(set(now) - set(stored))]
    out += [f"{k}: stored fingerprint for a diagram that is gone" for k in sorted(set(stored) - set(now))]
    return out


def main(argv: list[str]) -> int:
    now = fingerprints()
    if "--update" in argv:
        STORE.write_text(json.dumps(now, indent=1, sort_keys=True) + "\n")
        print(f"stored {len(now)} fingerprints in {STORE}")
        return 0
    diff = differences(json.loads(STORE.read_text()), now)
    print("\n".join(diff) if diff else f"all {len(now)} shipped diagrams bit-identical")
    return 1 if diff else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
