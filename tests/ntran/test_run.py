"""The time loop in one compiled call (`netc.solvers.ntran.run.advance`) against the Python loop around it.

`advance` makes `compiled_steps`' attempts itself, so a run through it
takes the steps, iterations and responses of the Python loop
(`simulate(..., compiled_steps=False)`, where Python makes every attempt
over the same compiled Newton iteration) to the last bit, and gives the
same error; an attempt it cannot make (a sparse point its fixed pivot order
cannot factor, a step below the smallest) goes back to Python. The sources'
values it computes are `netc.solvers.waveforms`' to the last bit.
"""

from __future__ import annotations

import numpy as np
import pytest

import netc
import netc.solvers.ntran.compiled_steps as compiled_steps
import netc.solvers.ntran.run as run
import netc.solvers.ntran.stepping as stepping
from netc.netlist.diagnostics import CircuitError
from netc.solvers.newton.refactor import Refactor
from netc.solvers.ntran import simulate
from netc.solvers.ntran.sources import SourceTable, values_into
from netc.solvers.timegrid import output_grid
from netc.solvers.waveforms import Constant, ExpWave, PulseWave, PwlWave, SineWave, SourceSignals

from .decks import diode_ladder, inverter_chain
from .loops import assert_same_steps, loop_runs

_WAVES = [
    Constant(1.5),
    PulseWave(0.0, 3.3, 1e-9, 0.2e-9, 0.3e-9, 5e-9, 10e-9, np.inf),
    PulseWave(-1.0, 2.0, 0.0, 1e-9, 1e-9, 1e-9, 5e-9, 2.0),  # two pulses, then v1
    SineWave(0.5, 2.0, 1e8, 2e-9, 1e7, 0.3),
    ExpWave(0.0, 5.0, 1e-9, 2e-9, 8e-9, 3e-9),
    PwlWave(np.array([0.0, 1e-9, 1e-9, 4e-9, 6e-9]), np.array([0.0, 1.0, 2.0, -1.0, 0.5]), 0.5e-9, None),
    PwlWave(np.array([0.0, 2e-9, 3e-9, 5e-9]), np.array([1.0, 0.0, 4.0, 2.0]), 1e-9, 1),  # repeats from 2 ns
]


def test_the_packed_sources_take_the_waves_values_to_the_last_bit():
    signals = SourceSignals(_WAVES)
    table = SourceTable.of(signals)
    corners = signals.corners(40e-9)
    times = np.concatenate([[0.0, 40e-9], corners, np.nextafter(corners, 0), np.nextafter(corners, 1),
                            np.random.default_rng(7).uniform(0, 40e-9, 400)])  # fmt: skip
    u = np.empty(len(_WAVES))
    for t in times:
        values_into(table.arrays, float(t), u)
        assert np.array_equal(u, signals.at(float(t))), t
        # the vectorized `values` may take numpy's SIMD sin and exp, which differ from libm's by an ulp of
        # the waves' terms (a few volts): 1e-14 V is some ten of those
        np.testing.assert_allclose(u, signals.values([t])[:, 0], rtol=0, atol=1e-14, err_msg=t)


def test_a_wave_the_table_does_not_know_keeps_the_python_loop():
    class Ramp:
        linear = True

        def at(self, t):
            return t

    assert SourceTable.of(SourceSignals([Constant(1.0), Ramp()])) is None


@pytest.fixture
def calls(monkeypatch):
    """The `advance` calls a run makes, each as its ``first`` flag (True: the call that loads the first matrix)."""
    made = []
    advance = run.advance
    monkeypatch.setattr(run, "advance", lambda *a: made.append(a[15][3]) or advance(*a))
    return made


@pytest.mark.parametrize(
    "deck, tstep, tstop",
    [(inverter_chain(10), 0.05e-9, 30e-9), (diode_ladder(80), 10e-6, 1e-3)],
    ids=["dense chain", "sparse ladder"],
)
def test_the_compiled_loop_takes_the_python_loops_steps(calls, deck, tstep, tstop):
    text, _, last = deck
    assert_same_steps(text + f".tran {tstep} {tstop}\n", tstep=tstep, tstop=tstop)
    assert calls == [True, False]  # the first matrix (for the pivot order), then every attempt in one call


def test_a_sparse_order_that_cannot_pivot_sends_each_point_to_python(calls, monkeypatch):
    """An order that takes the voltage source's row, zero on its diagonal, first: every point fails to
    refactor, goes back to Python (SuperLU), and the loop resumes in the compiled call after it."""
    text = diode_ladder(80)[0]

    def unpivotable(cls, pattern, data):
        diagonal = pattern.rows[(pattern.rows == pattern.cols) & (data != 0)]
        branch = next(k for k in range(pattern.size) if k not in diagonal)  # i(V1): no diagonal entry
        first = np.argsort([branch] + [k for k in range(pattern.size) if k != branch])
        return cls(pattern, first, first)

    monkeypatch.setattr(Refactor, "ordered", classmethod(unpivotable))
    (_, slow), _ = loop_runs(text, tstep=10e-6, tstop=0.2e-3)
    calls.clear()
    assert_same_steps(text, tstep=10e-6, tstop=0.2e-3)
    assert len(calls) >= len(slow.times) - 1


def test_a_point_that_cannot_converge_is_reported_as_the_python_loop_reports_it(calls):
    text = "stuck\nV1 1 0 PULSE(0 5 0 1u)\nR1 1 2 1k\nD1 2 0 dm\nC1 2 0 1n\n.options itl4=1\n.model dm D(IS=1e-14)\n"
    messages = []
    for compiled in (False, True):
        with pytest.raises(CircuitError) as found:
            simulate(netc.parse(text), grid=output_grid(1e-6, 1e-5, 0.0), tstep=1e-6, tstop=1e-5, tmax=1e-6,
                     uic=False, compiled_steps=compiled)  # fmt: skip
        messages.append(str(found.value))
    assert messages[0] == messages[1] and "does not converge at t =" in messages[1]


def test_the_bound_on_attempts_holds_in_the_compiled_loop(calls, monkeypatch):
    monkeypatch.setattr(compiled_steps, "MAX_STEPS", 40)
    monkeypatch.setattr(stepping, "MAX_STEPS", 40)
    text = inverter_chain(3)[0]
    for compiled in (False, True):
        with pytest.raises(CircuitError, match="took 40 steps without reaching tstop"):
            simulate(netc.parse(text), grid=output_grid(0.05e-9, 30e-9, 0.0), tstep=0.05e-9, tstop=30e-9,
                     tmax=0.05e-9, uic=False, compiled_steps=compiled)  # fmt: skip
    assert calls
