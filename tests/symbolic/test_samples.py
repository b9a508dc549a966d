"""The symbolic results of every sample against the numeric ones, at values other than the sample's.

H(s) and Z(s) are read back from their strings, evaluated with every symbol at
a random multiple of its value, and compared with the numeric transfer
function of the same circuit with those values (built by replacing the
elements); the state-space entries likewise against the numeric model's.
The closed forms of the course samples are compared with the numeric transient.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import netc
from netc.compiler.symbolic.symbols import SYMBOLIC_KINDS

sympy = pytest.importorskip("sympy")

SAMPLES = sorted(Path(__file__).parents[2].joinpath("samples").glob("*.cir"))


def _scaled(circuit, rng):
    """The circuit with every symbol-capable value times a random factor in [0.7, 1.4] (|k| kept below 1)."""
    factors = {}
    elements = []
    for e in circuit.elements:
        field = SYMBOLIC_KINDS.get(type(e))
        if field is None or e.value is None or e.value == 0 or (field == "coupling" and abs(e.value) == 1):
            elements.append(e)
            continue
        factor = float(rng.uniform(0.7, 1.4)) if field != "coupling" else float(rng.uniform(0.5, 1.0))
        factors[e.name] = factor
        elements.append(dataclasses.replace(e, **{field: e.value * factor}))
    return dataclasses.replace(circuit, elements=tuple(elements)), factors


def _value(expression: str, circuit, points):
    expr = sympy.parse_expr(expression)
    values = {x: sympy.Float(circuit.element(x.name).value, 30) for x in expr.free_symbols if x.name != "s"}
    f = sympy.lambdify(sympy.Symbol("s"), expr.xreplace(values), "mpmath")
    return np.array([complex(f(complex(p))) for p in points])


@pytest.mark.parametrize("path", SAMPLES, ids=lambda p: p.stem)
def test_sample_transfer_expressions_hold_at_other_values(path):
    circuit = netc.load(path)
    if not any(
        isinstance(e, (netc.netlist.elements.VoltageSource, netc.netlist.elements.CurrentSource))
        for e in circuit.elements
    ):
        pytest.skip("no source")
    functions = netc.symbolic_transfer_functions(circuit)
    other, _ = _scaled(circuit, np.random.default_rng(len(path.stem)))
    numeric = netc.transfer_functions(other)
    for h, reference in zip(functions, numeric):
        rates = np.abs(np.concatenate([reference.poles, reference.zeros]))
        rate = float(np.exp(np.mean(np.log(rates[rates > 0])))) if np.any(rates > 0) else 1.0
        points = rate * np.array([0.6 + 0.9j, -0.3 + 1.7j, 1.1 + 0.4j])
        got, expected = _value(h.expression, other, points), reference(points)
        # the reference is netc's numeric path (1e-8 where a capacitor loop needs the dense reduction)
        assert np.allclose(got, expected, rtol=1e-6, atol=1e-12 * np.abs(expected).max()), (h.output, h.expression)


@pytest.mark.parametrize("path", SAMPLES, ids=lambda p: p.stem)
def test_sample_state_space_entries_hold_at_other_values(path):
    circuit = netc.load(path)
    try:
        netc.compile(circuit)
    except netc.CircuitError:
        pytest.skip("no state-space model")
    model = netc.symbolic_model(circuit)
    other, _ = _scaled(circuit, np.random.default_rng(len(path.stem) + 1))
    reference = netc.compile(other)
    assert reference.states == model.numeric.states
    for name, rows in model.matrices().items():
        expected = getattr(reference, name)
        expected = expected.toarray() if hasattr(expected, "toarray") else np.asarray(expected)
        got = np.array([[_value(v.expression, other, [1.0])[0].real for v in row] for row in rows], dtype=float)
        got = got.reshape(expected.shape)
        assert np.allclose(got, expected, rtol=1e-6, atol=1e-9 * max(1.0, np.abs(expected).max(initial=0.0))), name


COURSE = [p for p in SAMPLES if p.stem.startswith("course_") and "uic" in p.read_text()]


@pytest.mark.parametrize("path", COURSE, ids=lambda p: p.stem)
@pytest.mark.parametrize("symbols", [(), None], ids=["numeric", "symbolic"])
def test_closed_form_total_response_matches_the_transient(path, symbols):
    circuit = netc.load(path)
    closed = netc.closed_form(circuit, kind="total", symbols=symbols)
    time, responses = netc.transient(circuit, uic=True)
    t = sympy.Symbol("t", nonnegative=True)
    for signal, y in responses.items():
        expr = closed.responses[signal].replace(sympy.DiracDelta, lambda *a: 0)
        values = {x: sympy.Float(circuit.element(x.name).value, 30) for x in expr.free_symbols if x.name != "t"}
        f = sympy.lambdify(t, expr.xreplace(values), "mpmath")
        got = np.array([complex(f(float(k))).real for k in time[::50]])
        assert np.allclose(got, y[::50], rtol=1e-6, atol=1e-6 * np.abs(y).max()), signal


def test_series_rlc_zero_input_response_is_the_notes_answer():
    # samples/course_series_rlc_ic_vc.cir: v_C(t) = 4 e^-t - 2 e^-2t (derived in its header)
    closed = netc.closed_form(netc.load(SAMPLES[0].parent / "course_series_rlc_ic_vc.cir"), kind="zero_input")
    t = sympy.Symbol("t", nonnegative=True)
    assert sympy.simplify(closed.responses["v(3)"] - (4 * sympy.exp(-t) - 2 * sympy.exp(-2 * t))) == 0
