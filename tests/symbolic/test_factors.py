"""tau, omega_n, zeta and Q on python-flint: the strings SymPy writes, byte for byte, and the closed forms.

The python-flint path (``factors._flint_factors`` with ``products``) must give
exactly what the SymPy path (``factor_list``, ``cancel``, ``sqrt`` and
``str``) gives for the same denominator: on every sample, on the course
topologies at random values, and on random circuits. The course answers
are also written out beside the assertions (tau = R C, omega_n = 1/sqrt(L C),
...), and `Product` and `sum_text` are compared with SymPy's printer on
random products and sums.
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

import netc
from tests.support._builder import Part
from tests.support.circuits import circuits

sympy = pytest.importorskip("sympy")
pytest.importorskip("flint")

from netc.compiler.symbolic import factors  # noqa: E402
from netc.compiler.symbolic.meanings import Name, Power  # noqa: E402
from netc.compiler.symbolic.polynomials import Terms, Variables  # noqa: E402
from netc.compiler.symbolic.printing import expression_text  # noqa: E402
from netc.compiler.symbolic.products import Product, sum_text  # noqa: E402

SAMPLES = Path(__file__).parents[2] / "samples"

#: the most denominator terms a random circuit's function may have to be compared (SymPy's factor_list is slow)
SMALL = 40


def _written(found) -> list:
    return [(f.text, f.multiplicity, f.degree, f.texts) for f in found]


def _same_as_sympy(h) -> bool:
    """Whether the python-flint factors of ``h`` are SymPy's (True also when the flint path declines)."""
    found = factors._flint_factors(h)
    return found is None or _written(found) == _written(factors._sympy_factors(h))


def _only(circuit) -> list:
    return [h for h in netc.symbolic_transfer_functions(circuit) if h.coefficients is not None]


@pytest.mark.parametrize("path", sorted(SAMPLES.glob("*.cir")), ids=lambda p: p.stem)
def test_every_sample_s_factors_are_written_as_sympy_writes_them(path):
    try:
        functions = _only(netc.load(path))
    except netc.CircuitError:
        pytest.skip("no symbolic transfer function")
    assert all(_same_as_sympy(h) for h in functions)


def _flint_texts(path: str) -> list:
    (h,) = _only(netc.load(SAMPLES / path))[:1]
    found = factors._flint_factors(h)
    assert found is not None, "the course circuit took the SymPy path"
    return _written(found)


def test_rc_lowpass_tau_is_r_c():
    assert _flint_texts("course_first_order_step_rc.cir") == [("C1*R1*s + 1", 1, 1, {"tau": "C1*R1"})]


def test_rl_lowpass_tau_is_l_over_r():
    assert _flint_texts("s0_ex6_1b_rl_lowpass.cir") == [("L1*s/R1 + 1", 1, 1, {"tau": "L1/R1"})]


def test_series_rlc_omega_n_is_one_over_sqrt_lc_and_q_is_sqrt_l_over_c_over_r():
    # L C s^2 + R C s + 1: omega_n = 1/sqrt(L C), zeta = (R/2) sqrt(C/L), Q = sqrt(L/C)/R
    assert _flint_texts("course_series_rlc_ic_vc.cir") == [
        (
            "C1*L1*s**2 + C1*R1*s + 1",
            1,
            2,
            {"omega_n": "1/(sqrt(C1)*sqrt(L1))", "zeta": "sqrt(C1)*R1/(2*sqrt(L1))", "Q": "sqrt(L1)/(sqrt(C1)*R1)"},
        )
    ]


def test_parallel_rlc_q_is_r_sqrt_c_over_l():
    # L C s^2 + (L/R) s + 1: zeta = sqrt(L/C)/(2 R), Q = R sqrt(C/L)
    assert _flint_texts("course_parallel_rlc.cir") == [
        (
            "C1*L1*s**2 + L1*s/R1 + 1",
            1,
            2,
            {"omega_n": "1/(sqrt(C1)*sqrt(L1))", "zeta": "sqrt(L1)/(2*sqrt(C1)*R1)", "Q": "sqrt(C1)*R1/sqrt(L1)"},
        )
    ]


