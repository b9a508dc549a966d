"""Behavioural expressions: values with ngspice's B-source meanings, and exact derivatives (against SymPy's
and against the kink conventions of ngspice's inpptree.c)."""

import math

import numpy as np
import pytest

import netc
from netc.compiler.nonlinear.behaviour import OutOfRange, compile_expression, evaluate

sympy = pytest.importorskip("sympy")


def tree_of(text: str):
    """The bound tree of ``text`` as a B source of a small circuit reading v(a), v(b) (controls 0 and 1)."""
    ckt = netc.parse(f"t\nVa a 0 1\nVb b 0 1\nB1 o 0 V={{{text}}}\nR1 o 0 1\n")
    behaviour = ckt.element("B1").behaviour
    order = [c.name for c in behaviour.controls]
    return behaviour.tree, order


def value_and_gradient(text: str, a: float, b: float):
    tree, order = tree_of(text)
    values = {"a": a, "b": b}
    value, gradient = evaluate(tree, [values[name] for name in order])
    return value, dict(zip(order, gradient))


SMOOTH = [
    "v(a)*v(b) + 3", "v(a)/v(b)", "exp(v(a))*sin(v(b))", "cos(v(a)) - tan(v(b))", "tanh(v(a)*v(b))",
    "sqrt(v(a)) * ln(v(b))", "log10(v(a)) + log(v(b))", "sinh(v(a)) + cosh(v(b))", "atan(v(a)) + asin(v(b)/3)",
    "acos(v(b)/3) + asinh(v(a)) + atanh(v(b)/4)", "v(a)**3 + v(b)^2", "pow(v(a), 2.5)", "pwr(v(a), v(b))",
    "v(a)**v(b)", "atan2(v(a), v(b))", "-v(a) + (v(b) - 2)*(v(a) + 1)",
]  # fmt: skip
_SYMPY = {"ln": sympy.log, "log": sympy.log, "log10": lambda x: sympy.log(x, 10), "pow": lambda x, y: x**y,
          "pwr": lambda x, y: x**y, "atan2": sympy.atan2}  # fmt: skip


@pytest.mark.parametrize("text", SMOOTH)
@pytest.mark.parametrize("point", [(0.7, 1.3), (1.9, 0.4)])
def test_smooth_expressions_and_their_exact_derivatives(text, point):
    a, b = sympy.symbols("a b")
    expression = sympy.sympify(text.replace("v(a)", "a").replace("v(b)", "b").replace("^", "**"), locals=_SYMPY)
    value, gradient = value_and_gradient(text, *point)
    at = {a: point[0], b: point[1]}
    assert value == pytest.approx(float(expression.subs(at)), rel=1e-13)
    for symbol, name in ((a, "a"), (b, "b")):
        expected = float(sympy.diff(expression, symbol).subs(at))
        assert gradient.get(name, 0.0) == pytest.approx(expected, rel=1e-12, abs=1e-14), name


