"""netc's operating points against ngspice 39's: hand-written decks of every device in every region, and
random networks of resistors, sources and devices (hypothesis)."""

import pytest
from hypothesis import example, given

import netc
from tests.support import ngspice

from .decks import DECKS
from .harness import agree, random_deck

pytestmark = [pytest.mark.ngspice, pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")]


@pytest.mark.parametrize("name", sorted(DECKS))
def test_the_operating_point_is_ngspices(name):
    agree(f"{name}\n{DECKS[name]}\n")


#: a random-profile finding: drain, source and bulk tied, where ngspice's id is 0 and netc's 2.7e-18 A
TIED_MOSFET = """random network
RG0 n1 0 1k
RG1 n2 0 1k
V0 s0 0 -9
RS0 s0 n1 100
M0 n1 n2 n1 n1 mnmos0 w=10u l=1u
.model mnmos0 NMOS(LEVEL=1 VTO=0.5 KP=20u LAMBDA=0 GAMMA=0 RD=1 RS=1 TOX=10n)
"""


@given(random_deck())
@example(TIED_MOSFET)
def test_random_networks_of_devices_agree_with_ngspice(deck):
    agree(deck)


def test_a_linear_value_expression_gives_the_linear_elements_answer():
    diode = "V1 1 0 3\nR1 1 2 1k\nD1 2 0 dm\n.model dm D(IS=1e-14)\nR2 3 0 1k\nR3 4 0 2k\n"
    linear = netc.operating_point(netc.parse(f"t\n{diode}E1 3 0 2 0 2.5\nG1 4 0 2 0 1m\n"))
    behavioural = netc.operating_point(netc.parse(f"t\n{diode}E1 3 0 value={{2.5*v(2)}}\nG1 4 0 cur={{1m*v(2)}}\n"))
    for key, value in linear.items():
        assert behavioural[key] == pytest.approx(value, rel=1e-13, abs=1e-18), key


def test_vectors_of_devices_in_subcircuits_carry_ngspices_names():
    deck = f"sub\n{DECKS['models in subcircuits']}\n.subckt two a\nX9 a c vcc stage\nRL2 c 0 1k\n.ends\nX3 c2 two\n"
    ours = agree(deck)
    assert "@q.x1.q1[ic]" in ours and "@q.x3.x9.q1[gm]" in ours
    assert [d.name for d in ours.devices][:2] == ["X1.Q1", "X2.Q1"]


def test_instance_parameters_on_a_mosfets_model_card_apply_where_the_instance_gives_none():
    # ngspice 39 takes W, L, AD, AS, PD, PS, NRD and NRS from the .model card (not M); netc ignored them with a
    # warning and its drain current was 10 times off (found by this stop's vec17)
    text = ("card defaults\nV1 d 0 2\nM1 d d 0 0 NM\nM2 d d 0 0 NM W=5u\nR1 d s 1k\nM3 s d 0 0 NM M=2\n"
            ".model NM NMOS(LEVEL=1 VTO=0.5 KP=40u W=20u L=2u AD=3p AS=2p PD=5u PS=4u NRD=2 NRS=3 RSH=10 "
            "CJ=1e-4 CJSW=1e-10)\n")  # fmt: skip
    ours = agree(text)
    assert ours["@m1[id]"] > 3 * ours["@m2[id]"]  # W = 20u from the card against the instance's 5u
    assert not [w for w in netc.parse(text).warnings if "ignored" in w.message]
