"""The lossless line ``T`` at DC and in AC against ngspice 39's ``tra``, and against the closed forms.

AC is exact in both (e^{-j w TD} stamped per frequency), so they agree to
rounding; 1e-9 relative is asked. The lines: matched (Z0 at both ends),
open, shorted, mismatched at both ends, the F/NL form, and one whose
ports float above ground behind resistors.
"""

import numpy as np
import pytest

import netc
from tests.support import ngspice

pytestmark = [
    pytest.mark.ngspice,
    pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed"),
]

LINES = {
    "matched": "V1 in 0 DC 1 AC 1\nR1 in a 50\nT1 a 0 b 0 Z0=50 TD=1n\nR2 b 0 50\n",
    "open": "V1 in 0 DC 1 AC 1\nR1 in a 20\nT1 a 0 b 0 Z0=50 TD=1n\nR2 b 0 1e12\n",
    "shorted": "V1 in 0 DC 1 AC 1\nR1 in a 20\nT1 a 0 b 0 Z0=75 TD=2.5n\nV2 b 0 0\n",
    "mismatched": "V1 in 0 DC 1 AC 1\nR1 in a 10\nT1 a 0 b 0 Z0=50 TD=1.3n\nR2 b 0 200\nC2 b 0 5p\n",
    "F/NL": "V1 in 0 DC 2 AC 1 30\nR1 in a 30\nT1 a 0 b 0 Z0=60 F=100meg NL=0.35\nR2 b 0 120\n",
    "quarter wave": "I1 0 a DC 1m AC 1m\nR1 a 0 1k\nT1 a 0 b 0 Z0=50 F=250meg\nR2 b 0 10\n",
    "floating ports": "V1 in 0 DC 1 AC 1\nR1 in a 50\nT1 a c b d Z0=50 TD=0.7n\nRc c 0 5\nR2 b d 80\nRd d 0 3\n",
    "two lines": "V1 in 0 DC 1 AC 1\nR1 in a 25\nT1 a 0 b 0 Z0=50 TD=1n\nT2 b 0 c 0 Z0=100 TD=0.4n\nR2 c 0 70\n",
}
SIGNALS = {
    name: [s for s in ("v(a)", "v(b)", "v(c)", "v(d)") if f" {s[2]} " in f" {deck} ".replace("\n", " ")]
    for name, deck in LINES.items()
}


@pytest.mark.parametrize("name", LINES)
def test_ac_matches_ngspice(name):
    deck = "t\n" + LINES[name]
    freqs, expected = ngspice.run_ac(deck, SIGNALS[name], ("dec", 7, 1e6, 3e9))
    _, found = netc.ac(netc.parse(deck), freqs, outputs=SIGNALS[name])
    scale = max(np.abs(expected[signal]).max() for signal in SIGNALS[name])  # v(b) of a short is 0
    for signal in SIGNALS[name]:
        np.testing.assert_allclose(found[signal], expected[signal], rtol=1e-9, atol=1e-9 * scale, err_msg=signal)


@pytest.mark.parametrize("name", LINES)
def test_the_operating_point_matches_ngspice(name):
    deck = "t\n" + LINES[name]
    expected = ngspice.run_op(deck, SIGNALS[name])
    found = netc.operating_point(netc.parse(deck))
    for signal in SIGNALS[name]:
        assert found[signal] == pytest.approx(expected[signal], rel=1e-9, abs=1e-9), (
            signal
        )  # of the 1 V full scale (ngspice: gmin residues)


def test_a_matched_line_delays_by_td_and_halves():
    freqs = np.array([1e6, 1.7e8, 2.2e9])
    _, found = netc.ac(netc.parse("t\n" + LINES["matched"]), freqs, outputs=["v(a)", "v(b)"])
    np.testing.assert_allclose(found["v(a)"], 0.5, rtol=1e-12)  # the line's input is Z0
    np.testing.assert_allclose(found["v(b)"], 0.5 * np.exp(-2j * np.pi * freqs * 1e-9), rtol=1e-12)


def test_a_mismatched_line_is_the_telegraphers_two_port():
    """Z_in = Z0 (ZL + j Z0 tan(b l)) / (Z0 + j ZL tan(b l)) with b l = w TD: v(a) = Z_in / (R1 + Z_in)."""
    freqs = np.array([3e7, 2.1e8, 9e8])
    z0, td, r1, zl = 50.0, 1.3e-9, 10.0, 200.0
    deck = f"t\nV1 in 0 AC 1\nR1 in a {r1:g}\nT1 a 0 b 0 Z0={z0:g} TD={td:g}\nR2 b 0 {zl:g}\n"
    _, found = netc.ac(netc.parse(deck), freqs, outputs=["v(a)", "v(b)"])
    t = np.tan(2 * np.pi * freqs * td)
    z_in = z0 * (zl + 1j * z0 * t) / (z0 + 1j * zl * t)
    va = z_in / (r1 + z_in)
    np.testing.assert_allclose(found["v(a)"], va, rtol=1e-12)
    # v(b) = v(a) / (cos(b l) + j (Z0 / ZL) sin(b l)), the ABCD matrix of the line
    bl = 2 * np.pi * freqs * td
    np.testing.assert_allclose(found["v(b)"], va / (np.cos(bl) + 1j * z0 / zl * np.sin(bl)), rtol=1e-12)
