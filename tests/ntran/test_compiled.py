"""The compiled Newton iteration (`netc.solvers.ntran.compiled`) against the Python one (`solve_point`).

Both make the same arithmetic, but for a sparse system's linear solve (the
compiled iteration factors it in a fixed pivot order,
`netc.solvers.newton.refactor`), so the transients they give agree to
rounding: on random device networks under a PULSE (every kind, both
polarities, series resistances, Meyer capacitances) to the last bit, on a
circuit of every kind dense and sparse (past
`netc.compiler.nonlinear.pattern.DENSE_SIZE` unknowns), with the same
accepted points and Newton iterations, and with the same error where a time
point cannot converge.
"""

from __future__ import annotations

import re
from functools import partial

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import netc
from netc.compiler.mna.unknowns import Unknowns
from netc.compiler.nonlinear.pattern import DENSE_SIZE
from netc.netlist.diagnostics import CircuitError
from netc.solvers.newton.linear import LinearSolver
from netc.solvers.newton.refactor import Refactor
from netc.solvers.ntran import simulate
from netc.solvers.ntran.compiled import CompiledNewton
from netc.solvers.ntran.dynamics import Dynamics
from netc.solvers.ntran.formulas import coefficients, history
from netc.solvers.ntran.point import Point, solve_point
from netc.solvers.ntran.start import initial_point
from netc.solvers.timegrid import output_grid
from netc.solvers.waveforms import SourceSignals
from tests.nonlinear.harness import random_deck

_TOLERANCE = 1e-12  # of full scale: the bound


def _runs(text: str, *, tstep: float, tstop: float):
    """The Python and the compiled iterations' `simulate` of ``text``: ``(responses, trajectory)`` each."""
    runs = []
    for compiled in (False, True):
        circuit = netc.parse(text)
        _, responses, trajectory = simulate(circuit, grid=output_grid(tstep, tstop, 0.0), tstep=tstep, tstop=tstop,
                                            tmax=min(tstep, tstop / 50), uic=False, compiled=compiled)  # fmt: skip
        runs.append((responses, trajectory))
    return runs


def _assert_same(text: str, *, tstep: float, tstop: float, bitwise: bool = False) -> None:
    (python, slow), (compiled, fast) = _runs(text, tstep=tstep, tstop=tstop)
    if bitwise:
        assert fast.times == slow.times and all(np.array_equal(a, b) for a, b in zip(fast.states, slow.states))
    assert len(fast.times) == len(slow.times) and fast.iterations == slow.iterations
    assert np.allclose(fast.times, slow.times, rtol=0, atol=_TOLERANCE * tstop)
    assert (fast.rejected, fast.failed) == (slow.rejected, slow.failed)
    for signal, y in python.items():
        scale = max(np.ptp(y), np.max(np.abs(y)), 1e-12)
        assert np.max(np.abs(compiled[signal] - y)) <= _TOLERANCE * scale, signal


def _transient_deck(deck: str, capacitance: str) -> str:
    """A random DC network made a transient: its first source a PULSE, a capacitor on every node."""
    lines = deck.splitlines()
    nodes = sorted({word for line in lines if line.startswith("RG") for word in line.split()[1:2]})
    source = next(k for k, line in enumerate(lines) if line.startswith("V0 "))
    value = lines[source].split()[3]
    lines[source] = f"V0 s0 0 PULSE(0 {value} 0.1u 0.2u 0.3u 1u 2.5u)"
    lines += [f"CT{k} {node} 0 {capacitance}" for k, node in enumerate(nodes)]
    return "\n".join(lines) + "\n"


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(deck=random_deck(), capacitance=st.sampled_from(["10p", "1n"]))
def test_random_device_networks_give_the_same_transient_compiled_and_in_python(deck, capacitance):
    text = _transient_deck(deck, capacitance)
    try:
        _assert_same(text, tstep=0.05e-6, tstop=5e-6, bitwise=True)
    except CircuitError as problem:  # a network neither can integrate: both must say so alike
        with pytest.raises(CircuitError) as again:
            _runs(text, tstep=0.05e-6, tstop=5e-6)
        assert str(again.value) == str(problem)


