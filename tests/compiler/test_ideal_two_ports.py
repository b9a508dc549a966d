"""netc's ideal two-ports: ``Ename p+ p- transformer s+ s- N`` and ``Gname 1+ 1- gyrator 2+ 2- R``.

Each circuit's transfer function is written in closed form beside the
assertion (1e-9), and compared with ngspice 39 running the textbook
equivalent built by hand (E and F for the transformer, two G for the gyrator).
"""

from __future__ import annotations

import numpy as np
import pytest

import netc
from netc.netlist.diagnostics import NetlistError
from tests.support import ngspice

needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")

#: 2:1 step-down into a capacitor: seen from the secondary, V1/2 behind R1/4 = 250 ohm,
#: so v(s)/V1 = 0.5 / (1 + s 250 1u) = 2000/(s + 4000), and v(p) = 2 v(s)
TRANSFORMER = """ideal transformer 2:1 into a capacitor
V1 in 0 AC 1
R1 in p 1k
E1 p 0 transformer s 0 2
C1 s 0 1u
.end
"""
#: a gyrator of 1k loaded by 1 nF is the inductance R^2 C = 1 mH at port 1: behind 1k,
#: v(a)/V1 = s L / (R1 + s L) = s / (s + 1e6)
GYRATOR = """gyrator simulating an inductor
V1 in 0 AC 1
R1 in a 1k
G1 a 0 gyrator b 0 1k
C1 b 0 1n
.end
"""


def _tf(text, output):
    (h,) = netc.transfer_functions(netc.parse(text), outputs=[output])
    return h


def test_a_transformer_into_a_capacitor_compiles_to_the_reflected_rc():
    model = netc.compile(netc.parse(TRANSFORMER), outputs=["v(s)", "v(p)", "i(E1)"])
    assert model.states == ("v_C1",)
    np.testing.assert_allclose(model.A, [[-4000.0]], rtol=1e-12)
    h_s, h_p, h_i = netc.transfer_functions(model)
    np.testing.assert_allclose(h_s.num, [2000.0], rtol=1e-9)
    np.testing.assert_allclose(h_s.den, [1.0, 4000.0], rtol=1e-9)
    np.testing.assert_allclose(h_p.num, [4000.0], rtol=1e-9)
    # i_p = i(E1) = (V1 - v(p))/R1 = 1e-3 s/(s + 4000): the primary draws the capacitor's current / 2
    np.testing.assert_allclose(h_i.num, [1e-3, 0.0], rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(h_i.den, [1.0, 4000.0], rtol=1e-9)


def test_the_secondary_current_is_minus_n_times_the_primary_current():
    # a resistor on the secondary: i(R2) = v(s)/R2 flows s -> 0, that is -i_s; i_s = -N i_p
    text = TRANSFORMER.replace("C1 s 0 1u", "R2 s 0 100")
    h_r2 = _tf(text, "i(R2)")
    h_e = _tf(text, "i(E1)")
    assert h_r2.dc_gain == pytest.approx(2 * h_e.dc_gain, rel=1e-12)
    # R2 seen at the primary: N^2 R2 = 400 ohm, so i_p = 1/1400
    assert h_e.dc_gain == pytest.approx(1 / 1400, rel=1e-12)


def test_a_gyrator_loaded_by_a_capacitor_is_an_inductor():
    h = _tf(GYRATOR, "v(a)")
    np.testing.assert_allclose(h.num, [1.0, 0.0], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(h.den, [1.0, 1e6], rtol=1e-9)


def test_the_gyrator_turns_port_1_current_into_port_2_voltage_with_the_documented_sign():
    # port 2 into 2k: Zin = R^2/RL = 500, v(a) = 1/3, i1 = (1 - 1/3)/1k; v2 = R i1 = +2/3 (v1 = -R i2 alike)
    text = GYRATOR.replace("C1 b 0 1n", "RL b 0 2k")
    assert _tf(text, "v(a)").dc_gain == pytest.approx(1 / 3, rel=1e-12)
    assert _tf(text, "v(b)").dc_gain == pytest.approx(2 / 3, rel=1e-12)


@needs_ngspice
@pytest.mark.parametrize(
    ("text", "by_hand", "signal"),
    [  # a resistor beside each capacitor gives ngspice's operating point a DC path
        (TRANSFORMER.replace("C1 s 0 1u", "C1 s 0 1u\nR2 s 0 1k"), "E1 p 0 s 0 2\nF1 0 s E1 2", "v(s)"),
        (GYRATOR.replace("C1 b 0 1n", "C1 b 0 1n\nR2 b 0 1meg"), "G1 a 0 b 0 1m\nG2 b 0 a 0 -1m", "v(a)"),
    ],
    ids=["transformer", "gyrator"],
)
def test_the_two_ports_match_ngspice_on_their_textbook_equivalent(text, by_hand, signal):
    builtin = next(line for line in text.splitlines()[1:] if "transformer" in line or "gyrator" in line)
    freqs, reference = ngspice.run_ac(text.replace(builtin, by_hand), [signal], ("dec", 10, 10.0, 1e7))
    _, ours = netc.ac(netc.parse(text), freqs, outputs=[signal])
    np.testing.assert_allclose(ours[signal], reference[signal], rtol=1e-6)


@pytest.mark.parametrize(
    ("card", "message"),
    [
        ("E1 p 0 transformer s 0 0", "E1: the turns ratio 0 must be finite and not zero"),
        ("E1 p 0 transformer s 0", "E1: expected a turns ratio after the two secondary nodes"),
    ],
)
def test_a_transformer_that_cannot_be_is_refused_at_the_card(card, message):
    with pytest.raises(NetlistError) as raised:
        netc.parse(TRANSFORMER.replace("E1 p 0 transformer s 0 2", card))
    assert raised.value.diagnostics[0].message == message
    assert raised.value.diagnostics[0].span.line == 4


def test_a_zero_gyrator_is_refused_at_the_card():
    with pytest.raises(NetlistError) as raised:
        netc.parse(GYRATOR.replace("G1 a 0 gyrator b 0 1k", "G1 a 0 gyrator b 0 0"))
    [d] = raised.value.diagnostics
    assert (d.span.line, d.message) == (4, "G1: the gyration resistance 0 must be finite and not zero")


def test_the_two_ports_reach_the_compiler_as_primitive_elements():
    from netc.netlist.kinds import KIND_NAMED

    for text in (TRANSFORMER, GYRATOR):
        elements = netc.parse(text).elements
        assert not any(KIND_NAMED[e.kind].expanded for e in elements)
    assert [(e.kind, e.name) for e in netc.parse(TRANSFORMER).elements][2:4] == [("vcvs", "E1"), ("cccs", "E1.F")]
