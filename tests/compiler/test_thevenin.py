"""Thévenin and Norton equivalents against hand derivations and ngspice, and the limits said in words."""

import dataclasses

import numpy as np
import pytest

import netc
from tests.support import ngspice

# V1 = 12 V behind R1 = 1k, R2 = 2k to ground at node 2, then R3 = 500 to the port at node 3, C1 = 1u at node 3,
# and I1 = 1 mA pushed into node 3 from ground. Sources zeroed: (R1 || R2) + R3 in parallel with C1.
DECK = """thevenin deck
V1 1 0 DC 12 AC 1
R1 1 2 1k
R2 2 0 2k
R3 2 3 500
C1 3 0 1u
I1 0 3 DC 1m
"""
R1, R2, R3, C1 = 1e3, 2e3, 500.0, 1e-6
RTH = R1 * R2 / (R1 + R2) + R3


def test_a_divider_with_a_current_source_has_the_hand_derived_equivalent():
    eq = netc.thevenin(netc.parse(DECK), "3")
    # Voc: 12 V through the divider (8 V at node 2 unloaded) plus I1 through Rth: 8 + 1e-3 * Rth
    assert eq.voc == pytest.approx(12 * R2 / (R1 + R2) + 1e-3 * RTH, rel=1e-12)
    # Zth = Rth || 1/(s C1) = Rth / (Rth C1 s + 1)
    for s in (0.0, 1e3j, 2e4 + 1e4j):
        assert complex(eq.zth(s)) == pytest.approx(RTH / (RTH * C1 * s + 1), rel=1e-12)
    # Isc: the short takes all of I1 and the divider's Norton current 8 V / Rth
    assert eq.isc == pytest.approx(12 * R2 / (R1 + R2) / RTH + 1e-3, rel=1e-12)
    assert eq.isc == pytest.approx(eq.voc / eq.zth(0.0).real, rel=1e-12)
    # Voc(s) per the AC phasor of V1 (I1 has none): V1 (R2/(R1+R2)) / (Rth C1 s + 1)
    assert complex(eq.voc_s(1e3j)) == pytest.approx(R2 / (R1 + R2) / (RTH * C1 * 1e3j + 1), rel=1e-12)
    assert complex(eq.yn(1e3j)) == pytest.approx(1 / complex(eq.zth(1e3j)), rel=1e-12)
    assert eq.notes == ()


@pytest.mark.ngspice
@pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
def test_the_dc_values_are_ngspices_operating_points():
    eq = netc.thevenin(netc.parse(DECK), "3", "2")
    open_port = ngspice.run_op(DECK, ["v(3,2)"])
    shorted = ngspice.run_op(DECK + "Vshort 3 2 0\n", ["i(Vshort)"])
    assert eq.voc == pytest.approx(open_port["v(3,2)"], rel=1e-9)
    assert eq.isc == pytest.approx(shorted["i(Vshort)"], rel=1e-9)  # from node 3 through the short to node 2


def test_a_current_source_alone_has_an_infinite_zth_and_a_norton_form():
    # the front end refuses a deck whose node only a current source reaches (its voltage is undefined), so the
    # circuit is built in Python: the port 1-0 sees I1 alone, and a divider elsewhere gives the DC solve a ground
    loaded = netc.parse("current source\nI1 0 1 2m\nR9 1 0 1k\nV1 2 0 1\nR1 2 0 1k\n")
    alone = dataclasses.replace(loaded, elements=tuple(e for e in loaded.elements if e.name != "R9"))
    eq = netc.thevenin(alone, "1")
    assert eq.zth is None and eq.voc is None
    assert eq.yn is not None and eq.yn.gain == 0
    assert eq.isc == pytest.approx(2e-3)  # all of I1 flows from node 1 through the short to ground
    assert "Zth is infinite" in eq.notes[0] and "Norton" in eq.notes[0]


def test_a_voltage_source_across_the_port_has_a_zero_zth_and_no_isc():
    eq = netc.thevenin(netc.parse("held\nV1 1 0 5\nR1 1 2 1k\nR2 2 0 1k\n"), "1")
    assert eq.voc == pytest.approx(5.0) and eq.zth.gain == 0 and eq.isc is None and eq.yn is None
    assert any("Zth = 0" in note and "Isc is infinite" in note for note in eq.notes)


def test_an_inductor_across_the_port_leaves_the_dc_short_current_undetermined():
    eq = netc.thevenin(netc.parse("rl\nV1 1 0 DC 3 AC 1\nR1 1 2 100\nL1 2 0 10m\n"), "2")
    assert eq.voc == pytest.approx(0.0, abs=1e-12)  # L1 is a short at DC
    # the short and L1 both carry DC with no resistance between them: how 30 mA splits is not determined
    assert eq.isc is None and "loop of inductors and voltage sources" in eq.notes[0]
    assert complex(eq.zth(1e4j)) == pytest.approx(1 / (1 / 100 + 1 / (1e4j * 10e-3)), rel=1e-12)


def test_the_json_has_the_contract_shape():
    data = netc.thevenin(netc.parse(DECK), "3").to_json()
    assert {"voc", "zth", "isc", "voc_s"} <= set(data)
    assert {"from", "to", "num", "den", "zeros", "poles", "gain"} <= set(data["zth"])
    assert data["zth"]["num"] == pytest.approx([RTH / (RTH * C1)]) and data["from"] == "3"


def test_the_port_must_be_two_nodes_of_the_circuit():
    ckt = netc.parse(DECK)
    with pytest.raises(netc.CircuitError, match="there is no node 'x'"):
        netc.thevenin(ckt, "x")
    with pytest.raises(netc.CircuitError, match="one node"):
        netc.thevenin(ckt, "3", "3")


@pytest.mark.ngspice
@pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
def test_two_port_z_of_a_finite_gain_stage_matches_ngspices_ac():
    # a non-reciprocal two-port (a VCVS of gain 5 behind 100 ohm): z from two ngspice AC runs, one test current each
    deck = "stage\nR1 1 0 1k\nC1 1 0 1u\nE1 3 0 1 0 5\nR2 3 2 100\nL2 2 0 1m\n"
    z = netc.twoport(netc.parse(deck), ("1", "0"), ("2", "0"), "z")
    freqs = [10.0, 1e3, 1e5]
    for j, port in enumerate(("1", "2")):
        _, response = ngspice.run_ac(deck + f"Itest 0 {port} DC 0 AC 1\n", ["v(1)", "v(2)"], freqs)
        for i, signal in enumerate(("v(1)", "v(2)")):
            got, want = z[i, j](2j * np.pi * np.array(freqs)), response[signal]
            np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-12 * np.abs(want).max(initial=1.0))
    assert not z.reciprocal
