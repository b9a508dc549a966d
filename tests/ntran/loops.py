"""The Python step loop against the compiled one on one deck: both runs, and the check that they agree."""

from __future__ import annotations

import numpy as np

import netc
from netc.solvers.ntran import simulate
from netc.solvers.timegrid import output_grid

__all__ = ["loop_runs", "assert_same_steps"]


def loop_runs(text: str, *, tstep: float, tstop: float):
    """``[(responses, trajectory)]`` of the Python step loop and of the compiled one, in that order."""
    runs = []
    for compiled_steps in (False, True):
        _, responses, trajectory = simulate(netc.parse(text), grid=output_grid(tstep, tstop, 0.0), tstep=tstep,
                                            tstop=tstop, tmax=min(tstep, tstop / 50), uic=False,
                                            compiled_steps=compiled_steps)  # fmt: skip
        runs.append((responses, trajectory))
    return runs


def assert_same_steps(text: str, *, tstep: float, tstop: float, tolerance: float = 0.0) -> None:
    """Both loops take the same steps to the last bit; their responses agree within ``tolerance`` of full scale.

    ``tolerance`` 0 asks for the same responses bit for bit.
    """
    (python, slow), (compiled, fast) = loop_runs(text, tstep=tstep, tstop=tstop)
    assert fast.times == slow.times and all(np.array_equal(a, b) for a, b in zip(fast.states, slow.states))
    assert (fast.orders, fast.corners) == (slow.orders, slow.corners)
    assert (fast.rejected, fast.failed, fast.iterations) == (slow.rejected, slow.failed, slow.iterations)
    for signal, y in python.items():
        assert compiled[signal].shape == y.shape, signal
        if tolerance == 0.0:
            assert np.array_equal(compiled[signal], y), signal
        else:
            scale = max(np.ptp(y), np.max(np.abs(y)), 1e-12)
            assert np.max(np.abs(compiled[signal] - y)) <= tolerance * scale, signal
