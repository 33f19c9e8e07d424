"""Every shipped diagram gives bit-identical results to the stored fingerprints (restructurings
must not change a bit; after a deliberate change, run shipped_results.py --update)."""
import json

import shipped_results


def test_shipped_diagrams_bit_identical():
    stored = json.loads(shipped_results.STORE.read_text())
    assert shipped_results.differences(stored, shipped_results.fingerprints()) == []
