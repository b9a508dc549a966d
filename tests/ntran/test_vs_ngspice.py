"""netc tran on non-linear decks under PULSE, SIN and PWL inputs against ngspice 39, to 2e-3 of full scale;
oscillators by their period (to 1e-3) and amplitude (to 2e-3 of the swing)."""

from __future__ import annotations

import numpy as np
import pytest

import netc
from netc.netlist.circuit import Transient
from tests.support import ngspice

from .decks import DECKS, OSCILLATORS
from .harness import TIGHT, errors, period

pytestmark = [pytest.mark.ngspice, pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")]

#: each deck with the method it is run with (both methods for the cheaper ones)
CASES = [
    ("half_wave_rectifier", "trap"),
    ("half_wave_rectifier", "gear"),
    ("bridge_rectifier", "trap"),
    ("diode_clipper", "gear"),
    ("ce_amplifier", "trap"),
    ("cmos_inverter_chain", "gear"),
    ("cmos_inverter_chain_ten", "trap"),
    ("diode_rc_ladder_hundred", "trap"),  # issue 18's benchmark, sparse (202 unknowns)
    ("bsource_saturating_integrator", "trap"),
    ("bsource_saturating_integrator", "gear"),
    ("diode_discharge_uic", "trap"),
    ("pmos_stage_uic", "gear"),
    ("current_source_into_inductor_uic", "trap"),
    ("capacitor_ic_across_source_uic", "gear"),
]


@pytest.mark.parametrize("name, method", CASES)
def test_agrees_with_ngspice(name, method):
    text, signals = DECKS[name]
    found = errors(text, signals, method=method)
    assert max(found.values()) <= 2e-3, found


@pytest.mark.parametrize("name", sorted(OSCILLATORS))
def test_oscillator_period_and_amplitude_agree_with_ngspice(name):
    """The period to 1e-3 and each signal's extremes to 2e-3 of its swing, once the oscillation has settled."""
    text, signal, level, settled, swinging = OSCILLATORS[name]
    circuit = netc.parse(f"{text}{TIGHT} method=trap\n")
    card = circuit.analysis(Transient)
    time, ours = netc.transient(circuit, outputs=swinging)
    grid, theirs = ngspice.run_tran(text, swinging, card.tstep, card.tstop, reltol=1e-6, method="trap",
                                    tmax=card.tstep / 100, uic=card.uic)  # fmt: skip
    late = time > settled
    assert period(time[late], ours[signal][late], level=level) == pytest.approx(
        period(grid[late], theirs[signal][late], level=level), rel=1e-3
    )
    for s in swinging:
        swing = np.ptp(theirs[s][late])
        for extreme in (np.max, np.min):
            assert abs(extreme(ours[s][late]) - extreme(theirs[s][late])) <= 2e-3 * swing, (s, extreme.__name__)