def test_sallen_key_zeta_has_the_sum_of_the_resistors():
    # R1 R2 C1 C2 s^2 + C2 (R1 + R2) s + 1: zeta = sqrt(C2) (R1 + R2) / (2 sqrt(C1 R1 R2))
    assert _flint_texts("opamp_sallen_key_lowpass.cir") == [
        (
            "C1*C2*R1*R2*s**2 + s*(C2*R1 + C2*R2) + 1",
            1,
            2,
            {
                "omega_n": "1/(sqrt(C1)*sqrt(C2)*sqrt(R1)*sqrt(R2))",
                "zeta": "sqrt(C2)*(R1 + R2)/(2*sqrt(C1)*sqrt(R1)*sqrt(R2))",
                "Q": "sqrt(C1)*sqrt(R1)*sqrt(R2)/(sqrt(C2)*(R1 + R2))",
            },
        )
    ]


def test_coupled_inductors_in_series_add_their_inductances_over_the_resistors():
    # k = 1 coils, each across its own resistor: tau = L1/R1 + L2/R2 over one denominator
    assert _flint_texts("degenerate_coupled_inductors_k1.cir") == [
        ("1 + s*(L1*R2 + L2*R1)/(R1*R2)", 1, 1, {"tau": "(L1*R2 + L2*R1)/(R1*R2)"})
    ]


def test_a_factor_that_does_not_split_keeps_its_sum_under_the_root():
    # three capacitors in a loop: a2 = R1 R2 (C1 C2 + C1 C3 + C2 C3) stays one sum
    (text, _, order, texts) = _flint_texts("degenerate_capacitor_loop.cir")[0]
    a2 = "C1*C2*R1*R2 + C1*C3*R1*R2 + C2*C3*R1*R2"
    assert order == 2 and texts["omega_n"] == f"1/sqrt({a2})"
    assert texts["zeta"] == f"(C1*R1 + C2*R1 + C2*R2 + C3*R2)/(2*sqrt({a2}))"


def test_a_transformer_s_factors_are_sympy_s():
    k = Part("K1", "K", (), 0.5, control=("L1", "L2"))
    parts = [
        Part("V1", "V", ("in", "0"), 0.0, ac=1.0),
        Part("R1", "R", ("in", "p"), 10.0),
        Part("L1", "L", ("p", "0"), 1e-3),
        Part("L2", "L", ("q", "0"), 4e-3),
        k,
        Part("R2", "R", ("q", "0"), 100.0),
    ]
    circuit = netc.parse("transformer\n" + "\n".join(p.card for p in parts) + "\n.end\n")
    assert all(_same_as_sympy(h) for h in _only(circuit))


def _random_functions(circuit) -> list:
    """The expanded functions to two node voltages whose denominators SymPy factors in well under a second."""
    signals = [f"v({n})" for n in circuit.nodes[:2]]
    functions = netc.symbolic_transfer_functions(netc.parse(circuit.text), inputs=[circuit.input], outputs=signals)
    return [h for h in functions if h.coefficients is not None and sum(map(len, h.coefficients.den)) <= SMALL]


@settings(max_examples=15, deadline=None)
@given(circuits(max_nodes=4, kinds=("R", "C", "L", "V")))
def test_random_rlc_circuits_factors_are_sympy_s(circuit):
    assert all(_same_as_sympy(h) for h in _random_functions(circuit))


@settings(max_examples=10, deadline=None)
@given(circuits(max_nodes=4, kinds=("R", "C", "L", "K", "E", "F", "G", "H", "V")))
def test_random_circuits_with_sources_and_couplings_factors_are_sympy_s(circuit):
    assert all(_same_as_sympy(h) for h in _random_functions(circuit))


@settings(max_examples=8, deadline=None)
@given(circuits(min_nodes=3, max_nodes=4, kinds=("R", "C", "L", "V", "I"), degenerate=("cap_loop", "inductor_cutset")))
def test_random_capacitor_loops_and_inductor_cutsets_factors_are_sympy_s(circuit):
    assert all(_same_as_sympy(h) for h in _random_functions(circuit))


