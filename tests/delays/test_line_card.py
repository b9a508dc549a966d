"""The ``T`` card as ngspice reads it: Z0= (or ZO=), TD= or F= [NL=], IC=v1,i1,v2,i2, with positioned errors."""

import pytest

import netc
from netc.netlist.lines import TransmissionLine


def line(card: str) -> TransmissionLine:
    [found] = [e for e in netc.parse(f"t\nV1 a 0 1\nR1 b 0 1\n{card}\n").elements if e.name == "T1"]
    return found


def test_z0_and_td():
    t = line("T1 a 0 b 0 Z0=50 TD=1n")
    assert (t.n_pos, t.n_neg, t.p2_pos, t.p2_neg, t.z0, t.td) == ("a", "0", "b", "0", 50.0, 1e-9)


def test_f_gives_a_quarter_wave_unless_nl_says_otherwise():
    assert line("T1 a 0 b 0 ZO=75 F=1meg").td == pytest.approx(0.25 / 1e6, rel=1e-15)
    assert line("T1 a 0 b 0 z0=75 f=100meg nl=0.5").td == pytest.approx(0.5 / 1e8, rel=1e-15)


def test_td_wins_over_f():
    assert line("T1 a 0 b 0 Z0=50 TD=2n F=1meg").td == 2e-9


def test_ic_lists_the_port_voltages_and_currents():
    t = line("T1 a 0 b 0 Z0=50 TD=1n IC=1,0.02,0.5")
    assert (t.v1, t.i1, t.v2, t.i2) == (1.0, 0.02, 0.5, 0.0)


def test_values_take_parameters():
    t = netc.parse("t\n.param z=60 d=3n\nV1 a 0 1\nT1 a 0 b 0 Z0={z} TD={d*2}\nR1 b 0 1\n").elements[1]
    assert (t.z0, t.td) == (60.0, 6e-9)


@pytest.mark.parametrize(
    "card, message",
    [
        ("T1 a 0 b 0 TD=1n", "T1: the line needs its characteristic impedance Z0="),
        ("T1 a 0 b 0 Z0=50", "T1: the line needs its delay: TD=, or F="),
        ("T1 a 0 b 0 Z0=-50 TD=1n", "T1: Z0=-50 must be positive"),
        ("T1 a 0 b 0 Z0=50 TD=0", "T1: the delay 0 s must be positive"),
        ("T1 a 0 b 0 Z0=50 F=0", "T1: F=0 must be positive"),
        ("T1 a 0 b 0 Z0=50 TD=1n IC=1,2,3,4,5", "T1: IC= takes at most four values"),
        ("T1 a 0 b 0 Z0=50,60 TD=1n", "T1: Z0= takes one value"),
        ("T1 a 0 b 0 Z0=50 TD=1n LEN=3", "T1: parameter 'LEN' is not supported"),
    ],
)
def test_bad_cards_are_positioned_errors(card, message):
    with pytest.raises(netc.NetlistError) as caught:
        netc.parse(f"t\nV1 a 0 1\nR1 b 0 1\n{card}\n")
    [diagnostic] = caught.value.diagnostics
    assert diagnostic.span.line == 4 and diagnostic.message.startswith(message), diagnostic.message
