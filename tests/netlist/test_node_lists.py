"""Node lists in parentheses, as ngspice reads them (PySpice writes ``E1 (amp_out 0) (amp_in 0) -10``)."""

import pytest

import netc
from netc.netlist.nodelists import without_node_parentheses
from netc.netlist.preprocess import Card

from .ngspice_probe import device_values, needs_ngspice

# ngspice 39 (`op`): v(o1) = -10, v(o2) = -1, v(o3) = -4 (F1 mirrors i(V1) = -2 mA), v(o4) = -10, v(o5) = v(o6) = 0.5
DECK = """V1 in 0 1
R1 in 0 1k
E1 (o1 0) (in 0) -10
R2 o1 0 1k
G1 (o2,0) (in,0) 1m
R3 o2 0 1k
F1 (o3 0) V1 -2e3
R4 o3 0 1
E2 o4 0 (in 0) -10
R5 o4 0 1k
R6 (in o5) 1k
R7 o5 0 1k
X1 (in o6) half
.subckt half a b
R1 a b 1k
R2 b 0 1k
.ends
"""
EXPECTED = {"v(o1)": -10.0, "v(o2)": -1.0, "v(o3)": -4.0, "v(o4)": -10.0, "v(o5)": 0.5, "v(o6)": 0.5}


def test_parenthesised_node_lists_read_as_ngspice_reads_them():
    # issue 16, item 8: refused before ("E1: expected four nodes and a gain after the name, got '(o1'")
    found = netc.operating_point(netc.parse("t\n" + DECK))
    assert {signal: found[signal] for signal in EXPECTED} == pytest.approx(EXPECTED, rel=1e-12)


@needs_ngspice
@pytest.mark.ngspice
def test_parenthesised_node_lists_agree_with_ngspice():
    assert device_values(DECK, list(EXPECTED)) == pytest.approx(EXPECTED, rel=1e-6)


@pytest.mark.parametrize(
    "card, read",
    [
        ("E1 (out 0 in 0) -10", "E1  out 0 in 0  -10"),
        ("E1 (o 0) opamp (p m) 1e5", "E1  o 0  opamp  p m  1e5"),
        ("V1 (1 0) SIN(0 1 1k)", "V1  1 0  SIN(0 1 1k)"),
        ("R1 (1 2) {a*(2)}", "R1  1 2  {a*(2)}"),
        ("X1 (a b) s params: q={(1)}", "X1  a b  s params: q={(1)}"),
        ("R2 1 2 )", "R2 1 2 )"),
        ("V2 1 0 sin(0 1", "V2 1 0 sin(0 1"),
    ],
)
def test_only_the_node_list_loses_its_parentheses_and_columns_stay(card, read):
    assert without_node_parentheses(Card(card, "f.cir", 3, 1)).text == read


def test_a_node_list_error_keeps_its_position():
    with pytest.raises(netc.NetlistError) as caught:
        netc.parse("t\nV1 in 0 1\nE1 (o1 0) (in 0)\n")
    [diagnostic] = caught.value.errors
    assert (diagnostic.span.line, diagnostic.span.column) == (3, 17)
    assert diagnostic.message.startswith("E1: expected a gain after the four nodes")
