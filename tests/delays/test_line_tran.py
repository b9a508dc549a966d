"""The lossless line in ``tran``: the method of characteristics against a tight ngspice 39 run and the lattice diagram.

ngspice runs gear with tmax = tstep / 100 (`tests.support.ngspice.run_tran`);
netc is asked for 2e-3 of full scale. Between resistors the response is
piecewise constant between the delayed corners, and netc, landing on each
of them, is exact there: the bounce diagram checks it to 1e-12.
"""

import numpy as np
import pytest

import netc
from tests.support import ngspice

PULSE = "PULSE(0 1 0.2n 0.1n 0.1n 2n 20n)"
CASES = {
    "matched": (f"V1 in 0 {PULSE}\nR1 in a 50\nT1 a 0 b 0 Z0=50 TD=1n\nR2 b 0 50\n", 0.01e-9, 8e-9),
    "mismatched": (f"V1 in 0 {PULSE}\nR1 in a 20\nT1 a 0 b 0 Z0=50 TD=1n\nR2 b 0 200\n", 0.01e-9, 10e-9),
    "open end": (f"V1 in 0 {PULSE}\nR1 in a 10\nT1 a 0 b 0 Z0=50 TD=0.8n\nR2 b 0 1e9\n", 0.01e-9, 10e-9),
    "capacitive load": (
        f"V1 in 0 {PULSE}\nR1 in a 50\nT1 a 0 b 0 Z0=50 TD=1n\nR2 b 0 1k\nC2 b 0 10p\n",
        0.01e-9,
        10e-9,
    ),  # fmt: skip
    "F/NL and a floating port": (
        f"V1 in 0 {PULSE}\nR1 in a 30\nT1 a c b d Z0=75 F=200meg NL=0.3\nRc c 0 2\nR2 b d 150\nRd d 0 4\n",
        0.01e-9,
        8e-9,
    ),  # fmt: skip
    "two lines": (
        f"V1 in 0 {PULSE}\nR1 in a 25\nT1 a 0 b 0 Z0=50 TD=1n\nT2 b 0 c 0 Z0=100 TD=0.37n\nR2 c 0 300\nL1 b 0 1u\n",
        0.01e-9,
        10e-9,
    ),  # fmt: skip
    "series inductor, sine": (
        "V1 in 0 SIN(0 1 300meg)\nR1 in a 50\nT1 a 0 b 0 Z0=50 TD=1.1n\nL1 b c 20n\nR2 c 0 10\n",
        0.01e-9,
        12e-9,
    ),  # fmt: skip
}


@pytest.mark.ngspice
@pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
@pytest.mark.parametrize("name", CASES)
def test_tran_matches_a_tight_ngspice_run(name):
    deck, tstep, tstop = CASES[name]
    deck = "t\n" + deck
    signals = [s for s in ("v(a)", "v(b)", "v(c)") if f" {s[2]} " in deck.replace("\n", " ")]
    _, expected = ngspice.run_tran(deck, signals, tstep, tstop)
    _, found = netc.transient(netc.parse(deck), tstep=tstep, tstop=tstop, outputs=signals)
    scale = max(np.abs(expected[s]).max() for s in signals)
    for signal in signals:
        assert np.abs(found[signal] - expected[signal]).max() <= 2e-3 * scale, signal


def test_a_mismatched_line_bounces_as_the_lattice_diagram_says():
    """A 1 V step behind R1 into Z0, load RL: v(b) steps at TD, 3 TD, ... by a (1 + GL) (GS GL)^k."""
    r1, z0, rl, td = 20.0, 50.0, 200.0, 1e-9
    deck = f"t\nV1 in 0 PWL(0 0 1p 1)\nR1 in a {r1:g}\nT1 a 0 b 0 Z0={z0:g} TD={td:g}\nR2 b 0 {rl:g}\n"
    t, y = netc.transient(netc.parse(deck), tstep=0.1e-9, tstop=8.05e-9, outputs=["v(b)"])
    gs, gl, a = (r1 - z0) / (r1 + z0), (rl - z0) / (rl + z0), z0 / (r1 + z0)
    arrivals = np.floor((t - 1e-12 - td) / (2 * td)).astype(int)  # 1 ps of ramp at the start
    expected = np.array([a * (1 + gl) * sum((gs * gl) ** j for j in range(k + 1)) if k >= 0 else 0.0
                         for k in arrivals])  # fmt: skip
    away = np.abs((t - td) / (2 * td) - np.round((t - td) / (2 * td))) > 0.05  # off the 1 ps ramps
    np.testing.assert_allclose(y["v(b)"][away], expected[away], rtol=1e-12, atol=1e-12)


def test_the_line_starts_from_its_operating_point():
    deck = "t\nV1 in 0 DC 2\nR1 in a 50\nT1 a 0 b 0 Z0=50 TD=1n\nR2 b 0 150\n.ic v(b)=0\n"
    _, y = netc.transient(netc.parse(deck.replace(".ic v(b)=0\n", "")), tstep=0.1e-9, tstop=3e-9, outputs=["v(b)"])
    np.testing.assert_allclose(y["v(b)"], 2 * 150 / 200, rtol=1e-12)  # DC: the line is a wire


def test_uic_starts_from_the_lines_initial_conditions():
    """An open line charged to 1 V (IC=1,0,1,0), discharged at t = 0 into Z0: v(a) = 0.5 for 2 TD, then 0."""
    deck = "t\nR1 a 0 50\nT1 a 0 b 0 Z0=50 TD=1n IC=1,0,1,0\nR2 b 0 1e12\n"
    t, y = netc.transient(netc.parse(deck), tstep=0.1e-9, tstop=4e-9, uic=True, outputs=["v(a)"])
    inside, after = (t > 0.05e-9) & (t < 1.95e-9), t > 2.05e-9
    np.testing.assert_allclose(y["v(a)"][inside], 0.5, rtol=1e-9)
    np.testing.assert_allclose(y["v(a)"][after], 0.0, atol=1e-9)


def test_no_step_is_longer_than_the_delay():
    deck = "t\nV1 in 0 PWL(0 0 1p 1)\nR1 in a 50\nT1 a 0 b 0 Z0=50 TD=0.3n\nR2 b 0 50\n"
    t, y = netc.transient(netc.parse(deck), tstep=1e-9, tstop=5e-9, outputs=["v(b)"])  # tstep > TD
    np.testing.assert_allclose(y["v(b)"][1:], 0.5, rtol=1e-12)  # arrived at 0.3 ns, before the first output


def test_a_delay_too_short_for_the_run_is_refused_not_stepped_forever():
    deck = "t\nV1 in 0 PWL(0 0 1p 1)\nR1 in a 50\nT1 a 0 b 0 Z0=50 TD=1f\nR2 b 0 50\n"
    with pytest.raises(netc.CircuitError, match="bounds the step"):
        netc.transient(netc.parse(deck), tstep=1e-3, tstop=1.0, outputs=["v(b)"])


def test_uic_starts_a_capacitor_from_its_ic():
    """C charged to 1 V discharging into a matched line: v = e^{-t/(Z0 C)} until the far end's echo (none: matched)."""
    deck = "t\nC1 a 0 10p IC=1\nT1 a 0 b 0 Z0=50 TD=1n\nR2 b 0 50\n"
    t, y = netc.transient(netc.parse(deck), tstep=0.01e-9, tstop=2e-9, uic=True, outputs=["v(a)"])
    np.testing.assert_allclose(y["v(a)"], np.exp(-t / (50 * 10e-12)), atol=2e-3)
