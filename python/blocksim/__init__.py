"""blocksim: block-diagram simulation with SUNDIALS CVODE, from Python.

    import blocksim
    d = blocksim.Diagram()
    ref = d.add("Step", "ref", time=0)
    pid = d.add("PID", "pid", kp=17, ki=200)      # help(blocksim.blocks.PID) documents it
    motor = d.add("TransferFunction", "motor", num=[1], den=[1, 2, 0])
    d.connect(ref.y, pid.r); d.connect(motor.y, pid.y); d.connect(pid.u, motor.u)
    r = d.simulate(0.5, dt=1e-3)
    r["motor.y"]            # NumPy view, no copy
    r.plot()

The engine is the same C++ library as the `blocksim` command; this package is a thin layer.
"""
__version__ = "0.1.0"  # before the imports: results.py names it in the files it writes

from . import _core
from ._core import (Block, Context, DiagramError, Error, Interrupted, Model, ParamError,
                    Result, Snapshot, SolverError, block_params, block_types, json_schema,
                    load_plugin)
from . import blocks  # blocksim.blocks.PID: help() and completion per block type
from .block_docs import BlockDescription, describe
from .diagram import Diagram, load
from .handles import BlockPorts, BlockRef, PortRef
from . import results as _results  # adds Result.plot / to_pandas / _repr_html_ / .h5 writing

__all__ = ["Block", "BlockDescription", "BlockPorts", "BlockRef", "Context", "Diagram",
           "DiagramError", "Error", "Interrupted", "Model", "ParamError", "PortRef", "Result",
           "Snapshot", "SolverError", "block_params", "block_types", "blocks", "describe",
           "json_schema", "load", "load_plugin"]

# Control-design tools (docs/design-tools.md).
from .design import (deovershoot, design_delay_robust_smc, design_smc,  # noqa: E402
                     fit_second_order, identify, identify_from_overshoot, stepinfo)
__all__ += ["deovershoot", "design_delay_robust_smc", "design_smc", "fit_second_order",
            "identify", "identify_from_overshoot", "stepinfo"]

# Ensembles: sweeps and Monte Carlo (docs/sweeps.md).
from .ensemble import (EnsembleResult, LogUniform, Normal, TruncatedNormal,  # noqa: E402
                       Uniform, monte_carlo, sample_cases, sweep)
__all__ += ["EnsembleResult", "LogUniform", "Normal", "TruncatedNormal", "Uniform",
            "monte_carlo", "sample_cases", "sweep"]

# Linear analysis (docs/analysis.md).
from .analysis import LinearModel, TrimResult, linearize, trim  # noqa: E402
__all__ += ["LinearModel", "TrimResult", "linearize", "trim"]
