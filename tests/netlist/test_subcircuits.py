"""Subcircuits: hierarchical names, parameters with ngspice's scoping, and every way a hierarchy can be wrong."""

import pytest

import netc
from netc.netlist.diagnostics import LimitError
from netc.netlist.limits import Limits

from .ngspice_probe import device_values, needs_ngspice

# The deck of /tmp x1.cir, run with ngspice 39 (`op`, `show r : resistance`); its
# element values are recorded in test_parameters_follow_ngspice below.
DIVIDERS = """.param g=10 rr=7
.subckt div in out params: r1=1k r2={r1*2}
R1 in out {r1}
R2 out 0 {r2}
R3 out 0 {g}
.ends div
.subckt two a b w=5
X1 a b div r1={w}
Xq a b div
.ends
X1 1 2 div
X2 1 3 div r1=2k
X3 1 4 div params: r2=3k
X4 1 5 two w={rr}
X5 1 6 two
V1 1 0 1
"""

NGSPICE_DIVIDERS = {
    "X1.R1": 1000, "X1.R2": 2000, "X1.R3": 10,
    "X2.R1": 2000, "X2.R2": 4000, "X2.R3": 10,
    "X3.R1": 1000, "X3.R2": 3000, "X3.R3": 10,
    "X4.X1.R1": 7, "X4.X1.R2": 14, "X4.X1.R3": 10,
    "X4.Xq.R1": 1000, "X4.Xq.R2": 2000, "X4.Xq.R3": 10,
    "X5.X1.R1": 5, "X5.X1.R2": 10, "X5.X1.R3": 10,
    "X5.Xq.R1": 1000, "X5.Xq.R2": 2000, "X5.Xq.R3": 10,
}  # fmt: skip


def test_parameters_follow_ngspice():
    # defaults may use earlier parameters, instance values are evaluated where the
    # instance is, and globals are seen inside
    ckt = netc.parse("dividers\n" + DIVIDERS)
    assert {e.name: e.value for e in ckt.elements if e.name.startswith("X")} == NGSPICE_DIVIDERS


@needs_ngspice
@pytest.mark.ngspice
def test_parameters_agree_with_ngspice():
    def ngspice_name(name):  # X4.X1.R1 -> r.x4.x1.r1
        parts = name.lower().split(".")
        return f"@{parts[-1][0]}.{'.'.join(parts[:-1])}.{parts[-1]}[resistance]"

    found = device_values(DIVIDERS, [ngspice_name(n) for n in NGSPICE_DIVIDERS])
    assert {n: found[ngspice_name(n)] for n in NGSPICE_DIVIDERS} == pytest.approx(NGSPICE_DIVIDERS)


def test_scoping_is_dynamic_as_in_ngspice():
    # ngspice 39: a subcircuit sees the parameters of the instance that placed it (r.x5.x1.r1 = 5)
    text = "t\n.subckt div in out\nR1 in out {w}\n.ends\n.subckt two a b w=5\nX1 a b div\n.ends\nX5 1 6 two\nV1 1 0 1\nR9 6 0 1\n"
    assert netc.parse(text).element("X5.X1.R1").resistance == 5.0


def test_names_of_elements_nodes_and_instances_are_hierarchical():
    text = """t
.subckt inner p q
Ra p m 1k
Cb m q 1u
.ends
.subckt outer x y
Xa x mid inner
R1 mid y 1k
.ends
V1 in 0 1
X1 in 0 outer
"""
    ckt = netc.parse(text)
    assert [e.name for e in ckt.elements] == ["V1", "X1.Xa.Ra", "X1.Xa.Cb", "X1.R1"]
    assert ckt.nodes == ("in", "X1.Xa.m", "X1.mid")
    assert ckt.instances == ("X1", "X1.Xa")
    assert ckt.element("X1.Xa.Cb").nodes == ("X1.Xa.m", "X1.mid")


def test_nested_definitions_are_local_to_their_subcircuit():
    text = "t\n.subckt outer a\n.subckt leaf p\nR1 p 0 1k\n.ends\nX1 a leaf\n.ends\nV1 1 0 1\nX1 1 outer\nX2 1 leaf\n"
    with pytest.raises(netc.NetlistError) as caught:
        netc.parse(text)
    [diagnostic] = caught.value.errors
    assert diagnostic.span.line == 10 and diagnostic.message == "X2: undefined subcircuit 'leaf'"


def test_ground_is_global_inside_subcircuits():
    ckt = netc.parse("t\n.subckt s a\nR1 a gnd 1k\nR2 a 0 1k\n.ends\nV1 1 0 1\nX1 1 s\n")
    assert ckt.element("X1.R1").nodes == ("1", "0") and ckt.nodes == ("1",)


