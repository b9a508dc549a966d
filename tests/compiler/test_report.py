"""The report renderer: numbers, signed sums, polynomials, factors and the reports built on them.

Every expected string is written out by hand from the rule (ten significant
digits, ``-0`` is ``0``; a zero term is left out, a coefficient that reads 1
is left out before a name) or from the README's outputs.
"""

import math

import numpy as np
import pytest

from netc.compiler.lti.controllability import HiddenMode
from netc.compiler.lti.model import StateSpace
from netc.compiler.lti.ode import differential_equation
from netc.compiler.lti.transfer import TransferFunction
from netc.compiler.report import (
    LATEX,
    complex_number,
    difference_equation,
    discrete_transfer_text,
    factor,
    factors,
    fraction_text,
    hidden_mode_text,
    model_text,
    natural_modes,
    number,
    ode_text,
    polynomial,
    signed_sum,
    transfer_text,
)

# -- numbers ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (math.sqrt(2), "1.414213562"),  # 1.41421356237...: ten digits, the last rounded down
        (2 / 3, "0.6666666667"),  # rounded up
        (-0.0, "0"),
        (-1e-300, "-1e-300"),  # tiny keeps its sign: only zero reads 0
        (50000000.00000017, "50000000"),  # the float noise the old LaTeX showed
        (999999.9999999978, "1000000"),
        (1e-6, "1e-06"),
        (123456789012.0, "1.23456789e+11"),
        (-2.0, "-2"),
        (float("inf"), "inf"),
    ],
)
def test_number_keeps_ten_significant_digits(value, text):
    assert number(value) == text


def test_complex_numbers_write_their_sign_or_the_pair():
    assert complex_number(-1 + 2j) == "-1 + 2j"
    assert complex_number(-1 - 2j) == "-1 - 2j"
    assert complex_number(-1 + 2j, conjugates=True) == "-1 ± 2j"
    assert complex_number(-500 + 866.0254037844386j) == "-500 + 866.0254038j"
    assert complex_number(4 + 0j) == "4"


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (1e-6, "10^{-6}"),
        (-1e-12, "-10^{-12}"),
        (2.5e-7, r"2.5 \times 10^{-7}"),
        (1.5e20, r"1.5 \times 10^{20}"),
        (1000000.0, "1000000"),  # no exponent below ten digits, as in text
        (-0.25, "-0.25"),
    ],
)
def test_latex_numbers_write_powers_of_ten(value, text):
    assert LATEX.number(value) == text


# -- signed sums and polynomials ---------------------------------------------------------


def test_signed_sum_leaves_out_zeros_and_unit_coefficients():
    assert signed_sum([(-1, "v_C1"), (-3, "i_L1"), (1, "V1")]) == "-v_C1 - 3 i_L1 + V1"
    assert signed_sum([(0, "a"), (2, "b"), (-0.5, "")]) == "2 b - 0.5"
    assert signed_sum([(1, ""), (-1, "")]) == "1 - 1"  # a constant is always written
    assert signed_sum([(0, "a"), (0.0, "b")]) == "0"
    # -0.99999999999999978 reads -1 at ten digits, so it is written as a bare minus sign
    assert signed_sum([(2, "q1"), (-0.99999999999999978, "q2")]) == "2 q1 - q2"
    assert signed_sum([(2.5e-7, "s")], LATEX) == r"2.5 \times 10^{-7}\,s"


@pytest.mark.parametrize(
    ("coefficients", "var", "text"),
    [
        ([1, 3, 2], "s", "s^2 + 3 s + 2"),
        ([2, 0, -1], "s", "2 s^2 - 1"),
        ([-1, 0], "s", "-s"),
        ([0.5, 0], "D", "0.5 D"),
        ([1, 0, 0, 0, -1], "z", "z^4 - 1"),
        ([0, 0], "s", "0"),
        ([7], "s", "7"),
    ],
)
def test_polynomials_in_descending_powers(coefficients, var, text):
    assert polynomial(coefficients, var) == text


