"""The expression interpreter: ngspice's operators and functions, safe by construction, positioned errors."""

import math

import pytest

import netc
from netc.netlist.diagnostics import LimitError, NetlistError, Span
from netc.netlist.expressions import evaluate, parse_expression
from netc.netlist.limits import Limits

from .ngspice_probe import device_values, needs_ngspice


def value(text, **params):
    expression = parse_expression(text, lambda k: Span("<expr>", 1, 1 + k))
    return evaluate(expression, lambda name: params.get(name))


# Recorded with ngspice 39: "Rk k 0 {EXPR}" cards, `op` then `show r : resistance`.
NGSPICE_EXPRESSIONS = [
    ("2^3", 8.0),
    ("2**3", 8.0),
    ("2^3^2", 64.0),  # left to right in ngspice
    ("2**3**2", 64.0),
    ("-2^2", -4.0),  # unary minus binds looser than ^
    ("2^-1", 0.5),
    ("2*3+4/2-1", 7.0),
    ("-(3)", -3.0),
    ("+4", 4.0),
    ("10%3", 1.0),
    ("1/3", 1 / 3),
    ("log(10)", math.log(10)),  # natural logarithm
    ("ln(10)", math.log(10)),
    ("log10(100)", 2.0),
    ("int(2.7)", 2.0),
    ("exp(1)", math.e),
    ("floor(2.5)+ceil(2.5)", 5.0),
    ("pow(2,10)", 1024.0),
    ("min(3,4)+max(3,4)", 7.0),
    ("abs(-3)", 3.0),
    ("sinh(1)", math.sinh(1)),
    ("sqrt(16)+tan(0)+cos(0)+sin(0)", 5.0),
    ("asin(1)+acos(1)+atan(1)", math.pi / 2 + math.pi / 4),
    ("cosh(0)+tanh(0)", 1.0),
]


@pytest.mark.parametrize("text, expected", NGSPICE_EXPRESSIONS)
def test_expression_value_is_what_ngspice_computes(text, expected):
    assert value(text) == pytest.approx(expected, rel=1e-12)


@needs_ngspice
@pytest.mark.ngspice
def test_expressions_agree_with_ngspice():
    cards = "\n".join(f"R{k} n{k} 0 {{{t}}}" for k, (t, _) in enumerate(NGSPICE_EXPRESSIONS)) + "\nV1 n0 0 1"
    found = device_values(cards, [f"@r{k}[resistance]" for k in range(len(NGSPICE_EXPRESSIONS))])
    ours = netc.parse("expressions\n" + cards)
    for k, (text, _) in enumerate(NGSPICE_EXPRESSIONS):
        assert ours.element(f"R{k}").resistance == pytest.approx(found[f"@r{k}[resistance]"], rel=1e-6), text


def test_extensions_beyond_ngspice_pi_e_and_atan2():
    # ngspice 39's numparam knows neither pi nor atan2; netc adds them
    assert value("2*pi") == pytest.approx(2 * math.pi)
    assert value("e") == pytest.approx(math.e)
    assert value("atan2(1,1)") == pytest.approx(math.pi / 4)


def test_parameters_and_function_names_are_case_insensitive():
    assert value("SQRT(R1)", r1=16.0) == 4.0


def test_parameter_shadows_a_constant():
    assert value("pi", pi=3.0) == 3.0


def test_numbers_take_scale_factors():
    assert value("2*1k + 1meg") == pytest.approx(1002000.0)


@pytest.mark.parametrize(
    "text, message",
    [
        ("1/0", "division by zero"),
        ("sqrt(-1)", "domain error"),
        ("log(0)", "domain error"),
        ("exp(1000)", "overflow"),
        ("10^400", "overflow"),
        ("(-8)^(1/3)", "domain error"),
        ("acos(2)", "domain error"),
        ("1e308*10", "overflows"),
        ("10%0", "domain error"),
    ],
)
def test_arithmetic_failures_are_netlist_errors(text, message):
    with pytest.raises(NetlistError) as caught:
        value(text)
    assert message in str(caught.value)


@pytest.mark.parametrize(
    "text, column, message",
    [
        ("1+", 3, "expected an operand after '+'"),
        ("(1+2", 1, "'(' is never closed"),
        ("1+2)", 4, "')' without a matching '('"),
        ("2 3", 3, "missing operator before '3'"),
        ("foo(1)", 1, "unknown function 'foo'"),
        ("sqrt(1,2)", 1, "sqrt() takes 1 argument, not 2"),
        ("a.b", 2, "unexpected character '.'"),
        ("x[0]", 2, "unexpected character '['"),
        ("__import__('os')", 12, 'unexpected character "\'"'),
        ("4k7", 1, "write 4.7k"),
    ],
)
def test_syntax_errors_are_positioned_inside_the_expression(text, column, message):
    with pytest.raises(NetlistError) as caught:
        value(text)
    [diagnostic] = caught.value.diagnostics
    assert diagnostic.span.column == column
    assert message in diagnostic.message


def test_no_python_reaches_evaluation():
    # names are parameters, constants or whitelisted functions, nothing else
    for text in ("__class__", "eval(1)", "open(1)", "exec(1)", "__builtins__"):
        with pytest.raises(NetlistError):
            value(text)


def test_undefined_parameter_is_named_at_its_position():
    with pytest.raises(NetlistError) as caught:
        value("2*width")
    [diagnostic] = caught.value.diagnostics
    assert diagnostic.span.column == 3 and "undefined parameter 'width'" in diagnostic.message


def test_long_expression_is_a_limit_error():
    with pytest.raises(LimitError):
        parse_expression("1+" * 6000 + "1", lambda k: Span("<e>", 1, 1), limits=Limits())


def test_deep_nesting_is_a_limit_error_without_recursion():
    for text in ("(" * 5000 + "1" + ")" * 5000, "-" * 3000 + "1", "1" + "^1" * 3000):
        with pytest.raises(LimitError):
            parse_expression(text, lambda k: Span("<e>", 1, 1), limits=Limits())


def test_expression_error_on_a_card_points_into_the_braces():
    with pytest.raises(NetlistError) as caught:
        netc.parse("t\nV1 1 0 1\nR1 1 0 {1k * (2 +}\n")
    [diagnostic] = caught.value.errors
    # "R1 1 0 {1k * (2 +}": the unclosed '(' is column 14
    assert (diagnostic.span.line, diagnostic.span.column) == (3, 14)
    assert diagnostic.message.startswith("R1: ") and "'(' is never closed" in diagnostic.message


def test_quoted_expression_is_an_expression():
    assert netc.parse("t\nV1 1 0 1\nR1 1 0 '2*1k'\n").element("R1").resistance == 2000.0


def test_mil_inside_braces_is_milli_as_numparam_reads_it_and_warned():
    ckt = netc.parse("t\nV1 1 0 1\nR1 1 0 {10mil}\n")
    assert ckt.element("R1").resistance == pytest.approx(0.01)
    [warning] = ckt.warnings
    assert (warning.span.line, warning.span.column) == (3, 9) and "MIL" in warning.message