_MODELS = """.model nch NMOS(LEVEL=1 VTO=0.7 KP=110u GAMMA=0.4 LAMBDA=0.04 TOX=10n CGSO=0.3n CGDO=0.3n CJ=0.4m)
.model pch PMOS(LEVEL=1 VTO=-0.8 KP=40u GAMMA=0.5 LAMBDA=0.05 TOX=10n CGSO=0.3n CGDO=0.3n CJ=0.4m)
.model dm D(IS=1e-14 N=1.5 RS=1 CJO=5p TT=1n)
.model qn NPN(IS=1e-15 BF=100 VAF=50 RB=100 RC=5 RE=1 CJE=1p CJC=0.5p TF=0.1n)
.model jn NJF(VTO=-2 BETA=1e-3 LAMBDA=0.02 CGS=1p CGD=1p)
"""


def _mixed(stages: int) -> str:
    """A chain of inverters loaded by diodes, a BJT and a JFET on its last stage: every kind in one circuit."""
    cards = ["mixed", "VDD vdd 0 3.3", "VIN n0 0 PULSE(0 3.3 1n 0.2n 0.2n 5n 10n)"]
    for k in range(1, stages + 1):
        cards += [f"MN{k} n{k} n{k - 1} 0 0 nch W=2u L=1u", f"MP{k} n{k} n{k - 1} vdd vdd pch W=5u L=1u",
                  f"D{k} n{k} d{k} dm", f"RD{k} d{k} 0 10k"]  # fmt: skip
    cards += [f"Q1 c n{stages} e qn", "RC c vdd 2k", "RE e 0 500", f"J1 vdd n{stages} js jn", "RJ js 0 1k"]
    return "\n".join(cards) + "\n" + _MODELS


def test_every_kind_in_one_dense_circuit_gives_the_same_transient_to_the_last_bit():
    text = _mixed(3)
    dynamics = Dynamics(netc.compiler.nonlinear.build_system(netc.parse(text)))
    assert CompiledNewton.applies(dynamics) and len(dynamics.system.groups) == 4 and dynamics.pattern.dense
    _assert_same(text, tstep=0.1e-9, tstop=20e-9, bitwise=True)


def test_a_sparse_ladder_gives_the_same_transient_to_rounding():
    text = _ladder(80)
    assert Dynamics(netc.compiler.nonlinear.build_system(netc.parse(text))).system.size > DENSE_SIZE
    _assert_same(text, tstep=10e-6, tstop=2e-3)


def test_every_kind_in_one_sparse_circuit_solves_each_time_point_alike():
    """Time point by time point from the same start (a whole run of a long switching chain would let the
    solves' rounding flip one discrete decision of the step control, and differ by an edge's timing). After
    nine Newton iterations the solves' rounding has moved the iterate by 1e-12 of its size: the bound is
    tenfold the issue's here."""
    text = _mixed(60)
    circuit = netc.parse(text)
    dynamics = Dynamics(netc.compiler.nonlinear.build_system(circuit))
    assert dynamics.system.size > DENSE_SIZE
    signals = SourceSignals.from_sources(Unknowns(circuit, nonlinear=True).sources, tstep=0.1e-9, tstop=20e-9)
    start = initial_point(dynamics, signals.values(np.zeros(1))[:, 0], uic=False)
    solver = LinearSolver(dynamics.pattern)
    compiled = CompiledNewton(dynamics, solver)
    q0 = start.states()
    ends = np.cumsum([0] + dynamics.sizes)
    solved = 0
    for h in (1e-12, 1e-11, 1e-10, 1.1e-9):
        alpha, weights = coefficients("trap", 1, (h, h))
        past = history(weights, q0, q0, np.zeros_like(q0))
        parts = [past[a:b] for a, b in zip(ends[:-1], ends[1:])]
        u = signals.at(h)
        found = [solve(start, start.x, t=h, u=u, alpha=alpha, history=parts, limit=50)
                 for solve in (partial(solve_point, dynamics, solver), compiled.solve)]  # fmt: skip
        assert type(found[0]) is type(found[1]) and found[0].iterations == found[1].iterations
        if not isinstance(found[0], Point):
            continue
        solved += 1
        scale = np.max(np.abs(found[0].x))
        assert np.max(np.abs(found[1].x - found[0].x)) <= 10 * _TOLERANCE * scale
        charges = found[0].states()
        assert np.max(np.abs(found[1].states() - charges)) <= 10 * _TOLERANCE * np.max(np.abs(charges))
    assert solved >= 3


