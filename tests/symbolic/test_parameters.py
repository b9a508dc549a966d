"""``.param`` parameters as symbols: element values written as expressions of them stay those expressions.

Each expected H(s) is the closed form written beside it (the RC low-pass
1/(R C s + 1), the divider), or, for generated decks, an independent dense
MNA solve at random parameter values and random s, to 1e-9.
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import netc
from netc.netlist.diagnostics import CircuitError
from tests.cli.running import run
from tests.support import dense_mna
from tests.support.circuits import circuits

sympy = pytest.importorskip("sympy")

s = sympy.Symbol("s")

RC = "rc low-pass\n.param R=1k C=1u\nV1 in 0 AC 1\nR1 in out {R}\nC1 out 0 {C}\n.end\n"
TAU = "rc by its time constant\n.param R=1k tau=1m\nV1 in 0 AC 1\nR1 in out {R}\nC1 out 0 {tau/R}\n.end\n"


def _expr(h) -> sympy.Expr:
    return sympy.parse_expr(h.expression, local_dict={"s": s})


def _same(h, expected: str) -> bool:
    names = {x.name: x for x in _expr(h).free_symbols}
    return sympy.simplify(_expr(h) - sympy.parse_expr(expected, local_dict=names | {"s": s})) == 0


def test_default_symbols_are_the_parameters_a_student_wrote():
    (h,) = netc.symbolic_transfer_functions(netc.parse(RC), outputs=["v(out)"])
    assert h.expression == "1/(C*R*s + 1)" and h.symbols == ("R", "C")  # 1/(R C s + 1)


def test_a_capacitor_written_as_tau_over_r_leaves_only_tau():
    (h,) = netc.symbolic_transfer_functions(netc.parse(TAU), outputs=["v(out)"], symbols=["R", "tau"])
    assert h.expression == "1/(tau*s + 1)" and h.symbols == ("tau",)  # R C = R (tau/R) = tau


def test_a_parameter_defined_from_others_is_read_through_its_definition():
    text = "rc\n.param R=2k tau=1m C={tau/R}\nV1 in 0 AC 1\nR1 in out {R}\nC1 out 0 {C}\nR2 out 0 {R}\n.end\n"
    (h,) = netc.symbolic_transfer_functions(netc.parse(text), outputs=["v(out)"])
    # R || R = R/2 with C = tau/R: H = (1/2) / (tau s / 2 + 1); R cancels
    assert _same(h, "(1/2)/(tau*s/2 + 1)") and h.symbols == ("tau",)
    (h,) = netc.symbolic_transfer_functions(netc.parse(text), outputs=["v(out)"], symbols=["C", "R"])
    assert _same(h, "(1/2)/(R*C*s/2 + 1)") and set(h.symbols) == {"R", "C"}


def test_element_names_and_parameters_mix_and_the_rest_are_numbers():
    text = "divider\n.param R=1k\nV1 in 0 AC 1\nR1 in out {R}\nR2 out 0 3k\nR3 out 0 {2*R}\n.end\n"
    (h,) = netc.symbolic_transfer_functions(netc.parse(text), outputs=["v(out)"], symbols=["R", "R2"])
    # R2 || 2R over R + (R2 || 2R)
    assert _same(h, "(2*R*R2/(R2 + 2*R)) / (R + 2*R*R2/(R2 + 2*R))")
    (h,) = netc.symbolic_transfer_functions(netc.parse(text), outputs=["v(out)"], symbols=["R"])
    assert _same(h, "(6000*R/(3000 + 2*R)) / (R + 6000*R/(3000 + 2*R))")


def test_a_parameter_named_like_its_element_is_the_parameter():
    text = "rc\n.param R1=1k\nV1 in 0 AC 1\nR1 in out {R1}\nC1 out 0 1u\nR2 out 0 {R1}\n.end\n"
    (h,) = netc.symbolic_transfer_functions(netc.parse(text), outputs=["v(out)"], symbols=["R1"])
    assert _same(h, "(1/2)/(R1*s/2000000 + 1)")  # R1 || R1 = R1/2 and R1 in series: 1/(R1 C s + 2), C = 1u


def test_the_state_space_model_is_in_the_parameters():
    model = netc.symbolic_model(netc.parse(TAU), symbols=["tau", "R"])
    assert sympy.simplify(model.A[0][0].expr + 1 / sympy.Symbol("tau", positive=True)) == 0  # A = -1/(R C)
    assert model.symbols == ("tau",)


def test_a_function_of_a_parameter_stays_that_function():
    text = "rc\n.param w=1k\nV1 in 0 AC 1\nR1 in out 1k\nC1 out 0 {1/(1k*sqrt(w)*w)}\n.end\n"
    (h,) = netc.symbolic_transfer_functions(netc.parse(text), outputs=["v(out)"], symbols=["w"])
    w = sympy.Symbol("w", positive=True)
    assert sympy.simplify(_expr(h).subs(sympy.Symbol("w"), w) - 1 / (s / w ** sympy.Rational(3, 2) + 1)) == 0


def test_a_condition_on_a_parameter_is_a_positioned_error_when_named_and_an_element_symbol_by_default():
    text = "rc\n.param R=1k\nV1 in 0 AC 1\nR1 in out {R > 500 ? R : 500}\nC1 out 0 1u\n.end\n"
    with pytest.raises(CircuitError) as caught:
        netc.symbolic_transfer_functions(netc.parse(text), outputs=["v(out)"], symbols=["R"])
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.span.line == 4 and "condition" in diagnostic.message and "R1" in (diagnostic.hint or "")
    (h,) = netc.symbolic_transfer_functions(netc.parse(text), outputs=["v(out)"])
    assert h.expression == "1/(C1*R1*s + 1)"


def test_names_that_are_neither_say_so():
    text = RC.replace(".param R=1k C=1u", ".param R=1k C=1u unused=3")
    with pytest.raises(CircuitError, match="no element value reads the parameter 'unused'"):
        netc.symbolic_transfer_functions(netc.parse(text), symbols=["unused"])
    with pytest.raises(CircuitError, match="there is no element 'Rx'"):
        netc.symbolic_transfer_functions(netc.parse(text), symbols=["Rx"])


def test_a_subcircuit_value_stays_a_number():
    text = (
        "rc in a subcircuit\n.param R=1k\n.subckt stage a b\nR1 a b {R}\n.ends\n"
        "V1 in 0 AC 1\nX1 in out stage\nC1 out 0 1u\n.end\n"
    )
    (h,) = netc.symbolic_transfer_functions(netc.parse(text), outputs=["v(out)"])
    assert h.expression == "1/(C1*X1.R1*s + 1)" or set(h.symbols) == {"X1.R1", "C1"}


def test_cli_takes_comma_separated_names(capsys, tmp_path):
    deck = tmp_path / "tau.cir"
    deck.write_text(TAU)
    status, out, _ = run(capsys, "tf", deck, "--output", "v(out)", "--symbolic", "R,tau", "--format", "json")
    (h,) = json.loads(out)["transfer_functions"]
    assert status == 0 and h["expression"] == "1/(tau*s + 1)" and h["symbols"] == ["tau"]


# generated decks: every R, C, L and E value written with parameters, in one of several forms


def _parameterized(circuit, forms: list[int]):
    """The deck with values written in parameters rb, cb, lb, gm, tau = rb*cb, and each value as a function of them."""
    base = {"rb": 1e3, "cb": 1e-6, "lb": 1e-3, "gm": 0.5}
    lines, values = [".param rb=1k cb=1u lb=1m gm=0.5 tau={rb*cb}"], {}
    for part, form in zip(circuit.parts, forms):
        card = part.card
        if part.kind not in "RCLE":
            lines.append(card)
            continue
        key = {"R": "rb", "C": "cb", "L": "lb", "E": "gm"}[part.kind]
        m = part.value / base[key]
        if part.kind == "R" and form == 1:
            text, value = f"{m!r}*tau/cb", lambda p, m=m: m * p["tau"] / p["cb"]
        elif part.kind == "C" and form == 1:
            text, value = f"tau/rb*{m!r}", lambda p, m=m: p["tau"] / p["rb"] * m
        elif form == 2:
            text, value = f"{key}/{1 / m!r}", lambda p, m=m, k=key: p[k] / (1 / m)
        else:
            text, value = f"{m!r}*{key}", lambda p, m=m, k=key: m * p[k]
        lines.append(" ".join([*card.split()[:-1], "{" + text + "}"]))
        values[part.name] = value
    return "\n".join(["parameterized random circuit", *lines, ".end", ""]), values


@settings(max_examples=12, deadline=None)
@given(
    circuits(max_nodes=4, kinds=("R", "C", "L", "E", "V")),
    st.lists(st.integers(0, 2), min_size=40, max_size=40),
    st.sampled_from([None, ("tau", "rb"), ("cb", "lb"), ("rb", "gm", "lb", "cb")]),
    st.integers(0, 2**31),
)
def test_random_parameter_decks_match_a_dense_mna_at_random_parameter_values(circuit, forms, names, seed):
    rng = np.random.default_rng(seed)
    text, value_of = _parameterized(circuit, forms)
    signals = [f"v({n})" for n in circuit.nodes[:2]]
    values_text = " ".join(line for line in text.splitlines() if not line.startswith(".param"))
    try:
        functions = netc.symbolic_transfer_functions(
            netc.parse(text), inputs=[circuit.input], outputs=signals, symbols=None if names is None else list(names)
        )
    except CircuitError as refusal:  # only a symbol no element value is written with may be refused, by name
        unread = re.search(r"no element value reads the parameter '(\w+)'", str(refusal))
        assert unread and not re.search(rf"\b{unread[1]}\b", values_text), refusal
        return
    chosen = set(names) if names is not None else {"rb", "cb", "lb", "gm"}
    base = {"rb": 1e3, "cb": 1e-6, "lb": 1e-3, "gm": 0.5, "tau": 1e-3}
    params = {k: v * float(rng.uniform(0.5, 2.0)) if k in chosen else v for k, v in base.items()}
    if "tau" not in chosen:  # .param tau={rb*cb} follows rb and cb
        params["tau"] = params["rb"] * params["cb"]
    parts = [
        part if part.name not in value_of else type(part)(**{**part.__dict__, "value": value_of[part.name](params)})
        for part in circuit.parts
    ]
    mna = dense_mna.pencil(parts)
    rate = float(np.exp(np.mean(np.log(np.abs(circuit.poles))))) if circuit.poles.size else 1e3
    points = rate * np.exp(1j * rng.uniform(0.2, 0.8, 3) * np.pi) * rng.uniform(0.5, 2.0, 3)
    solution = np.array([np.linalg.solve(mna.G + p * mna.C, mna.b) for p in points])
    for h in functions:
        expr = _expr(h)
        assert {v.name for v in expr.free_symbols} <= chosen | {"s"}, h.expression
        at = {v: sympy.Float(params[v.name], 30) for v in expr.free_symbols if v.name != "s"}
        f = sympy.lambdify(s, expr.xreplace(at), "mpmath")
        got = np.array([complex(f(complex(p))) for p in points])
        expected = dense_mna._signal(mna, solution, points, h.output)
        assert np.allclose(got, expected, rtol=1e-9, atol=1e-13), (h.output, h.expression)


def test_closed_form_in_parameters_matches_the_transient():
    # series RLC, R = 3, L = 1, C = 0.5 written as parameters, v_C(0) = 2: the roots are -1 and -2
    text = (
        "series rlc\n.param R=3 L=1 tau={R*C} C=0.5\nV1 1 0 DC 0 AC 1\nR1 1 2 {R}\nC1 3 0 {tau/R} IC=2\n"
        "L1 2 3 {L}\n.tran 10m 8 uic\n.print tran v(3)\n.end\n"
    )
    circuit = netc.parse(text)
    closed = netc.closed_form(circuit, kind="total", symbols=["R", "L", "tau"])
    t = sympy.Symbol("t", nonnegative=True)
    expr = closed.responses["v(3)"]
    assert {x.name for x in expr.free_symbols} == {"R", "L", "tau", "t"}
    exact = {"R": 3, "L": 1, "tau": sympy.Rational(3, 2)}
    at = {x: sympy.sympify(exact[x.name]) for x in expr.free_symbols if x.name != "t"}
    assert sympy.simplify(expr.xreplace(at) - (4 * sympy.exp(-t) - 2 * sympy.exp(-2 * t))) == 0
    time, responses = netc.transient(circuit, uic=True)
    f = sympy.lambdify(t, expr.xreplace(at), "mpmath")
    got = np.array([complex(f(float(k))).real for k in time[::50]])
    y = responses["v(3)"][::50]
    assert np.allclose(got, y, rtol=1e-6, atol=1e-6 * np.abs(y).max())


def test_a_circuit_with_parameter_trees_pickles_and_answers_the_same():
    import pickle

    text = "rc\n.param R=1k\nV1 in 0 AC 1\nR1 in out {R > 500 ? R : 500}\nC1 out 0 {1m/R}\n.end\n"
    circuit = pickle.loads(pickle.dumps(netc.parse(text)))  # netc batch sends circuits to its workers
    with pytest.raises(CircuitError) as caught:
        netc.symbolic_transfer_functions(circuit, outputs=["v(out)"], symbols=["R"])
    (diagnostic,) = caught.value.diagnostics
    assert (diagnostic.span.line, diagnostic.span.column) == (
        4,
        12,
    )  # where the condition starts, in {R > 500 ? R : 500}
