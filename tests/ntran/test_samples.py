"""The non-linear samples' transients (samples/nonlinear/) against ngspice 39 at tight tolerances.

The waveforms to 2e-3 of full scale; the ring oscillator by its period
(to 1e-3) and amplitude (to 2e-3 of the supply), measured on both runs.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import netc
from tests.support import ngspice

from .harness import TIGHT, errors, period

pytestmark = [pytest.mark.ngspice, pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")]

SAMPLES = Path(__file__).resolve().parents[2] / "samples" / "nonlinear"


def _deck(name: str) -> str:
    return (SAMPLES / name).read_text().replace(".end\n", "")


@pytest.mark.parametrize(
    "name, signals, method",
    [
        ("rectifier_smoothing.cir", ["v(out)"], "trap"),
        ("bjt_amplifier_clipping.cir", ["v(c)", "v(out)"], "gear"),
        ("cmos_inverter.cir", ["v(out)"], "trap"),
    ],
)
def test_sample_agrees_with_ngspice(name, signals, method):
    found = errors(_deck(name), signals, method=method)
    assert max(found.values()) <= 2e-3, found


def test_ring_oscillator_period_and_amplitude():
    text = _deck("ring_oscillator.cir")
    time, ours = netc.transient(netc.parse(f"{text}{TIGHT}\n"), tstop=13e-9, outputs=["v(a)"])
    grid, theirs = ngspice.run_tran(text, ["v(a)"], 0.05e-9, 13e-9, reltol=1e-6, method="trap", tmax=0.5e-12)
    late = time > 4e-9  # past the start from the held node
    ours_period = period(time[late], ours["v(a)"][late], level=1.65)
    their_period = period(grid[late], theirs["v(a)"][late], level=1.65)
    assert ours_period == pytest.approx(their_period, rel=1e-3)
    for extreme in (np.max, np.min):
        assert abs(extreme(ours["v(a)"][late]) - extreme(theirs["v(a)"][late])) <= 2e-3 * 3.3