NAMES = [Name("C1", True), Name("L2", True), Name("R1", True), Name("R10", True), Name("E1", False), Name("tau", True)]
VARIABLES = Variables(tuple(Power(n) for n in NAMES))
monomials = st.lists(st.integers(0, 2), min_size=len(NAMES), max_size=len(NAMES)).map(tuple)
sums = st.dictionaries(monomials, st.integers(1, 4), min_size=2, max_size=4).map(lambda d: Terms(VARIABLES, d))
exponents = st.sampled_from([Fraction(k, 2) for k in (-4, -3, -2, -1, 1, 2, 3, 4)])
coefficients = st.fractions(min_value=Fraction(1, 12), max_value=12, max_denominator=12)


def _sympy_sum(terms: Terms):
    return terms.expr


@settings(max_examples=200, deadline=None)
@given(
    coefficients,
    st.lists(st.tuples(st.sampled_from(NAMES), exponents), max_size=4),
    st.lists(st.tuples(sums, exponents), max_size=2),
)
@example(Fraction(1), [(NAMES[0], Fraction(-2))], [])  # a power alone: C1**(-2) (random profile)
@example(Fraction(1), [(NAMES[0], Fraction(-3, 2))], [])
@example(Fraction(1), [(NAMES[0], Fraction(-1, 2))], [])  # but 1/sqrt(C1)
@example(
    Fraction(1), [], [(Terms(VARIABLES, {(1, 0, 0, 0, 0, 0): 1, (0, 1, 0, 0, 0, 0): 2}), Fraction(-2))]
)  # (C1 + 2*L2)**(-2)
def test_a_product_is_written_as_sympy_writes_it(c, symbol_powers, sum_powers):
    product = Product.of(c, [*symbol_powers, *((Product.polynomial(t).powers[0][0], e) for t, e in sum_powers)])
    power = lambda base, e: base ** sympy.Rational(e.numerator, e.denominator)  # noqa: E731
    expected = sympy.Mul(  # one product of all factors, as Product.of combines them
        sympy.Rational(c.numerator, c.denominator),
        *(power(name.sympy(), e) for name, e in symbol_powers),
        *(power(_sympy_sum(terms), e) for terms, e in sum_powers),
    )
    assert product.text() == expression_text(expected)


S = Name("s", False)


@settings(max_examples=100, deadline=None)
@given(
    st.lists(
        st.tuples(
            coefficients,
            st.lists(st.tuples(st.sampled_from(NAMES), st.integers(-2, 2)), max_size=3),
            st.lists(st.tuples(sums, st.sampled_from([-1, 1])), max_size=2),
        ),
        min_size=1,
        max_size=4,
    ),
    st.booleans(),
)
def test_a_polynomial_in_s_of_products_is_written_as_sympy_writes_it(terms, constant):
    """A factor's text: coefficient k times s**(k + 1), and 1 (the time-constant form's constant term)."""
    products, expected = [Product.of(1, [])] if constant else [], [sympy.Integer(1)] if constant else []
    s = S.sympy()
    for k, (c, symbol_powers, sum_powers) in enumerate(terms):
        powers = [*symbol_powers, *((Product.polynomial(t).powers[0][0], e) for t, e in sum_powers), (S, k + 1)]
        products.append(Product.of(c, powers))
        expected.append(
            sympy.Mul(
                sympy.Rational(c.numerator, c.denominator),
                *(name.sympy() ** e for name, e in symbol_powers),
                *(_sympy_sum(t) ** e for t, e in sum_powers),
                s ** (k + 1),
            )
        )
    assert sum_text(products) == expression_text(sympy.Add(*expected))


def test_the_text_report_s_factor_lines_need_no_sympy(tmp_path):
    import subprocess
    import sys

    deck = tmp_path / "rlc.cir"
    deck.write_text("series rlc\nV1 1 0 AC 1\nR1 1 2 10\nL1 2 3 1m\nC1 3 0 1u\n.end\n")
    code = (
        "import sys, netc\n"
        "from netc.commands._symbolic import transfer_lines\n"
        f"(h,) = netc.symbolic_transfer_functions(netc.load({str(deck)!r}), outputs=['v(3)'])\n"
        "print(transfer_lines(h), end='')\n"
        "print('sympy' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.splitlines()[1:] == [
        "  (C1*L1*s**2 + C1*R1*s + 1): omega_n = 1/(sqrt(C1)*sqrt(L1)), zeta = sqrt(C1)*R1/(2*sqrt(L1)), "
        "Q = sqrt(L1)/(sqrt(C1)*R1)",
        "False",
    ]
