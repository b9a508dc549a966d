"""The error grid: from DC to 100 x the dominant pole, dense across resonances; the dominant pole itself."""

from __future__ import annotations

import numpy as np
import pytest

import netc
from netc.compiler.mor.grid import PER_DECADE, frequency_grid
from netc.compiler.mor.response import dominant_pole, modes


def test_the_dominant_pole_has_the_largest_residue_over_damping():
    # H(s) = 1 / (s + 1) + 100 / (s + 10): peaks 1 and 10, so -10 dominates although -1 is slower
    A, B, C = np.diag([-1.0, -10.0]), np.array([[1.0], [100.0]]), np.array([[1.0, 1.0]])
    poles, residues = modes(A, B, C)
    np.testing.assert_allclose(sorted(residues), [1.0, 100.0])
    assert dominant_pole(poles, residues) == pytest.approx(-10.0)


def test_a_pole_at_the_origin_is_not_dominant_and_an_undamped_one_is():
    assert dominant_pole(np.array([0.0, -5.0]), np.array([10.0, 1.0])) == pytest.approx(-5.0)
    assert dominant_pole(np.array([-5.0, 3j, -3j]), np.array([10.0, 1e-3, 1e-3])).imag == pytest.approx(3.0)


def test_the_grid_runs_from_dc_to_100_times_the_dominant_pole():
    poles = np.array([-1.0, -10.0, -1e4])
    grid = frequency_grid(poles, np.array([1.0, 100.0, 1.0]))
    assert grid.omega[0] == 0 and grid.omega[-1] == pytest.approx(1000.0)
    assert grid.omega[1] == pytest.approx(0.1)  # a tenth of the slowest pole
    steps = np.diff(np.log10(grid.omega[1:]))
    assert steps.max() == pytest.approx(1 / PER_DECADE, rel=0.05)


def test_a_lightly_damped_resonance_gets_points_across_its_peak():
    pole = -0.001 + 1.0j  # Q = 500: the peak is 0.002 rad/s wide, far narrower than the log spacing
    grid = frequency_grid(np.array([pole, np.conj(pole)]), np.array([1.0, 1.0]))
    near = grid.omega[np.abs(grid.omega - 1.0) <= 0.002]
    assert grid.resonances == 1 and near.size >= 5
    assert np.min(np.abs(grid.omega - 1.0)) < 1e-12


def test_a_band_sets_the_grid_and_leaves_dc_out_unless_it_starts_at_zero():
    poles, residues = np.array([-1.0]), np.array([1.0])
    grid = frequency_grid(poles, residues, band=(10.0, 1e4))
    assert grid.omega[0] == pytest.approx(2 * np.pi * 10) and grid.omega[-1] == pytest.approx(2 * np.pi * 1e4)
    grid = frequency_grid(poles, residues, band=(0.0, 1e4))
    assert grid.omega[0] == 0 and grid.omega[1] == pytest.approx(2 * np.pi * 10)


def test_the_reduction_measures_a_resonant_circuit_at_its_peak():
    # a series RLC at w0 = 1/sqrt(LC) = 1e5 rad/s, sqrt(L/C) = 100 Ohm; R2 across C adds (1/(w0 C))^2 / R2 = 0.01 Ohm
    # in series: Q = 100 / 0.11 = 909.09, and the capacitor's voltage peaks at about Q
    circuit = netc.parse("rlc\nV1 1 0 AC 1\nR1 1 2 0.1\nL1 2 3 1m\nC1 3 0 100n\nR2 3 0 1meg\n.save v(3)\n.end\n")
    reduction = netc.reduce(circuit, order=2)
    assert reduction.grid.resonances >= 1
    w = reduction.grid.omega
    assert np.min(np.abs(w - 1e5)) < 1e5 / 1000
    assert reduction.accuracy.pairs[0].peak == pytest.approx(100 / 0.11, rel=1e-3)
