"""The single-pole op-amp ``Ename out+ out- opamp in+ in- A0 GBW=F [ROUT=R]``.

A(s) = A0 wp / (s + wp), wp = 2 pi GBW / A0. Each circuit's transfer
function is written in closed form beside the assertion (exact to 1e-9),
and the inverting amplifier is also checked against ngspice 39 running a
macromodel built by hand with other internal values (1 kohm, A0/1k S).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import netc
from netc.netlist.diagnostics import NetlistError
from tests.support import ngspice

needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
A0, GBW = 1e5, 1e6
WP = 2 * math.pi * GBW / A0

INVERTING = """inverting amplifier, gain -10, single-pole op-amp
V1 in 0 AC 1
R1 in m 1k
R2 m out 10k
E1 out 0 opamp 0 m 1e5 GBW=1meg
.end
"""


def _tf(text, output):
    (h,) = netc.transfer_functions(netc.parse(text), outputs=[output])
    return h


def test_the_inverting_amplifier_has_the_closed_loop_pole_of_the_gain_bandwidth_product():
    # v- = (R2 V1 + R1 vout)/(R1 + R2), vout = -A v-:  H = -A0 wp R2/(R1 + R2) / (s + wp + A0 wp R1/(R1 + R2))
    R1, R2 = 1e3, 10e3
    h = _tf(INVERTING, "v(out)")
    np.testing.assert_allclose(h.den, [1.0, WP + A0 * WP * R1 / (R1 + R2)], rtol=1e-9)
    np.testing.assert_allclose(h.num, [-A0 * WP * R2 / (R1 + R2)], rtol=1e-9)
    # the -3 dB bandwidth is GBW / (1 + R2/R1) to first order in 1/A0
    assert -h.poles[0].real / (2 * math.pi) == pytest.approx(GBW / 11, rel=2e-4)


def test_rout_divides_with_the_load_inside_the_loop():
    # follower, ROUT = 50 into 1k: k = 1000/1050, H = k A0 wp / (s + wp + k A0 wp)
    text = "follower\nV1 in 0 AC 1\nE1 out 0 opamp in out 1e5 GBW=1meg ROUT=50\nR1 out 0 1k\n.end\n"
    k = 1000 / 1050
    h = _tf(text, "v(out)")
    np.testing.assert_allclose(h.den, [1.0, WP + k * A0 * WP], rtol=1e-9)
    np.testing.assert_allclose(h.num, [k * A0 * WP], rtol=1e-9)


def test_rout_alone_is_a_finite_gain_behind_a_resistor():
    # open loop, A0 = 100 behind 1k into 1k: v(out) = 100 V1 / 2, no state
    text = "open loop\nV1 in 0 AC 1\nE1 out 0 opamp in 0 100 ROUT=1k\nR1 out 0 1k\n.end\n"
    model = netc.compile(netc.parse(text), outputs=["v(out)"])
    assert model.states == ()
    assert _tf(text, "v(out)").dc_gain == pytest.approx(50.0, rel=1e-12)


def test_the_pole_is_a_named_state_and_the_output_current_keeps_the_name():
    text = "open loop\nV1 in 0 AC 1\nE1 out 0 opamp in 0 1e5 GBW=1meg\nR1 out 0 1k\n.end\n"
    model = netc.compile(netc.parse(text), outputs=["v(out)", "i(E1)"])
    assert model.states == ("v_E1.Cp",)
    np.testing.assert_allclose(model.A, [[-WP]], rtol=1e-12)
    # i(E1) flows from out through E1 to ground: -v(out)/R1 = -A(s) V1 / 1k
    (_, h_i) = netc.transfer_functions(model)
    np.testing.assert_allclose(h_i.num, [-A0 * WP / 1e3], rtol=1e-9)
    np.testing.assert_allclose(h_i.den, [1.0, WP], rtol=1e-9)


def test_the_step_response_of_the_follower_is_first_order():
    # follower: H = A0 wp/(s + (1 + A0) wp); step (a 1 ps rise: TR=0 would mean TR = TSTEP): A0/(1 + A0) (1 - exp(-(1 + A0) wp t))
    text = "follower\nV1 in 0 PULSE(0 1 0 1p 1p 1 2)\nE1 out 0 opamp in out 1e5 GBW=1meg\n.tran 10n 2u\n.end\n"
    t, y = netc.transient(netc.parse(text), outputs=["v(out)"])
    rate = (1 + A0) * WP
    np.testing.assert_allclose(y["v(out)"], A0 / (1 + A0) * (1 - np.exp(-rate * t)), atol=2e-4)


@needs_ngspice
def test_the_inverting_amplifier_matches_ngspice_on_a_hand_built_macromodel():
    deck = INVERTING.replace(
        "E1 out 0 opamp 0 m 1e5 GBW=1meg",
        f"G1 0 p 0 m {A0 / 1e3}\nRp p 0 1k\nCp p 0 {A0 / (2 * math.pi * GBW) / 1e3}\nE1 out 0 p 0 1",
    )
    freqs, reference = ngspice.run_ac(deck, ["v(out)"], ("dec", 10, 1.0, 1e7))
    _, ours = netc.ac(netc.parse(INVERTING), freqs, outputs=["v(out)"])
    np.testing.assert_allclose(ours["v(out)"], reference["v(out)"], rtol=1e-6)


@pytest.mark.parametrize(
    ("card", "message"),
    [
        ("E1 out 0 opamp 0 m GBW=1meg", "E1: GBW= and ROUT= need the op-amp's open-loop gain A0"),
        ("E1 out 0 opamp 0 m 1e5 GBW=0", "E1: GBW=0 must be positive and finite"),
        ("E1 out 0 opamp 0 m 1e5 ROUT=-5", "E1: ROUT=-5 must be positive and finite"),
    ],
)
def test_a_gbw_or_rout_that_cannot_be_is_refused_at_the_card(card, message):
    with pytest.raises(NetlistError) as raised:
        netc.parse(INVERTING.replace("E1 out 0 opamp 0 m 1e5 GBW=1meg", card))
    [d] = raised.value.diagnostics
    assert (d.span.line, d.span.column) == (5, 1) and d.message == message
