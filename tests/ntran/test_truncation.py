"""The compiled truncation test against ngspice's CKTterr written state by state in plain Python, bit for bit."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from netc.solvers.ntran.formulas import truncation_step

RELTOL, ABSTOL, CHGTOL, TRTOL = 1e-3, 1e-12, 1e-14, 7.0


def cktterr(charges, currents, steps, *, factor: float) -> float:
    """ngspice's CKTterr over every state, one at a time: the divided differences of each state's charges
    (cktterr.c's ``diff`` and ``deltmp``), its tolerance, the step it allows (the root at order 2), the least."""
    order = len(steps) - 1
    least = math.inf
    for s in range(charges[0].shape[0]):
        diff = [float(q[s]) for q in charges]
        spans = list(steps)
        j = order
        while True:
            for i in range(j + 1):
                diff[i] = (diff[i] - diff[i + 1]) / spans[i]
            j -= 1
            if j < 0:
                break
            for i in range(j + 1):
                spans[i] = spans[i + 1] + steps[i]
        now, last = float(currents[0][s]), float(currents[1][s])
        by_current = ABSTOL + RELTOL * max(abs(now), abs(last))
        by_charge = RELTOL * max(max(abs(charges[0][s]), abs(charges[1][s])), CHGTOL) / steps[0]
        error = factor * abs(diff[0])
        if math.isnan(error) or math.isnan(now) or math.isnan(last):
            return math.nan
        limit = TRTOL * max(by_current, by_charge) / (error if error > ABSTOL else ABSTOL)
        least = min(least, math.sqrt(limit) if order == 2 else limit)
    return least


@given(seed=st.integers(0, 2**32 - 1), count=st.integers(1, 60), order=st.sampled_from([1, 2]),
       method=st.sampled_from(["trap", "gear"]))  # fmt: skip
def test_the_truncation_step_is_cktterrs_state_by_state_to_the_last_bit(seed, count, order, method):
    # charges of many sizes (a few states without any, as a MOSFET's junctions without area), steps over decades
    rng = np.random.default_rng(seed)
    scale = 10.0 ** rng.integers(-18, -9, size=count)
    charges = rng.standard_normal((order + 2, count)) * scale
    charges[:, rng.random(count) < 0.3] = 0.0
    currents = rng.standard_normal((2, count)) * scale * 1e9
    steps = tuple(float(h) for h in 10.0 ** rng.uniform(-12, -8, size=order + 1))
    factor = {"trap": (0.5, 1 / 12), "gear": (0.5, 2 / 9)}[method][order - 1]
    found = truncation_step(list(charges), (currents[0], currents[1]), steps, method=method, order=order,
                            reltol=RELTOL, abstol=ABSTOL, chgtol=CHGTOL, trtol=TRTOL)  # fmt: skip
    assert found == cktterr(charges, currents, steps, factor=factor)


def test_a_nan_charge_or_current_gives_a_nan_step():
    charges = [np.array([1e-15, 2e-15]), np.array([0.9e-15, 2e-15]), np.array([0.8e-15, 2e-15])]
    currents = (np.array([1e-6, 0.0]), np.array([1e-6, 0.0]))
    steps = (1e-10, 1e-10)
    arguments = {"method": "trap", "order": 1, "reltol": RELTOL, "abstol": ABSTOL, "chgtol": CHGTOL, "trtol": TRTOL}
    assert math.isfinite(truncation_step(charges, currents, steps, **arguments))
    charges[0][1] = np.nan
    assert math.isnan(truncation_step(charges, currents, steps, **arguments))
    charges[0][1] = 2e-15
    currents[1][1] = np.nan
    assert math.isnan(truncation_step(charges, currents, steps, **arguments))
