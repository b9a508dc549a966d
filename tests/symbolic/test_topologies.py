"""Symbolic H(s) of the course topologies against an independent dense MNA, and what computing it loads.

Ladders, a Sallen-Key low-pass with a finite gain K, a multiple-feedback
band-pass around a high-gain amplifier, a transformer (coupled inductors),
a capacitor loop and an inductor cutset are written as parts
(``tests.support._builder.Part``), given random positive values, and their
expressions read back with ``sympy.parse_expr`` must match the dense MNA of
``tests.support.dense_mna`` with the same values at random complex s, to
1e-9. A fresh interpreter computing an RC's H(s) in letters must not load
SymPy: the expanded path runs on python-flint alone.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import netc
from tests.support import dense_mna
from tests.support._builder import Part

sympy = pytest.importorskip("sympy")
pytest.importorskip("flint")


def _ladder(sections: int) -> list[Part]:
    parts = [Part("V1", "V", ("n0", "0"), 0.0, ac=1.0)]
    for k in range(1, sections + 1):
        parts.append(Part(f"R{k}", "R", (f"n{k - 1}", f"n{k}"), 1e3))
        parts.append(Part(f"C{k}", "C", (f"n{k}", "0"), 1e-6))
    return parts


def _rlc_ladder(sections: int) -> list[Part]:
    parts = [Part("V1", "V", ("n0", "0"), 0.0, ac=1.0), Part("R0", "R", ("n0", "m0"), 50.0)]
    for k in range(1, sections + 1):
        parts.append(Part(f"L{k}", "L", (f"m{k - 1}", f"m{k}"), 1e-3))
        parts.append(Part(f"C{k}", "C", (f"m{k}", "0"), 1e-6))
    parts.append(Part("R9", "R", (f"m{sections}", "0"), 50.0))
    return parts


SALLEN_KEY = [
    Part("V1", "V", ("in", "0"), 0.0, ac=1.0),
    Part("R1", "R", ("in", "a"), 10e3),
    Part("R2", "R", ("a", "b"), 10e3),
    Part("C1", "C", ("a", "out"), 10e-9),
    Part("C2", "C", ("b", "0"), 10e-9),
    Part("E1", "E", ("out", "0"), 1.5, control=("b", "0")),
]

MULTIPLE_FEEDBACK = [
    Part("V1", "V", ("in", "0"), 0.0, ac=1.0),
    Part("R1", "R", ("in", "a"), 10e3),
    Part("R2", "R", ("a", "0"), 1e3),
    Part("C1", "C", ("a", "out"), 10e-9),
    Part("C2", "C", ("a", "m"), 10e-9),
    Part("R3", "R", ("m", "out"), 100e3),
    Part("E1", "E", ("out", "0"), 1e5, control=("0", "m")),
]

TRANSFORMER = [
    Part("V1", "V", ("in", "0"), 0.0, ac=1.0),
    Part("R1", "R", ("in", "p"), 10.0),
    Part("L1", "L", ("p", "0"), 1e-3),
    Part("L2", "L", ("q", "0"), 4e-3),
    Part("K1", "K", (), 0.9, control=("L1", "L2")),
    Part("C1", "C", ("q", "0"), 1e-6),
    Part("R2", "R", ("q", "0"), 100.0),
]

CAPACITOR_LOOP = [
    Part("V1", "V", ("in", "0"), 0.0, ac=1.0),
    Part("R1", "R", ("in", "a"), 1e3),
    Part("C1", "C", ("a", "0"), 1e-6),
    Part("C2", "C", ("a", "b"), 2e-6),
    Part("C3", "C", ("b", "0"), 3e-6),
    Part("R2", "R", ("b", "0"), 2e3),
]

INDUCTOR_CUTSET = [
    Part("I1", "I", ("0", "a"), 0.0, ac=1.0),
    Part("L1", "L", ("a", "b"), 1e-3),
    Part("L2", "L", ("b", "0"), 2e-3),
    Part("R1", "R", ("a", "0"), 10.0),
    Part("C1", "C", ("b", "0"), 1e-6),
]

TOPOLOGIES = {
    "rc ladder 3": (_ladder(3), "v(n3)"),
    "rc ladder 6": (_ladder(6), "v(n6)"),
    "lc ladder 3": (_rlc_ladder(3), "v(m3)"),
    "sallen-key": (SALLEN_KEY, "v(out)"),
    "multiple feedback": (MULTIPLE_FEEDBACK, "v(out)"),
    "transformer": (TRANSFORMER, "v(q)"),
    "capacitor loop": (CAPACITOR_LOOP, "v(b)"),
    "inductor cutset": (INDUCTOR_CUTSET, "v(b)"),
}


def _text(parts: list[Part]) -> str:
    return "topology\n" + "\n".join(p.card for p in parts) + "\n.end\n"


def _scaled(parts: list[Part], rng) -> list[Part]:
    """Every R, L, C and gain times a random factor in [0.5, 2]; couplings in (0, 1)."""
    out = []
    for p in parts:
        if p.kind in "VI":
            out.append(p)
        elif p.kind == "K":
            out.append(Part(p.name, p.kind, p.nodes, float(rng.uniform(0.2, 0.95)), control=p.control))
        else:
            out.append(Part(p.name, p.kind, p.nodes, p.value * float(rng.uniform(0.5, 2.0)), control=p.control))
    return out


@settings(max_examples=8, deadline=None)
@given(st.sampled_from(sorted(TOPOLOGIES)), st.integers(0, 2**31))
def test_course_topologies_match_a_dense_mna_at_random_values_and_s(name, seed):
    parts, output = TOPOLOGIES[name]
    source = parts[0].name
    (h,) = netc.symbolic_transfer_functions(netc.parse(_text(parts)), inputs=[source], outputs=[output])
    rng = np.random.default_rng(seed)
    other = _scaled(parts, rng)
    by_name = {p.name: p for p in other}
    expr = sympy.parse_expr(h.expression, local_dict={"s": sympy.Symbol("s")})
    assert {x.name for x in expr.free_symbols} <= set(h.symbols) | {"s"}
    values = {sympy.Symbol(x.name): sympy.Float(by_name[x.name].value, 30) for x in expr.free_symbols if x.name != "s"}
    mna = dense_mna.pencil(other)
    rate = float(np.exp(np.mean(np.log(np.abs(dense_mna.poles(other))))))
    points = rate * rng.uniform(0.5, 2.0, 3) * np.exp(1j * np.pi * rng.uniform(0.2, 0.8, 3))
    f = sympy.lambdify(sympy.Symbol("s"), expr.xreplace(values), "mpmath")
    got = np.array([complex(f(complex(p))) for p in points])
    x = np.array([np.linalg.solve(mna.G + p * mna.C, mna.b) for p in points])
    expected = dense_mna._signal(mna, x, points, output)
    assert np.allclose(got, expected, rtol=1e-9, atol=1e-13), (name, h.expression)


@pytest.mark.parametrize("name", sorted(TOPOLOGIES))
def test_each_topology_keeps_every_value_a_symbol(name):
    parts, output = TOPOLOGIES[name]
    (h,) = netc.symbolic_transfer_functions(netc.parse(_text(parts)), inputs=[parts[0].name], outputs=[output])
    assert set(h.symbols) == {p.name for p in parts if p.kind not in "VI"}


#: computes H(s) in letters in a fresh interpreter and prints it with the heavy modules that were loaded
PROBE = """\
import json, sys
import netc
(h,) = netc.symbolic_transfer_functions(netc.parse(sys.argv[1]), outputs=["v(out)"])
print(json.dumps({"expression": h.expression, "loaded": sorted(m for m in ("sympy", "scipy.linalg") if m in sys.modules)}))
"""


@pytest.mark.parametrize(
    ("text", "expression"),
    [
        ("rc\nV1 in 0 AC 1\nR1 in out 1k\nC1 out 0 1u\n.end\n", "1/(C1*R1*s + 1)"),
        ("rc\n.param R=1k C=1u\nV1 in 0 AC 1\nR1 in out {R}\nC1 out 0 {C}\n.end\n", "1/(C*R*s + 1)"),
        ("rc\n.param R=1k tau=1m\nV1 in 0 AC 1\nR1 in out {R}\nC1 out 0 {tau/R}\n.end\n", "1/(tau*s + 1)"),
    ],
    ids=["elements", "parameters", "quotient"],
)
def test_an_expanded_transfer_function_loads_no_sympy(text, expression):
    result = subprocess.run(
        [sys.executable, "-c", PROBE, text], capture_output=True, text=True, check=True, timeout=120
    )
    found = json.loads(result.stdout.splitlines()[-1])
    assert found["expression"] == expression and "sympy" not in found["loaded"]


def test_a_value_through_sqrt_is_read_with_sympy_and_still_checked():
    text = "rc\n.param R=1k w=1e6\nV1 in 0 AC 1\nR1 in out {R}\nC1 out 0 {1/(R*sqrt(w))}\n.end\n"
    (h,) = netc.symbolic_transfer_functions(netc.parse(text), outputs=["v(out)"])
    assert (
        h.symbols == ("R", "w")
        and sympy.simplify(h.expr - 1 / (sympy.Symbol("s") / sympy.sqrt(sympy.Symbol("w", positive=True)) + 1)) == 0
    )