def test_latex_polynomials_use_thin_spaces_and_braced_powers():
    assert polynomial([1, 3, 2], "s", LATEX) == r"s^{2} + 3\,s + 2"
    assert polynomial([-4, 0, 1e-6], "s", LATEX) == r"-4\,s^{2} + 10^{-6}"


def test_factors_are_real_linear_and_quadratic_with_multiplicities():
    assert factor(-2) == "(s + 2)" and factor(3) == "(s - 3)" and factor(0) == "s"
    assert factor(-1, 2) == "(s + 1)^2" and factor(0, 3, "D") == "D^3"
    # -1 ± 2j: (s + 1)^2 + 4 = s^2 + 2 s + 5
    assert factor(-1 + 2j) == "(s^2 + 2 s + 5)"
    assert factors([-2, -1, -1 + 2j, -1 - 2j]) == "(s + 2) (s + 1) (s^2 + 2 s + 5)"
    # a double root split by rounding (to -1 ± 1e-9) is one factor squared, at the mean of its members
    assert factors([-1.0 - 1e-9, -1.0 + 1e-9, 0.0]) == "(s + 1)^2 s"
    assert factors([-1 + 2j, -1 - 2j, 0, 0], "s", LATEX) == r"(s^{2} + 2\,s + 5)\,s^{2}"


# -- reports -------------------------------------------------------------------------


def test_transfer_report_is_the_readmes():
    # README, netc tf: H = 2/(s^2 + 3 s + 2) = 2/((s + 2)(s + 1)); wn = sqrt 2, zeta = 3/(2 sqrt 2)
    h = TransferFunction([], [-1, -2], 2.0, input="V1", output="v(3)")
    assert transfer_text(h) == (
        "H(s) = v(3)/V1\n"
        "  = (2) / (s^2 + 3 s + 2)\n"
        "  = 2 / ((s + 2) (s + 1))\n"
        "  DC gain H(0) = 1\n"
        "  zeros: none\n"
        "  poles: -2, -1\n"
        "  natural modes: exp(-2 t), exp(-t)\n"
        "  stability: stable (asymptotic); BIBO stable\n"
        "  second order: wn = 1.414213562 rad/s, zeta = 1.060660172\n"
    )


def test_impedance_fraction_is_the_readmes():
    # README, netc impedance: Z = (2 s + 6)/(s^2 + 3 s + 2) = 2 (s + 3)/((s + 2)(s + 1))
    z = TransferFunction([-3], [-1, -2], 2.0, input="I(3,0)", output="V(3,0)", symbol="Z")
    assert (
        fraction_text(z) == "Z(s) = V(3,0)/I(3,0)\n  = (2 s + 6) / (s^2 + 3 s + 2)\n  = 2 (s + 3) / ((s + 2) (s + 1))"
    )


def test_a_lone_pole_factor_is_not_parenthesized_twice():
    assert fraction_text(TransferFunction([], [-1000], 1000.0)).endswith("= 1000 / (s + 1000)")
    assert fraction_text(TransferFunction([], [0], -1000.0)).endswith("= -1000 / (s)")
    assert fraction_text(TransferFunction([], [-1, -1], 1.0)).endswith("= 1 / ((s + 1)^2)")


def test_natural_modes_of_multiple_complex_and_origin_poles():
    assert natural_modes(TransferFunction([], [0, 0], 1.0)) == ["1", "t"]
    assert natural_modes(TransferFunction([], [-2, -2, -2], 1.0)) == ["exp(-2 t)", "t exp(-2 t)", "t^2 exp(-2 t)"]
    assert natural_modes(TransferFunction([], [3j, -3j], 1.0)) == ["cos(3 t)", "sin(3 t)"]
    assert natural_modes(TransferFunction([], [1 + 1j, 1 - 1j], 1.0)) == ["exp(t) cos(1 t)", "exp(t) sin(1 t)"]


