"""Symbolic H(s) of generated circuits against an independent dense MNA solve, at random values and random s.

Each expression string is read back with ``sympy.parse_expr``, every symbol
is given a random positive multiple of its element's value (gains keep
their sign), and the result at random complex s must match the dense MNA
of ``tests.support.dense_mna`` built with the same values, to 1e-9.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import netc
from tests.support import dense_mna
from tests.support.circuits import circuits

sympy = pytest.importorskip("sympy")


def _read(expression: str, names):
    return sympy.parse_expr(expression, local_dict={"s": sympy.Symbol("s")})


def _revalued(circuit, factors: dict[str, float]):
    return [dataclasses.replace(p, value=p.value * factors.get(p.name, 1.0)) for p in circuit.parts]


def _dense(parts, signal: str, points: np.ndarray) -> np.ndarray:
    mna = dense_mna.pencil(parts)
    x = np.array([np.linalg.solve(mna.G + p * mna.C, mna.b) for p in points])
    return dense_mna._signal(mna, x, points, signal)


def _check(circuit, rng) -> None:
    ckt = netc.parse(circuit.text)
    signals = [f"v({n})" for n in circuit.nodes[:2]] + [f"i({p.name})" for p in circuit.parts if p.kind == "R"][:1]
    functions = netc.symbolic_transfer_functions(ckt, inputs=[circuit.input], outputs=signals)
    names = {p.name for p in circuit.parts}
    factors = {name: float(rng.uniform(0.5, 2.0)) for name in names}
    parts = _revalued(circuit, factors)
    by_name = {p.name.lower(): p for p in parts}
    rate = float(np.exp(np.mean(np.log(np.abs(circuit.poles))))) if circuit.poles.size else 1e3
    points = rate * np.exp(1j * rng.uniform(0.2, 0.8, 3) * np.pi) * rng.uniform(0.5, 2.0, 3)
    for h in functions:
        expr = _read(h.expression, h.symbols)
        assert {x.name for x in expr.free_symbols} <= set(h.symbols) | {"s"}
        values = {sympy.Symbol(name): sympy.Float(by_name[name.lower()].value, 30) for name in h.symbols}
        f = sympy.lambdify(sympy.Symbol("s"), expr.xreplace(values), "mpmath")
        got = np.array([complex(f(complex(p))) for p in points])
        expected = _dense(parts, h.output, points)
        # per 1 V or 1 A of input: an exact zero (a node a source holds) meets rounding noise near 1e-19
        assert np.allclose(got, expected, rtol=1e-9, atol=1e-13), (h.output, h.expression)


@settings(max_examples=10)
@given(circuits(max_nodes=4, kinds=("R", "C", "L", "V")), st.integers(0, 2**31))
def test_rlc_expressions_match_a_dense_mna_at_random_values(circuit, seed):
    _check(circuit, np.random.default_rng(seed))


@settings(max_examples=10)
@given(circuits(max_nodes=4, kinds=("R", "C", "L", "K", "E", "F", "G", "H", "V")), st.integers(0, 2**31))
def test_controlled_sources_and_couplings_match_a_dense_mna(circuit, seed):
    _check(circuit, np.random.default_rng(seed))


@settings(max_examples=8)
@given(
    circuits(min_nodes=3, max_nodes=4, kinds=("R", "C", "L", "V", "I"), degenerate=("cap_loop", "inductor_cutset")),
    st.integers(0, 2**31),
)
def test_capacitor_loops_and_inductor_cutsets_match_a_dense_mna(circuit, seed):
    _check(circuit, np.random.default_rng(seed))
