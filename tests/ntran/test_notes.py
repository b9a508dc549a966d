"""The notes' non-linear examples (samples/nonlinear/) against scipy's DOP853 integration of their ODEs.

Lotka-Volterra (Example 1.2) and the pendulum with friction (Example 1.7)
are circuits of unit capacitors charged by behavioural currents, so each
node voltage is a state of the ODE. netc's trajectories, at tight
tolerances, must follow DOP853's (rtol 1e-10) to 1e-4 of full scale, and
the small oscillations around Lotka-Volterra's centre must have the
linearization's period 2 pi / sqrt(a c).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import netc

from .harness import period

SAMPLES = Path(__file__).resolve().parents[2] / "samples" / "nonlinear"
#: tight enough for 1e-4: the second-order formulas' global error goes as reltol^(2/3) (1.5e-3 at 1e-7)
TIGHT = ".options reltol=1e-9 abstol=1e-12 vntol=1e-12 method={method}\n"


def _run(name: str, *, method: str = "trap", ic: dict | None = None, tran: str | None = None):
    text = (SAMPLES / name).read_text().replace(".end\n", "")
    if ic is not None:
        text += ".ic " + " ".join(f"v({node})={value!r}" for node, value in ic.items()) + "\n"
    if tran is not None:
        text += tran + "\n"
    return netc.transient(netc.parse(text + TIGHT.format(method=method)))


def _lotka_volterra(t, v, a=1.0, b=1.0, c=1.0, d=1.0):
    return [-a * v[0] + b * v[0] * v[1], c * v[1] - d * v[0] * v[1]]


def _pendulum(t, v, g=9.81, length=1.0, b=1.0):
    return [v[1], -(g / length) * np.sin(v[0]) - (b / length) * v[1]]


def _full_scale(y: np.ndarray) -> float:
    """A signal's full scale: its largest magnitude."""
    return float(np.max(np.abs(y)))


def _reference(f, start, time):
    found = solve_ivp(f, (0.0, time[-1]), start, method="DOP853", rtol=1e-10, atol=1e-12, t_eval=time)
    assert found.success
    return found.y


@pytest.mark.parametrize("start, bound", [((0.1, 1.0), 1e-4), ((0.9, 1.1), 1e-4), ((0.1, 0.1), 1e-3)])
def test_lotka_volterra_follows_dop853(start, bound):
    """The orbit from (0.1, 0.1) is spiky (prey from 0.1 to 5.5 within a unit of time): its phase error
    reaches 5.7e-4 of full scale at reltol 1e-9, so it is held to 1e-3."""
    time, y = _run("lotka_volterra_orbits.cir", ic={"pred": start[0], "prey": start[1]})
    reference = _reference(_lotka_volterra, list(start), time)
    for k, signal in enumerate(("v(pred)", "v(prey)")):
        assert np.max(np.abs(y[signal] - reference[k])) <= bound * _full_scale(reference[k]), signal


@pytest.mark.parametrize("method", ["trap", "gear"])
def test_pendulum_follows_dop853(method):
    time, y = _run("pendulum_friction_swing.cir", method=method, tran=".tran 0.01 5 uic")
    reference = _reference(_pendulum, [np.pi / 3, 0.0], time)
    for k, signal in enumerate(("v(theta)", "v(omega)")):
        assert np.max(np.abs(y[signal] - reference[k])) <= 1e-4 * _full_scale(reference[k]), signal


def test_pendulum_falls_away_from_the_top():
    """(pi, 0) is a saddle: from 1e-3 beside it the angle leaves, growing as exp(2.6706 t) at first."""
    time, y = _run("pendulum_friction_swing.cir", ic={"theta": np.pi - 1e-3, "omega": 0.0}, tran=".tran 0.01 1.5 uic")
    reference = _reference(_pendulum, [np.pi - 1e-3, 0.0], time)
    assert np.max(np.abs(y["v(theta)"] - reference[0])) <= 1e-4 * np.ptp(reference[0])
    assert np.pi - y["v(theta)"][-1] > 1e-2  # it fell back towards the stable equilibrium


def test_lotka_volterra_small_oscillations_have_the_linearized_period():
    """Near the centre (1, 1) the period is 2 pi / sqrt(a c) = 2 pi, to the square of the amplitude (1e-2)."""
    time, y = _run("lotka_volterra_orbits.cir", ic={"pred": 1.01, "prey": 1.0}, tran=".tran 0.01 40 uic")
    assert period(time, y["v(pred)"], level=1.0) == pytest.approx(2 * np.pi, rel=1e-3)


def test_lotka_volterra_large_orbit_is_slower():
    """From (0.1, 1) the notes read a period of about 8 (DOP853: the same to 1e-3)."""
    time, y = _run("lotka_volterra_orbits.cir", tran=".tran 0.02 26 uic")
    reference = _reference(_lotka_volterra, [0.1, 1.0], time)
    expected = period(time, reference[0], level=1.0)
    assert 7.5 < expected < 8.5
    assert period(time, y["v(pred)"], level=1.0) == pytest.approx(expected, rel=1e-3)