def test_model_report_is_the_readmes():
    # README, netc compile of the series RLC: A = [[0, 2], [-1, -3]], B = [0, 1]', C = [1, 0]
    model = StateSpace(
        [[0, 2], [-1, -3]],
        [[0], [1]],
        [[1, 0]],
        [[0]],
        states=["v_C1", "i_L1"],
        inputs=["V1"],
        outputs=["v(3)"],
        x0=[2, 0],
        title="series RLC",
        definitions=["v_C1 = v(3)", "i_L1 = i(L1), from 2 to 3"],
    )
    assert model_text(model) == (
        "series RLC\n"
        "states (2):\n"
        "  v_C1 = v(3)\n"
        "  i_L1 = i(L1), from 2 to 3\n"
        "inputs (1): V1\n"
        "outputs (1): v(3)\n"
        "\n"
        "state equations:\n"
        "  d/dt v_C1 = 2 i_L1\n"
        "  d/dt i_L1 = -v_C1 - 3 i_L1 + V1\n"
        "output equations:\n"
        "  v(3) = v_C1\n"
        "\n"
        "A =\n"
        "        v_C1  i_L1\n"
        "  v_C1     0     2\n"
        "  i_L1    -1    -3\n"
        "B =\n"
        "        V1\n"
        "  v_C1   0\n"
        "  i_L1   1\n"
        "C =\n"
        "        v_C1  i_L1\n"
        "  v(3)     1     0\n"
        "D =\n"
        "        V1\n"
        "  v(3)   0\n"
        "x0 = [2, 0]\n"
    )


def test_ode_report_writes_both_forms_and_the_initial_values():
    # seed 001, example 1.12: (D^2 + 2 D + 1) y = (D^2 + 1) x; y(0-) = c x0 = 0, y'(0-) = c A x0 = -2 [0 1] x0
    e = differential_equation([[0, 1], [-1, -2]], [0, 1], [0, -2], [1], [1, 0], input="V1", output="v(2)")
    assert ode_text(e) == (
        "y = v(2), x = V1, D = d/dt\n"
        "  (D^2 + 2 D + 1) y = (D^2 + 1) x\n"
        "  y'' + 2 y' + y = x'' + x\n"
        "initial values (x = 0 for t < 0; the state at 0- from IC=): y(0-) = 0, y'(0-) = 2\n"
        "order 2 = the model's 2 states: nothing cancels\n"
    )


def test_hidden_mode_report_names_its_kind_and_states():
    mode = HiddenMode(-2.0 + 0j, 1, True, False, (("v_C1", 2 / 3), ("i_L1", 1 / 3)))
    assert hidden_mode_text(mode) == "-2 (uncontrollable; carried by v_C1 67%, i_L1 33%)"
    pair = HiddenMode(1j, 1, True, True, (("v_C2", 0.5), ("i_L2", 0.5)))
    assert hidden_mode_text(pair) == "0 ± 1j (uncontrollable and unobservable; carried by v_C2 50%, i_L2 50%)"


def test_difference_equations_and_discrete_transfer_functions():
    assert difference_equation([0, 1], [1, -1]) == "y[k] = y[k-1] + u[k-1]"
    assert difference_equation([0.5, 0.5], [2, -2], output="v", input="e") == "v[k] = v[k-1] + 0.25 e[k] + 0.25 e[k-1]"
    assert difference_equation([0], [1]) == "y[k] = 0"
    # zoh of 1/(s + 1) at T = ln 2: (1 - e^-T)/(z - e^-T) = 0.5/(z - 0.5)
    h = TransferFunction([], [-1], 1.0, input="V1", output="v(2)")
    text = discrete_transfer_text(h, np.array([0.0, 0.5]), np.array([1.0, -0.5]), math.log(2), "zoh")
    assert text == "H(z) = (0.5) / (z - 0.5)    (T = 0.6931471806 s, zoh)\nv(2)[k] = 0.5 v(2)[k-1] + 0.5 V1[k-1]\n"
