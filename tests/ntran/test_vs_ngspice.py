"""netc tran on non-linear decks under PULSE, SIN and PWL inputs against ngspice 39, to 2e-3 of full scale."""

from __future__ import annotations

import pytest

from tests.support import ngspice

from .decks import DECKS
from .harness import errors

pytestmark = [pytest.mark.ngspice, pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")]

#: each deck with the method it is run with (both methods for the cheaper ones)
CASES = [
    ("half_wave_rectifier", "trap"),
    ("half_wave_rectifier", "gear"),
    ("bridge_rectifier", "trap"),
    ("diode_clipper", "gear"),
    ("ce_amplifier", "trap"),
    ("cmos_inverter_chain", "gear"),
    ("bsource_saturating_integrator", "trap"),
    ("bsource_saturating_integrator", "gear"),
]


@pytest.mark.parametrize("name, method", CASES)
def test_agrees_with_ngspice(name, method):
    text, signals = DECKS[name]
    found = errors(text, signals, method=method)
    assert max(found.values()) <= 2e-3, found
