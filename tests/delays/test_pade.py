"""``pade=N`` / ``--pade N``: each line's delay as its Pade [N/N] approximant, in states, against closed forms.

The reference approximant is scipy's (``scipy.interpolate.pade`` from the
Taylor series of e^{-x}), not netc's own coefficients.
"""

from math import factorial

import numpy as np
import pytest
from scipy.interpolate import pade

import netc
from netc.netlist.pade import pade_coefficients
from tests.cli.running import run

TD = 1e-9
MATCHED = f"matched\nV1 in 0 AC 1\nR1 in a 50\nT1 a 0 b 0 Z0=50 TD={TD:g}\nR2 b 0 50\n"


def reference(order: int, x):
    """e^{-x}'s Pade [N/N] approximant, from its Taylor coefficients."""
    p, q = pade([(-1) ** k / factorial(k) for k in range(2 * order + 1)], order)
    return p(x) / q(x)


@pytest.mark.parametrize("order", [1, 2, 3, 4, 6])  # past 6 scipy's own solve is ill-conditioned
def test_a_matched_line_is_half_the_pade_approximant(order):
    (h,) = netc.transfer_functions(netc.parse(MATCHED), outputs=["v(b)"], pade=order)
    s = 2j * np.pi * np.array([1e6, 1e8, 4e8, 2e9])
    np.testing.assert_allclose(h(s), 0.5 * reference(order, s * TD), rtol=1e-9)
    assert h.den.size - 1 == order  # the other direction's states carry nothing: cancelled


def test_the_states_are_named_after_the_line_and_the_port_they_deliver_to():
    model = netc.compile(netc.parse(MATCHED), outputs=["v(b)"], pade=2)
    assert set(model.states) <= {"v_T1.d1.1", "v_T1.d1.2", "v_T1.d2.1", "v_T1.d2.2"}
    assert {"v_T1.d2.1", "v_T1.d2.2"} <= set(model.states)


def test_the_approximant_is_all_pass_and_one_at_dc():
    roots = np.roots(pade_coefficients(5)[::-1])
    assert np.all(roots.real < 0)
    (h,) = netc.transfer_functions(netc.parse(MATCHED), outputs=["v(b)"], pade=5)
    w = 2 * np.pi * np.array([1e7, 3e8, 5e9])
    np.testing.assert_allclose(np.abs(h(1j * w)), 0.5, rtol=1e-10)
    assert h.dc_gain == pytest.approx(0.5, rel=1e-12)


def test_a_shorted_line_is_an_inductive_tan_at_low_frequency():
    """Z_in = j Z0 tan(w TD); order 8 holds it to 1e-8 at w TD up to 0.6."""
    ckt = netc.parse(f"short\nI1 0 a AC 1\nT1 a 0 b 0 Z0=75 TD={TD:g}\nV2 b 0 0\nR1 a 0 1e9\n")
    z = netc.impedance(ckt, "a", pade=8)
    w = np.array([0.05, 0.3, 0.6]) / TD
    z_line = 1j * 75 * np.tan(w * TD)
    np.testing.assert_allclose(z(1j * w), z_line * 1e9 / (z_line + 1e9), rtol=1e-8)


def test_a_mismatched_line_converges_to_the_exact_ac_response():
    deck = f"t\nV1 in 0 AC 1\nR1 in a 10\nT1 a 0 b 0 Z0=50 TD={TD:g}\nR2 b 0 200\n"
    freqs = np.array([1e7, 5e7, 1e8])
    _, exact = netc.ac(netc.parse(deck), freqs, outputs=["v(b)"])
    errors = []
    for order in (2, 4, 8):
        (h,) = netc.transfer_functions(netc.parse(deck), outputs=["v(b)"], pade=order)
        errors.append(np.abs(h(2j * np.pi * freqs) - exact["v(b)"]).max())
    assert errors[0] > errors[1] > errors[2] and errors[2] < 1e-10


def test_the_ode_of_a_padé_line():
    e = netc.ode(netc.parse(MATCHED), "V1", "v(b)", pade=1)  # (1 - x/2) / (1 + x/2) / 2: y' + 2/TD y = -x'/2 + x/TD
    np.testing.assert_allclose(e.q, [1.0, 2 / TD], rtol=1e-12)
    np.testing.assert_allclose(e.p, [-0.5, 1 / TD], rtol=1e-12)


def test_without_pade_a_model_is_refused_at_the_t_card(capsys):
    with pytest.raises(netc.CircuitError) as caught:
        netc.compile(netc.parse(MATCHED))
    [diagnostic] = caught.value.diagnostics
    assert diagnostic.span.line == 4 and "T1" in diagnostic.message and "--pade N" in diagnostic.hint


@pytest.mark.parametrize("command", ["compile", "tf", "ode"])
def test_the_commands_refuse_a_line_without_pade_and_take_it_with(capsys, tmp_path, command):
    """(A line mismatched at both ends: tf of a matched one is a pure delay, ``test_delayed_tf``.)"""
    deck = tmp_path / "line.cir"
    deck.write_text(MATCHED.replace("R2 b 0 50", "R2 b 0 200").replace("R1 in a 50", "R1 in a 10") + ".print ac v(b)\n")
    status, _, err = run(capsys, command, deck)
    assert status != 0 and f"{deck}:4:1: error: " in err and "--pade N" in err  # at the T card
    status, out, err = run(capsys, command, deck, "--pade", "3")
    assert status == 0, err


def test_impedance_takes_pade(capsys, tmp_path):
    deck = tmp_path / "line.cir"
    deck.write_text(MATCHED)
    status, out, _ = run(capsys, "impedance", deck, "a", "--pade", "2")
    assert status == 0 and "Z(0) = 25 ohm" in out  # R1 (V1 zeroed) in parallel with R2 through the line: 50 || 50


@pytest.mark.parametrize("order", [0, 13, 2.5])
def test_a_bad_order_is_an_argument_error(order):
    with pytest.raises(netc.ArgumentError, match="the Pade order must be an integer from 1 to 12"):
        netc.compile(netc.parse(MATCHED), pade=order)