@pytest.mark.parametrize(
    "text, a, b, value, da, db",
    [
        ("abs(v(a))", 0.0, 0.0, 0.0, 0.0, 0.0),  # the slope of abs is sgn: 0 at the kink
        ("abs(v(a))", -2.0, 0.0, 2.0, -1.0, 0.0),
        ("u(v(a))", 0.0, 0.0, 0.5, 0.0, 0.0),  # ngspice's step is 1/2 at 0, with slope 0
        ("uramp(v(a))", 0.0, 0.0, 0.0, 0.5, 0.0),  # the ramp's slope is the step: 1/2 at 0
        ("uramp(v(a))", 2.0, 0.0, 2.0, 1.0, 0.0),
        ("min(v(a), v(b))", 1.0, 1.0, 1.0, 0.0, 1.0),  # a tie takes the second argument's slope
        ("max(v(a), v(b))", 1.0, 1.0, 1.0, 0.0, 1.0),
        ("min(v(a), v(b))", 0.5, 1.0, 0.5, 1.0, 0.0),
        ("max(v(a), v(b), 3)", 0.5, 1.0, 3.0, 0.0, 0.0),
        ("v(a) > v(b) ? v(a)*2 : v(b)*3", 2.0, 1.0, 4.0, 2.0, 0.0),
        ("v(a) > v(b) ? v(a)*2 : v(b)*3", 0.0, 1.0, 3.0, 0.0, 3.0),
        ("if(v(a) - 1, 1/0, v(b))", 1.0, 2.0, 2.0, 0.0, 1.0),  # only the branch taken is evaluated
        ("sgn(v(a)) + floor(v(b)) + nint(2.5)", -1.0, 1.7, 2.0, 0.0, 0.0),
        ("(v(a) < 1) + (v(b) >= 1) + !v(a)", 0.0, 1.0, 3.0, 0.0, 0.0),
        ("(-v(a))**3", 2.0, 0.0, 8.0, 12.0, 0.0),  # ngspice's power is |a| ** b: |-a|^3 = a^3 here
        ("pwr(-v(a), 3)", 2.0, 0.0, -8.0, -12.0, 0.0),  # sign(-a) |a|^3 = -a^3
        ("sqrt(v(a))", 0.0, 0.0, 0.0, 1e32, 0.0),  # 1/(2 sqrt(0)), divided with ngspice's fudge 1e-32
        ("1/v(a)", 0.0, 0.0, 1e32, -1e32, 0.0),  # -1/0^2, the same fudge
    ],
)
def test_kinks_and_singular_points_follow_ngspice(text, a, b, value, da, db):
    found, gradient = value_and_gradient(text, a, b)
    assert found == pytest.approx(value, rel=1e-12)
    assert gradient.get("a", 0.0) == pytest.approx(da, rel=1e-12)
    assert gradient.get("b", 0.0) == pytest.approx(db, rel=1e-12)


@pytest.mark.parametrize("text", ["sqrt(v(a))", "ln(v(a))", "log10(v(a))", "asin(v(a))", "v(a)**0.5"])
def test_functions_out_of_their_domain_are_errors_as_in_ngspice(text):
    tree, order = tree_of(text)
    point = [-2.0 if name == "a" else 1.0 for name in order] if text != "v(a)**0.5" else [0.0]
    with pytest.raises(OutOfRange):
        evaluate(tree, point)


def test_time_is_zero_at_the_operating_point_and_temper_the_circuit_temperature():
    tree, _ = tree_of("time + temper")
    assert evaluate(tree, [], temper=50.0)[0] == 50.0
    assert evaluate(tree, [], time=1e-3)[0] == pytest.approx(27.001)


def test_deep_expressions_need_no_recursion():
    text = "+".join(["v(a)"] * 900)
    value, gradient = value_and_gradient(text, 2.0, 0.0)
    assert value == 1800.0 and gradient["a"] == 900.0


def test_trig_reduces_its_argument_as_ngspice_does():
    value, gradient = value_and_gradient("sin(v(a))", 1e3, 0.0)
    reduced = 1e3 - math.trunc(1e3 / (2 * math.pi)) * 2 * math.pi
    assert value == math.sin(reduced) and gradient["a"] == math.cos(reduced)
    assert np.isclose(value, math.sin(1e3), atol=1e-12)


def test_a_program_compiled_once_evaluates_anywhere_with_either_branch():
    """The jumps of a compiled ternary are fixed at compile time and no state survives an evaluation."""
    tree, order = tree_of("v(a) > 1 ? v(a)*v(b) : 3*v(b) + 1")
    program = compile_expression(tree, len(order))
    for a, b in [(2.0, 5.0), (0.5, 5.0), (2.0, -1.0), (0.5, -1.0)]:
        values = dict(zip(order, program.evaluate([{"a": a, "b": b}[name] for name in order])[1]))
        value = program.evaluate([{"a": a, "b": b}[name] for name in order])[0]
        expected = (a * b, b, a) if a > 1 else (3 * b + 1, 0.0, 3.0)  # value, d/da, d/db
        assert (value, values.get("a", 0.0), values.get("b", 0.0)) == expected


