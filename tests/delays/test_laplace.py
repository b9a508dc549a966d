"""LAPLACE controlled sources against ngspice 39's XSPICE ``s_xfer`` and against closed forms.

ngspice rejects every LAPLACE spelling, so its reference is the same H(s) as
an ``s_xfer`` code model (numerator and denominator coefficients in
descending powers of s) driving the output node, or a 1 V/V node that a G
source reads.
"""

import numpy as np
import pytest

import netc
from tests.support import ngspice

SOURCE = "V1 in 0 DC 0 AC 1 PULSE(0 1 0.1m 1u 1u 2m 20m)\n"
#: (LAPLACE expression, its numerator and denominator written out by hand, descending powers of s)
FUNCTIONS = {
    "low-pass": ("{1/(1+s*tau)}", [1.0], [1e-3, 1.0]),
    "second order": ("{w^2/(s^2 + s*w/q + w^2)}", [4e6], [1.0, 2e3 / 0.7, 4e6]),
    "lead-lag product": (
        "{(1+s/2k)*(s+300)/((1+s/500)*(s+6k))}",
        [1 / 2e3, 1 + 300 / 2e3, 300.0],
        [1 / 500, 1 + 6e3 / 500, 6e3],
    ),  # fmt: skip
    "sum of poles": ("{1k/(s+1k) - 0.5*2k/(s+2k)}", [1e6], [1.0, 3e3, 2e6]),  # 1k ((s+2k) - (s+1k)) / ((s+1k)(s+2k))
    "power": ("{(1k/(s+1k))^3}", [1e9], [1.0, 3e3, 3e6, 1e9]),
}
PARAMS = ".param tau=1m w=2k q=0.7\n"


def s_xfer(num, den) -> str:
    coefficients = lambda c: " ".join(f"{x:.17g}" for x in c)  # noqa: E731
    return (f".model hx s_xfer(in_offset=0.0 gain=1.0 num_coeff=[{coefficients(num)}] "
            f"den_coeff=[{coefficients(den)}] int_ic=[{' '.join(['0'] * (len(den) - 1))}] denormalized_freq=1.0)\n")  # fmt: skip


def netc_deck(expression: str, letter: str) -> str:
    return f"t\n{PARAMS}{SOURCE}{letter}1 out 0 LAPLACE {{v(in)}} {expression}\nR1 out 0 1k\n"


def reference_deck(num, den, letter: str) -> str:
    body = "a1 in out hx\n" if letter == "E" else "a1 in x hx\nRx x 0 1\nG1 out 0 x 0 1\n"
    return f"t\n{SOURCE}{body}{s_xfer(num, den)}R1 out 0 1k\n"


@pytest.mark.parametrize("letter", ["E", "G"])
@pytest.mark.parametrize("name", FUNCTIONS)
@pytest.mark.ngspice
def test_ac_matches_s_xfer(name, letter):
    if not ngspice.available():
        pytest.skip("ngspice is not installed")
    expression, num, den = FUNCTIONS[name]
    freqs, expected = ngspice.run_ac(reference_deck(num, den, letter), ["v(out)"], ("dec", 5, 1.0, 1e5))
    _, found = netc.ac(netc.parse(netc_deck(expression, letter)), freqs, outputs=["v(out)"])
    scale = np.abs(expected["v(out)"]).max()
    np.testing.assert_allclose(found["v(out)"], expected["v(out)"], rtol=1e-9, atol=1e-9 * scale)


@pytest.mark.ngspice
@pytest.mark.parametrize("name", ["low-pass", "second order", "lead-lag product"])
def test_tran_matches_s_xfer(name):
    if not ngspice.available():
        pytest.skip("ngspice is not installed")
    expression, num, den = FUNCTIONS[name]
    _, expected = ngspice.run_tran(reference_deck(num, den, "E"), ["v(out)"], 20e-6, 6e-3)
    _, found = netc.transient(netc.parse(netc_deck(expression, "E")), tstep=20e-6, tstop=6e-3, outputs=["v(out)"])
    scale = np.abs(expected["v(out)"]).max()
    assert np.abs(found["v(out)"] - expected["v(out)"]).max() <= 2e-3 * scale


