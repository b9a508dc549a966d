"""Reduced models against ngspice's AC analysis of the full circuit: the error netc states is the error there is."""

from __future__ import annotations

import numpy as np
import pytest

import netc
from netc.compiler.mor.reference import full_response
from netc.compiler.mor.response import frequency_response
from netc.compiler.mor.system import mna_system
from tests.mor.netlists import rc_mesh, rlc_line
from tests.support import ngspice

pytestmark = [
    pytest.mark.ngspice,
    pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed"),
]

#: ngspice's own AC accuracy here, relative to the peak
NGSPICE = 1e-7


@pytest.mark.parametrize(
    ("text", "order"),
    [
        (rc_mesh(30, 30), 12),
        (rc_mesh(30, 30), 30),
        (rlc_line(60), 40),
    ],
)
def test_the_stated_error_bounds_the_difference_from_ngspice_on_the_grid(text, order):
    reduction = netc.reduce(netc.parse(text), order=order)
    output = reduction.model.outputs[0]
    freqs = reduction.grid.freq[reduction.grid.freq > 0][::6]  # ngspice's ac starts above DC
    _, responses = ngspice.run_ac(text, [output], freqs)
    full = responses[output]
    A, B, C, D = reduction.model.dense()
    reduced = frequency_response(A, B, C, D, 2j * np.pi * freqs)[:, 0, 0]
    peak = reduction.accuracy.pairs[0].peak
    assert np.abs(reduced - full).max() <= (reduction.error + NGSPICE) * peak
    # and the reference netc measured against is ngspice's answer there
    circuit = netc.parse(text)
    system = mna_system(circuit, netc.descriptor(circuit))
    reference = full_response(system, 2 * np.pi * freqs).H[:, 0, 0]
    assert np.abs(reference - full).max() <= NGSPICE * peak