def test_controls_and_couplings_resolve_inside_the_instance():
    text = """t
.subckt xf p s
Vs p m 0
L1 m 0 1m
L2 s 0 4m
K1 L1 L2 0.9
F1 s 0 Vs 2
H1 h 0 vs 10
R1 h 0 1k
.ends
V1 1 0 AC 1
X1 1 2 xf
R2 2 0 50
"""
    ckt = netc.parse(text)
    assert ckt.element("X1.K1").inductor1 == "X1.L1" and ckt.element("X1.K1").inductor2 == "X1.L2"
    assert ckt.element("X1.F1").control == "X1.Vs" and ckt.element("X1.H1").control == "X1.Vs"


def error(text):
    with pytest.raises(netc.NetlistError) as caught:
        netc.parse(text)
    return [(d.span.line, d.span.column, d.message) for d in caught.value.errors]


def test_pin_count_mismatch_is_an_error_at_the_instance():
    [(line, column, message)] = error("t\n.subckt s a b\nR1 a b 1\n.ends\nV1 1 0 1\nX1 1 0 2 s\n")
    assert (line, column) == (6, 1) and message == "X1: subcircuit 's' has 2 pins (a b) but the card connects 3"


def test_undefined_subcircuit_is_an_error_at_the_instance():
    [(line, _, message)] = error("t\nV1 1 0 1\nR1 1 0 1\nX1 1 0 nothing\n")
    assert line == 4 and message == "X1: undefined subcircuit 'nothing'"


def test_unknown_instance_parameter_is_ignored_as_ngspice_does_with_a_warning():
    # ngspice 39 builds r.x1.r1 = 1 for this deck, silently
    ckt = netc.parse("t\n.subckt s a params: r=1\nR1 a 0 {r}\n.ends\nV1 1 0 1\nX1 1 s q=2\n")
    assert ckt.element("X1.R1").resistance == 1.0
    [warning] = ckt.warnings
    assert (warning.span.line, warning.span.column) == (6, 8)
    assert warning.message.startswith("X1: subcircuit 's' has no parameter 'q'; ignored")


def test_undefined_parameter_inside_a_subcircuit_is_reported_once_at_the_card():
    found = error("t\n.subckt s a\nR1 a 0 {nope}\n.ends\nV1 1 0 1\nX1 1 s\nX2 1 s\nX3 1 s\n")
    assert found == [(3, 9, "X1.R1: undefined parameter 'nope' in {nope}")]


def test_recursive_subcircuit_is_an_error():
    [(line, _, message)] = error("t\n.subckt a p\nX1 p b\n.ends\n.subckt b p\nX1 p a\n.ends\nV1 1 0 1\nX1 1 a\n")
    assert line == 6 and "contains itself (a -> b -> a)" in message


def test_subcircuit_instantiating_itself_is_an_error():
    [(line, _, message)] = error("t\n.subckt a p\nR1 p 0 1\nX1 p a\n.ends\nV1 1 0 1\nX1 1 a\n")
    assert line == 4 and "(a -> a)" in message


def test_exponential_expansion_is_refused_before_expanding(monkeypatch):
    from netc.netlist import frontend

    def never(*args, **kwargs):
        raise AssertionError("the hierarchy was expanded")

    monkeypatch.setattr(frontend, "flatten", never)  # the count must stop it before flattening
    levels = ["t", ".subckt l0 a\nR1 a 0 1\n.ends"]
    for level in range(1, 11):
        calls = "\n".join(f"X{k} a l{level - 1}" for k in range(10))
        levels.append(f".subckt l{level} a\n{calls}\n.ends")
    levels.append("V1 1 0 1\nX1 1 l10\n")
    with pytest.raises(LimitError) as caught:
        netc.parse("\n".join(levels))
    [diagnostic] = caught.value.errors
    # 10**10 elements in 1.1e10 instances: the instance count crosses its limit first, at an X card of l6
    assert (
        diagnostic.message
        == "X9: the circuit would expand to more than 1000000 subcircuit instances; this instance alone adds 111111"
    )
    assert diagnostic.span.line == 75 and "Limits.max_instances" in diagnostic.hint


def test_deep_instance_nesting_is_a_limit_error():
    defs = "\n".join(f".subckt s{k} a\nX1 a s{k + 1}\n.ends" for k in range(80)) + "\n.subckt s80 a\nR1 a 0 1\n.ends"
    with pytest.raises(LimitError):
        netc.parse("t\n" + defs + "\nV1 1 0 1\nX1 1 s0\n")