def test_deeply_nested_ternaries_compile_and_run_without_recursion():
    text = "v(a)"
    for k in range(300):
        text = f"(v(a) > {k} ? 1 : {text})"
    assert value_and_gradient(text, -2.0, 0.0) == (-2.0, {"a": 1.0})
    assert value_and_gradient(text, 150.5, 0.0) == (1.0, {"a": 0.0})


def test_a_power_beyond_the_largest_float_is_inf_not_an_exception():
    """``|a| ** b`` is C's pow: 2 ** 2000 and 0 ** -1 are inf (with their slopes), as in ngspice."""
    value, gradient = value_and_gradient("2 ** v(a)", 2000.0, 0.0)
    assert value == math.inf and gradient["a"] == math.inf  # 2^a ln 2
    value, gradient = value_and_gradient("0 ** v(b)", 0.0, -1.0)
    assert value == math.inf and gradient["b"] == -math.inf  # 0^b ln 0


@pytest.mark.parametrize(
    "text, a, message",
    [
        ("sinh(v(a))", 800.0, "sinh(800) is out of range"),  # ngspice: "800 out of range for sinh"
        ("cosh(v(a))", -800.0, "cosh(-800) is out of range"),
        ("atan2(v(a), v(a))", 0.0, "the slope of atan2(0, 0) is undefined"),
    ],
)
def test_overflow_and_undefined_slopes_are_out_of_range_not_python_errors(text, a, message):
    """Regression: sinh/cosh beyond the largest float raised OverflowError and atan2's slope at the origin
    ZeroDivisionError, which the Newton solvers do not catch: netc op stopped with an internal error."""
    tree, order = tree_of(text)
    with pytest.raises(OutOfRange, match=message.replace("(", r"\(").replace(")", r"\)")):
        evaluate(tree, [a for _ in order])


@pytest.mark.parametrize("function", ["floor", "ceil", "int", "nint"])
def test_rounding_infinity_is_infinity_not_a_python_error(function):
    """Regression: floor(inf) and round(inf) raised OverflowError; C's (and so ngspice's) give inf."""
    assert value_and_gradient(f"{function}(v(a))", math.inf, 0.0) == (math.inf, {"a": 0.0})


@pytest.mark.parametrize("text", ["v(a) % 3", "sin(v(a))", "cos(v(a))", "tan(v(a))"])
def test_modulus_and_trig_of_infinity_are_nan_not_a_python_error(text):
    """Regression: fmod(inf, 3) and sin(inf) raised ValueError; C's fmod and sin give nan."""
    value, _ = value_and_gradient(text, -math.inf, 0.0)
    assert math.isnan(value)


def test_an_overflowing_sinh_is_a_positioned_solver_error(tmp_path, capsys):
    """Regression: `netc op` of a B source sinh(800) ended in an internal error (OverflowError)."""
    from netc.cli import main

    deck = tmp_path / "sinh.cir"
    deck.write_text("sinh\nV1 a 0 800\nB1 0 b I={sinh(v(a))}\nR1 b 0 1\n.op\n.end\n")
    assert main(["op", str(deck)]) == 1
    message = capsys.readouterr().err
    assert f"{deck}:2:1: error: the DC operating point did not converge" in message
    assert "internal error" not in message


@pytest.mark.parametrize("text", ["1/v(a)", "sqrt(v(a))", "ln(v(a))"])
def test_a_division_by_zero_without_gmin_is_out_of_range(text):
    """Regression: with .options gmin=0 (no fudge factor) these raised ZeroDivisionError at v(a) = 0;
    ngspice's PTdivide returns HUGE there, which its B source reports as out of range."""
    tree, _ = tree_of(text)
    with pytest.raises(OutOfRange, match="division by zero"):
        evaluate(tree, [0.0], gmin=0.0)
    assert evaluate(tree, [4.0], gmin=0.0)[0] == {"1/v(a)": 0.25, "sqrt(v(a))": 2.0, "ln(v(a))": math.log(4.0)}[text]