def _ladder(stages: int) -> str:
    cards = ["ladder", "V1 n0 0 SIN(0 5 1k)"]
    for k in range(1, stages + 1):
        cards += [f"R{k} n{k - 1} n{k} 100", f"C{k} n{k} 0 100n", f"D{k} n{k} 0 dm"]
    return "\n".join(cards) + "\n" + _MODELS


@pytest.mark.parametrize("order", ["none", "unpivotable"])
def test_a_sparse_point_the_fixed_order_cannot_solve_is_solved_around_superlu(order):
    """Without an order (SuperLU could not factor the first matrix), or with one whose pivot fails (an order
    that takes the voltage source's row, zero on its diagonal, first), each point runs the iterations around
    SuperLU: today's numbers to the last bit."""
    circuit = netc.parse(_ladder(80))
    dynamics = Dynamics(netc.compiler.nonlinear.build_system(circuit))
    assert not dynamics.pattern.dense
    signals = SourceSignals.from_sources(Unknowns(circuit, nonlinear=True).sources, tstep=10e-6, tstop=2e-3)
    start = initial_point(dynamics, signals.values(np.zeros(1))[:, 0], uic=False)
    solver = LinearSolver(dynamics.pattern)
    compiled = CompiledNewton(dynamics, solver)
    branch = list(dynamics.system.unknowns).index("i(V1)")
    first = np.argsort([branch] + [k for k in range(dynamics.system.size) if k != branch])  # i(V1) numbered 0
    compiled._order = False if order == "none" else Refactor(dynamics.pattern, first, first)
    q0 = start.states()
    ends = np.cumsum([0] + dynamics.sizes)
    for h in (1e-6, 1e-5, 1e-4):
        alpha, weights = coefficients("trap", 1, (h, h))
        past = history(weights, q0, q0, np.zeros_like(q0))
        parts = [past[a:b] for a, b in zip(ends[:-1], ends[1:])]
        found = [solve(start, start.x, t=h, u=signals.at(h), alpha=alpha, history=parts, limit=50)
                 for solve in (partial(solve_point, dynamics, solver), compiled.solve)]  # fmt: skip
        assert isinstance(found[0], Point) and isinstance(found[1], Point)
        assert found[0].iterations == found[1].iterations and np.array_equal(found[0].x, found[1].x)


def test_a_point_that_cannot_converge_gives_the_same_error():
    text = "stuck\nV1 1 0 PULSE(0 5 0 1u)\nR1 1 2 1k\nD1 2 0 dm\nC1 2 0 1n\n.options itl4=1\n" + _MODELS
    messages = []
    for compiled in (False, True):
        with pytest.raises(CircuitError) as found:
            simulate(netc.parse(text), grid=output_grid(1e-6, 1e-5, 0.0), tstep=1e-6, tstop=1e-5, tmax=1e-6,
                     uic=False, compiled=compiled)  # fmt: skip
        messages.append(str(found.value))
    assert messages[0] == messages[1]
    assert re.search(r"does not converge at t = \S+ s", messages[1]) and "v(2)" in messages[1]


def test_a_first_matrix_superlu_cannot_order_is_ordered_once(monkeypatch):
    calls = []
    monkeypatch.setattr(Refactor, "ordered", classmethod(lambda cls, pattern, data: calls.append(1)))
    text = _ladder(80)
    (python, _), (compiled, _) = _runs(text, tstep=10e-6, tstop=0.2e-3)
    # once by the compiled transient, then every point is solved around SuperLU, as the Python iteration does;
    # and once by each run's operating point (`netc.solvers.newton.compiled`, which then iterates around SuperLU)
    assert len(calls) == 3
    for signal, y in python.items():
        assert np.array_equal(compiled[signal], y)