def test_element_limit_is_configurable():
    text = "t\n.subckt s a\nR1 a 0 1\nR2 a 0 1\n.ends\nV1 1 0 1\n" + "".join(f"X{k} 1 s\n" for k in range(10))
    assert len(netc.parse(text).elements) == 21
    with pytest.raises(LimitError):
        netc.parse(text, limits=Limits(max_elements=15))


@pytest.mark.parametrize(
    "text, line, message",
    [
        ("t\n.subckt s a\nR1 a 0 1\nV1 1 0 1\n", 2, ".subckt s has no .ends"),
        ("t\nV1 1 0 1\nR1 1 0 1\n.ends\n", 4, ".ends without .subckt"),
        ("t\n.subckt s a\nR1 a 0 1\n.ends q\nV1 1 0 1\nX1 1 s\n", 4, ".ends q closes .subckt s"),
        ("t\n.subckt s a\n.ends\n.subckt S b\n.ends\nV1 1 0 1\nR1 1 0 1\n", 4, "subcircuit 'S' is defined twice"),
        ("t\n.subckt s a a\nR1 a 0 1\n.ends\nV1 1 0 1\nR1 1 0 1\n", 2, ".subckt s: pin 'a' is listed twice"),
    ],
)
def test_malformed_definitions_are_errors_at_their_cards(text, line, message):
    found = error(text)
    assert found[0][0] == line and found[0][2].startswith(message)


def test_duplicate_element_names_inside_a_subcircuit_are_reported_once():
    found = error("t\n.subckt s a\nR1 a 0 1\nr1 a 0 2\n.ends\nV1 1 0 1\nX1 1 s\nX2 1 s\n")
    assert [(line, message[:6]) for line, _, message in found] == [(4, "X1.r1:")]


def test_instances_expand_many_times():
    text = (
        "t\n.subckt rc a b\nR1 a m 1k\nC1 m b 1n\n.ends\nV1 n0 0 1\n"
        + "".join(f"X{k} n{k} n{k + 1} rc\n" for k in range(200))
        + "R9 n200 0 1\n"
    )
    ckt = netc.parse(text)
    # first appearances: V1 (n0), X0.R1 (n0, X0.m), X0.C1 (X0.m, n1)
    assert len(ckt.elements) == 402 and ckt.nodes[:3] == ("n0", "X0.m", "n1")


def test_deep_nesting_is_caught_through_an_already_counted_subcircuit():
    defs = "\n".join(f".subckt s{k} a\nX1 a s{k + 1}\n.ends" for k in range(40)) + "\n.subckt s40 a\nR1 a 0 1\n.ends"
    # s20 is counted first, at depth 1; then s0 reaches it 20 levels down
    with pytest.raises(LimitError):
        netc.parse("t\n" + defs + "\nV1 1 0 1\nX1 1 s20\nX2 1 s0\n", limits=Limits(max_subckt_depth=30))
    assert len(netc.parse("t\n" + defs + "\nV1 1 0 1\nX1 1 s20\nX2 1 s0\n").elements) == 3


# A non-inverting amplifier of gain 1 + R1/R2 = 2 around a subcircuit named opamp (41 of 945 public
# decks name theirs so). ngspice 39: v(3) = 1.99996 = 2 / (1 + 2/1e5).
OPAMP_SUBCIRCUIT = """.subckt opamp inp inm out
E1 out 0 inp inm 1e5
.ends
V1 1 0 1
X1 1 2 3 opamp
R1 3 2 1k
R2 2 0 1k
"""


def test_an_x_card_instantiates_a_subcircuit_named_opamp():
    ckt = netc.parse("t\n" + OPAMP_SUBCIRCUIT)
    assert [e.name for e in ckt.elements] == ["V1", "X1.E1", "R1", "R2"] and not ckt.warnings
    assert netc.operating_point(ckt)["v(3)"] == pytest.approx(2 / (1 + 2 / 1e5), rel=1e-9)


@needs_ngspice
@pytest.mark.ngspice
def test_the_opamp_subcircuit_agrees_with_ngspice():
    found = device_values(OPAMP_SUBCIRCUIT, ["v(3)"])["v(3)"]
    assert netc.operating_point(netc.parse("t\n" + OPAMP_SUBCIRCUIT))["v(3)"] == pytest.approx(found, rel=1e-6)


def test_an_opamp_word_may_be_a_pin_of_an_x_card():
    ckt = netc.parse("t\n.subckt s a b\nR1 a b 1k\n.ends\nV1 opamp 0 1\nX1 opamp 0 s\n")
    assert ckt.element("X1.R1").nodes == ("opamp", "0")


