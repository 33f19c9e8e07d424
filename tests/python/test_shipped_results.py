"""Every shipped diagram gives bit-identical results to the stored fingerprints (restructurings
must not change a bit; after a deliberate change, run shipped_results.py --update)."""
import json

import numpy as np

import blocksim

import shipped_results


def test_shipped_diagrams_bit_identical():
    stored = json.loads(shipped_results.STORE.read_text())
    assert shipped_results.differences(stored, shipped_results.fingerprints()) == []


def _relative_difference(a, b):
    """The largest |a - b| of any logged signal, relative to that signal's largest |b|."""
    assert list(a.keys()) == list(b.keys()) and np.array_equal(a.t, b.t)
    return max(float(np.max(np.abs(np.asarray(a[n]) - np.asarray(b[n])))
                   / max(float(np.max(np.abs(np.asarray(b[n])))), 1e-12)) for n in a.keys())


def test_assembled_jacobian_changes_results_only_within_the_solvers_error():
    """Newton's Jacobian assembled from the blocks (the default) against CVODE's own difference
    quotients, on every shipped diagram: the two runs differ by no more than the reference run
    (CVODE's) differs from the truth (a run at rtol 1e-12), times 5. The sliding-mode diagrams
    differ most (the Smith variant of E4 oscillates: both runs are 1e-3 from the truth there)."""
    for path in shipped_results.shipped_diagrams():
        d = blocksim.load(path)
        assembled = d.simulate()
        assert assembled.stats["jacobian"].startswith("assembled"), path
        cvode = d.simulate(jacobian="difference_quotient")
        truth = d.simulate(rtol=1e-12, atol=1e-15)
        error = _relative_difference(cvode, truth)
        assert _relative_difference(assembled, cvode) <= 5 * error + 1e-10, path
        assert _relative_difference(assembled, truth) <= 5 * error + 1e-10, path
