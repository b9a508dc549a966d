"""Node groups that only current-defined branches reach, but whose voltages VCCSs define.

A gyrator port fed only by a current source, a capacitor on the other port,
is the classic simulated inductor: Z(s) = v(a)/I1 = s C R^2. Node a meets
only I1 and the gyrator, yet its voltage is fixed: the gyrator's second VCCS
draws v(a)/R from node b, which the capacitor holds. The topology check
used to refuse it as "the voltage there is undefined".
"""

import numpy as np
import pytest

import netc

R, C = 1e3, 1e-6  # L = C R^2 = 1 H
SIMULATED_INDUCTOR = f"simulated inductor\nI1 0 a AC 1\nG1 a 0 gyrator b 0 {R:g}\nC1 b 0 {C:g}\n"


def test_a_gyrator_port_fed_only_by_a_current_source_is_an_inductance():
    ckt = netc.parse(SIMULATED_INDUCTOR)
    z = netc.impedance(ckt, "a")
    s = 2j * np.pi * np.array([1.0, 159.0, 1e4])
    np.testing.assert_allclose(z(s), s * C * R**2, rtol=1e-12)  # Z = s L, L = C R^2


def test_its_transfer_functions_are_the_closed_forms():
    ckt = netc.parse(SIMULATED_INDUCTOR)
    tfs = {tf.output: tf for tf in netc.transfer_functions(ckt, outputs=["v(a)", "v(b)"])}
    s = 2j * np.pi * np.array([3.0, 300.0])
    np.testing.assert_allclose(tfs["v(a)"](s), s * C * R**2, rtol=1e-12)
    np.testing.assert_allclose(tfs["v(b)"](s), R, rtol=1e-12)  # the port-2 voltage is R i1


def test_its_ac_response_is_the_inductor_s():
    freqs, responses = netc.ac(netc.parse(SIMULATED_INDUCTOR), "dec 2 10 1k", outputs=["v(a)"])
    np.testing.assert_allclose(responses["v(a)"], 2j * np.pi * freqs * C * R**2, rtol=1e-9)


def test_a_vccs_sensing_its_own_terminals_is_a_conductance():
    ckt = netc.parse("self-sensing G\nI1 0 a AC 1\nG1 a 0 a 0 2m\n")
    z = netc.impedance(ckt, "a")
    assert z(1j) == pytest.approx(500.0, rel=1e-12)


@pytest.mark.parametrize(
    "deck",
    [
        "I1 0 a 1\nG1 a 0 b 0 1m\nR1 b 0 1k\n",  # v(b) enters a's KCL, but nothing senses v(a)
        "I1 0 a 1\nG1 b 0 a 0 1m\nR1 b 0 1k\n",  # v(a) is sensed, but a's KCL holds only I1
    ],
)
def test_a_level_no_vccs_pins_stays_an_error(deck):
    with pytest.raises(netc.NetlistError, match="the voltage there is undefined"):
        netc.parse("t\n" + deck)