def test_an_undefined_subcircuit_named_opamp_is_an_undefined_subcircuit():
    [(line, column, message)] = error("t\nV1 1 0 1\nR1 1 0 1\nX3 1 0 Opamp\n")
    assert (line, column, message) == (4, 1, "X3: undefined subcircuit 'Opamp'")


def test_an_e_card_beside_a_subcircuit_named_opamp_stays_netcs_op_amp_with_a_warning():
    ckt = netc.parse("t\n" + OPAMP_SUBCIRCUIT + "E9 5 0 opamp 1 5\nR5 5 0 1k\n")
    assert type(ckt.element("E9")).__name__ == "OpAmp" and ckt.element("E9").ideal
    [warning] = ckt.warnings
    assert (warning.span.line, warning.span.column) == (9, 1)
    assert (
        warning.message == "E9: this E card is netc's op-amp, not an instance of subcircuit 'opamp' (at <string>:2:1)"
    )


# Which value an instance parameter takes, ngspice 39's rule (the instance's value, then a .param inside the
# subcircuit, then the .subckt default; dependent .params see the instance's value), checked case by case with
# `op` and `print @r.x1.r1[resistance] ...` on this deck; NGSPICE_INSTANCE_VALUES holds what it printed.
INSTANCE_PARAMETERS = """.subckt defined_inside a b
.param rint=5
R1 a b {rint}
.ends
.subckt default_and_inside a b rint=3
.param rint=5
R1 a b {rint}
.ends
.subckt dependent a b
.param rr={rint*2}
.param rint=5
R1 a b {rr}
.ends
.subckt from_default a b r0=1
.param rint={r0*5}
R1 a b {rint}
.ends
.subckt after_the_card a b
R1 a b {rint}
.param rint=5
.ends
V1 1 0 1
X1 1 0 defined_inside rint = 7
X2 1 0 default_and_inside rint=7
X3 1 0 default_and_inside
X4 1 0 dependent rint=7
X5 1 0 dependent
X6 1 0 from_default rint=7
X7 1 0 from_default r0=2
X8 1 0 after_the_card rint=7
X9 1 0 defined_inside foo=7
"""
NGSPICE_INSTANCE_VALUES = {
    "X1.R1": 7.0, "X2.R1": 7.0, "X3.R1": 5.0, "X4.R1": 14.0, "X5.R1": 10.0,
    "X6.R1": 7.0, "X7.R1": 10.0, "X8.R1": 7.0, "X9.R1": 5.0,
}  # fmt: skip


def test_an_instance_sets_a_parameter_its_subcircuit_defines_with_param():
    # issue 16, item 5: X1 ... rint=7 was ignored with a warning; ngspice 39 applies it
    ckt = netc.parse("t\n" + INSTANCE_PARAMETERS)
    assert {e.name: e.value for e in ckt.elements if e.name != "V1"} == NGSPICE_INSTANCE_VALUES
    [warning] = ckt.warnings  # only X9's foo, which the subcircuit does not define
    assert (warning.span.line, warning.span.column) == (32, 23) and "no parameter 'foo'" in warning.message


@needs_ngspice
@pytest.mark.ngspice
def test_instance_parameters_agree_with_ngspice():
    queries = {name: f"@r.{name.lower()}[resistance]" for name in NGSPICE_INSTANCE_VALUES}
    found = device_values(INSTANCE_PARAMETERS, list(queries.values()))
    assert {name: found[query] for name, query in queries.items()} == NGSPICE_INSTANCE_VALUES


def test_the_reproducer_of_issue_16_gives_ngspices_current():
    # ngspice 39: i(v1) = -0.142857 (1 V over 7 ohm), not netc's former -0.2 (the .param's 5 ohm)
    ckt = netc.parse("t\nV1 2 0 1\nXr 2 0 subr rint = 7\n.subckt subr a b\n.param rint = 5\nR1 a b {rint}\n.ends\n")
    assert netc.operating_point(ckt)["i(V1)"] == pytest.approx(-1 / 7, rel=1e-12)


def test_instance_parameters_for_a_subcircuit_without_parameters_are_an_error_as_in_ngspice():
    # ngspice 39: "Mismatch: 0 formal but 1 actual params", a fatal error
    [(line, column, message)] = error("t\nV1 1 0 1\nX1 1 0 s rint=7\n.subckt s a b\nR1 a b 1\n.ends\n")
    assert (line, column) == (3, 10)
    assert message == "X1: subcircuit 's' has no parameters, but the card sets 'rint'"