@pytest.mark.parametrize("name", FUNCTIONS)
def test_tf_is_the_written_out_function(name):
    expression, num, den = FUNCTIONS[name]
    (h,) = netc.transfer_functions(netc.parse(netc_deck(expression, "E")), outputs=["v(out)"])
    s = 2j * np.pi * np.array([3.0, 170.0, 2.2e3, 4e4])
    np.testing.assert_allclose(h(s), np.polyval(num, s) / np.polyval(den, s), rtol=1e-9)


def test_the_states_are_the_sources_own():
    model = netc.compile(netc.parse(netc_deck(FUNCTIONS["second order"][0], "E")), outputs=["v(out)"])
    assert model.states == ("v_E1.x1", "v_E1.x2")
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(model.A)),
                               np.sort_complex(np.roots([1.0, 2e3 / 0.7, 4e6])), rtol=1e-12)  # fmt: skip


def test_a_differential_input_and_a_gain_without_s():
    deck = "t\nV1 a 0 AC 3\nV2 b 0 AC 1\nE1 out 0 LAPLACE {v(a, b)} = {5}\nR1 out 0 1\n"
    _, y = netc.ac(netc.parse(deck), [1.0, 1e3], outputs=["v(out)"])
    np.testing.assert_allclose(y["v(out)"], 10.0, rtol=1e-14)


def test_a_delay_factor_is_exact_in_ac_and_a_pure_delay_in_tf():
    deck = "t\nV1 in 0 AC 1\nE1 out 0 LAPLACE {v(in)} {exp(-s*20u)/(1+s*1m)}\nR1 out 0 1k\n"
    freqs = np.array([10.0, 300.0, 7e3])
    _, y = netc.ac(netc.parse(deck), freqs, outputs=["v(out)"])
    s = 2j * np.pi * freqs
    np.testing.assert_allclose(y["v(out)"], np.exp(-s * 20e-6) / (1 + s * 1e-3), rtol=1e-9)
    (h,) = netc.transfer_functions(netc.parse(deck), outputs=["v(out)"])
    assert h.delay == pytest.approx(20e-6, rel=1e-12)
    np.testing.assert_allclose(h.poles, [-1e3], rtol=1e-12)


def test_a_delayed_step_in_tran():
    """y = 1 - e^{-(t - t0 - T)/tau} after the step at t0 has arrived, 0 before."""
    deck = "t\nV1 in 0 PWL(0 0 0.1m 0 0.1000001m 1)\nE1 out 0 LAPLACE {v(in)} {exp(-s*0.3m)/(1+s*1m)}\nR1 out 0 1k\n"
    t, y = netc.transient(netc.parse(deck), tstep=10e-6, tstop=3e-3, outputs=["v(out)"])
    expected = np.where(t > 0.4e-3, 1 - np.exp(-(t - 0.4e-3) / 1e-3), 0.0)
    assert np.abs(y["v(out)"] - expected).max() < 2e-3


@pytest.mark.parametrize(
    "card, message",
    [
        ("E1 out 0 LAPLACE {v(in)} {s/(1+s)*s}", "E1: LAPLACE: H(s) is improper: its numerator has degree 2"),
        ("E1 out 0 LAPLACE {v(in)} {1/(1+s*undefined)}", "E1: LAPLACE: 'undefined' is not a parameter"),
        ("E1 out 0 LAPLACE {v(in)} {sqrt(s)}", "E1: LAPLACE: sqrt() is not a rational function of s"),
        ("E1 out 0 LAPLACE {v(in)} {1/(1+s)^0.5}", "E1: LAPLACE: a power must have a whole-number exponent"),
        ("E1 out 0 LAPLACE {v(in)} {exp(-s*1m) + 1/(1+s)}", "E1: LAPLACE: a delay exp(-s*T) must multiply"),
        ("E1 out 0 LAPLACE {i(V1)} {1/(1+s)}", "E1: LAPLACE reads one voltage"),
        ("E1 out 0 LAPLACE {v(in)} {1/(s-s)}", "E1: LAPLACE: division by zero"),
    ],
)
def test_bad_laplace_cards_are_positioned_errors(card, message):
    with pytest.raises(netc.NetlistError) as caught:
        netc.parse(f"t\nV1 in 0 AC 1\n{card}\nR1 out 0 1k\n")
    [diagnostic] = caught.value.diagnostics
    assert diagnostic.span.line == 3 and diagnostic.message.startswith(message), diagnostic.message
