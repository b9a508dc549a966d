"""The "latex" key of ``tf --symbolic --format json``: written on python-flint alone, byte for byte SymPy's.

``transfer_latex`` writes an expanded H(s) from its coefficients for the
shapes ``compiler.symbolic.tex`` knows and leaves the others to
``sympy.latex``; either way the text must be ``sympy.latex(h.expr)``, the
independent reference, for course circuits and generated ones alike.
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings

import netc
from netc.compiler.symbolic.tex import rational_latex, symbol_latex, transfer_latex
from tests.support.circuits import circuits

sympy = pytest.importorskip("sympy")
pytest.importorskip("flint")

RC = "rc\nV1 in 0 AC 1\nR1 in out 1k\nC1 out 0 1u\n.print ac v(out)\n"
RC_PARAMS = "rc with parameters\n.param R=1k C=1u\nV1 in 0 AC 1\nR1 in out {R}\nC1 out 0 {C}\n.print ac v(out)\n"
SERIES_RLC = "series rlc\nV1 1 0 AC 1\nR1 1 2 3\nL1 2 3 1\nC1 3 0 0.5\n.print ac v(3) v(2) i(R1)\n"
PARALLEL_RLC = "parallel rlc\nI1 0 1 AC 1\nR1 1 0 1k\nL1 1 0 1m\nC1 1 0 1u\n.print ac v(1) i(L1)\n"
SALLEN_KEY = (
    "sallen-key\nV1 in 0 AC 1\nR1 in a 10k\nR2 a b 10k\nC1 a out 10n\nC2 b 0 10n\nE1 out 0 opamp b out\n"
    ".print ac v(out) v(a)\n"
)
COUPLED = "coupled\nV1 1 0 AC 1\nR1 1 2 10\nL1 2 0 1m\nL2 3 0 4m\nK1 L1 L2 0.5\nR2 3 0 100\n.print ac v(3)\n"
VCCS = "gm stage\nV1 1 0 AC 1\nR1 1 2 1k\nC1 2 0 1n\nG1 3 0 2 0 10m\nR2 3 0 10k\nC2 3 0 1n\n.print ac v(3)\n"
#: a numerator with a negative term: v(out) = E1 v(in) through R1, -E2 v(in) through C1
NEGATIVE = "lattice\nV1 in 0 AC 1\nE1 p 0 in 0 1\nE2 m 0 0 in 1\nR1 p out 1k\nC1 m out 1u\n.print ac v(out)\n"
#: an integrator whose gain stays a symbol: H is a quotient of sums in E1 (SymPy writes it)
INVERTING = "inverting\nV1 in 0 AC 1\nR1 in a 1k\nR2 a out 10k\nC1 a out 1n\nE1 out 0 0 a 1e5\n.print ac v(out)\n"

#: name -> (netlist, whether ``tex`` writes every function of it)
DECKS = {
    "RC": (RC, True),
    "RC .param": (RC_PARAMS, True),
    "series RLC": (SERIES_RLC, True),
    "parallel RLC": (PARALLEL_RLC, True),
    "Sallen-Key": (SALLEN_KEY, True),
    "VCCS": (VCCS, True),
    "negative coefficients": (NEGATIVE, True),
    "coupled inductors": (COUPLED, False),
    "finite-gain op-amp": (INVERTING, False),
}


@pytest.mark.parametrize("name", DECKS)
def test_latex_is_sympy_s_byte_for_byte(name):
    deck, written = DECKS[name]
    functions = netc.symbolic_transfer_functions(netc.parse(deck))
    assert functions
    for h in functions:
        assert transfer_latex(h) == sympy.latex(h.expr), h.expression
        assert (rational_latex(h.coefficients) is not None) is written, h.expression


def test_the_course_circuits_latex_is_written_without_sympy():
    """The letters of the common shapes, as a student reads them (SymPy's own text, written beside)."""
    (h,) = netc.symbolic_transfer_functions(netc.parse(SALLEN_KEY), outputs=["v(out)"])
    expected = r"\frac{1}{C_{1} C_{2} R_{1} R_{2} s^{2} + s \left(C_{2} R_{1} + C_{2} R_{2}\right) + 1}"
    assert rational_latex(h.coefficients) == expected
    (h,) = netc.symbolic_transfer_functions(netc.parse(NEGATIVE))
    assert rational_latex(h.coefficients) == r"\frac{- C_{1} E_{2} R_{1} s + E_{1}}{C_{1} R_{1} s + 1}"
    h = netc.symbolic_impedance(netc.parse(PARALLEL_RLC), "1")
    assert rational_latex(h.coefficients) == r"\frac{L_{1} s}{C_{1} L_{1} s^{2} + \frac{L_{1} s}{R_{1}} + 1}"


@pytest.mark.parametrize(
    ("name", "written"),
    [("R1", "R_{1}"), ("C", "C"), ("Rload", "Rload"), ("X1.R1", "X1.R1"), ("tau", None), ("R_in", None)]
    + [("Rhat", None), ("omega1", None), ("a^2", None)],
)
def test_symbol_names_are_written_as_sympy_writes_them_or_left_to_it(name, written):
    assert symbol_latex(name) == written
    if written is not None:
        assert sympy.latex(sympy.Symbol(name)) == written


@settings(max_examples=15, deadline=None)
@given(circuits(max_nodes=4, kinds=("R", "C", "L", "K", "E", "F", "G", "H", "V", "I")))
def test_generated_circuits_latex_is_sympy_s(circuit):
    ckt = netc.parse(circuit.text)
    signals = [f"v({n})" for n in circuit.nodes[:2]] + [f"i({p.name})" for p in circuit.parts if p.kind == "R"][:1]
    for h in netc.symbolic_transfer_functions(ckt, inputs=[circuit.input], outputs=signals):
        if not h.is_nested:
            assert transfer_latex(h) == sympy.latex(h.expr), h.expression
