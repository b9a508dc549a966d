"""The LU on a fill pattern found once (``netc.solvers.pattern_lu``) against dense and SuperLU solves."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

import netc
from bench.shapes import random_network, rc_mesh
from netc.compiler import build_descriptor
from netc.solvers import ac as _ac_module
from netc.solvers import sweep_frequencies
from netc.solvers.pattern_lu import solve, symbolic


def _dense_lu_without_pivots(M: np.ndarray) -> np.ndarray:
    """L + U of M by Gaussian elimination in its order, no exchanges (the reference for the fill)."""
    M = M.astype(complex).copy()
    for k in range(M.shape[0]):
        M[k + 1 :, k] /= M[k, k]
        M[k + 1 :, k + 1 :] -= np.outer(M[k + 1 :, k], M[k, k + 1 :])
    return M


@pytest.mark.parametrize("seed", range(6))
def test_the_fill_holds_every_entry_of_the_factors_and_the_solutions_are_a_dense_solve(seed):
    """Random unsymmetric patterns with a dominant diagonal: every nonzero of the dense L + U lies in the
    pattern, which is no larger than the structural fill, and the solutions at several s are exact."""
    rng = np.random.default_rng(seed)
    n = 40
    E = sp.random_array((n, n), density=0.06, rng=rng) + sp.eye_array(n)
    A = sp.random_array((n, n), density=0.06, rng=rng) - 4 * sp.eye_array(n)
    place = rng.permutation(n)
    pattern = symbolic(E, A, place)
    s = np.array([0.0, 0.3j, 2.0 + 5j, 40j])
    b = rng.standard_normal(n) + 1j * rng.standard_normal(n)
    solved = solve(pattern, s, b)
    for k, sk in enumerate(s):
        M = (sk * E - A).toarray()
        np.testing.assert_allclose(solved.X[:, k], np.linalg.solve(M, b), rtol=1e-11, atol=1e-13)
        factors = _dense_lu_without_pivots(M[np.ix_(place, place)])
        inside = np.zeros((n, n), dtype=bool)
        rows = np.repeat(np.arange(n), np.diff(pattern.indptr))
        inside[rows, pattern.indices] = True
        assert not np.any((np.abs(factors) > 1e-300) & ~inside)
    assert not solved.lost.any()
    assert np.abs(solved.correction).max() <= 1e-12 * np.abs(solved.X).max()


def test_the_pattern_of_a_path_has_no_fill_and_of_an_arrow_pointing_up_fills_everything():
    n = 8
    path = sp.diags_array([np.ones(n - 1), np.full(n, 3.0), np.ones(n - 1)], offsets=[-1, 0, 1])
    assert symbolic(sp.eye_array(n), path, np.arange(n)).nnz == path.nnz
    arrow = sp.lil_array((n, n))
    arrow.setdiag(5.0)
    arrow[0, :] = 1.0
    arrow[:, 0] = 1.0
    arrow[0, 0] = 5.0
    assert symbolic(sp.eye_array(n), arrow, np.arange(n)).nnz == n * n  # the hub first: full fill
    assert symbolic(sp.eye_array(n), arrow, np.arange(n)[::-1]).nnz == 3 * n - 2  # the hub last: none


def test_a_vanishing_pivot_is_reported_and_the_others_are_not():
    """[[s, 1], [1, 1]]: the second pivot 1 - 1/s vanishes at s = 1 (not at s = 2 or 1j)."""
    E = sp.csr_array(np.array([[1.0, 0.0], [0.0, 0.0]]))
    A = -sp.csr_array(np.array([[0.0, 1.0], [1.0, 1.0]]))
    solved = solve(symbolic(E, A, np.arange(2)), np.array([2.0, 1.0, 1j]), np.array([1.0, 0.0]))
    assert solved.lost.tolist() == [False, True, False]


@pytest.mark.parametrize(
    "text, output, sweep",
    [
        (random_network(1100, source="DC 0 AC 1", seed=3), "v(k1099)", ("dec", 10, 1e6, 1e10)),
        (rc_mesh(45, source="DC 0 AC 1"), "v(x44_44)", ("dec", 10, 1e3, 1e8)),
    ],
)
def test_ac_on_the_pattern_agrees_with_superlu_per_frequency(text, output, sweep, monkeypatch):
    """``ac`` takes the pattern's LU for wide sparse systems whose factors are cheap against a projection
    sweep (here every such one, at any amount of work), and each point agrees with a pivoting LU of the
    uncondensed equations."""
    monkeypatch.setattr(_ac_module, "_SWEEP_FACTOR_COST", np.inf)
    monkeypatch.setattr(_ac_module, "_PATTERN_WORK", 0.0)
    taken = []
    original = _ac_module._patterned
    monkeypatch.setattr(_ac_module, "_patterned", lambda *a: taken.append(1) or original(*a))
    desc = build_descriptor(netc.parse(text), outputs=[output])
    freqs = sweep_frequencies(*sweep)
    ours = _ac_module.ac(desc, freqs)[1][output]
    assert taken
    U = desc.ac_inputs()
    for k in range(0, freqs.size, 5):
        s = 2j * np.pi * freqs[k]
        x = spla.spsolve(sp.csc_array(s * desc.E - desc.A), desc.B @ U)
        expected = (desc.C @ x + s * (desc.F @ x))[0]
        assert abs(ours[k] - expected) <= 1e-10 * abs(expected), (freqs[k], ours[k], expected)


def test_points_the_check_does_not_trust_are_solved_by_a_pivoting_lu(monkeypatch):
    """With no point trusted, every one goes to SuperLU, and the answer is the same."""
    monkeypatch.setattr(_ac_module, "_SWEEP_FACTOR_COST", np.inf)
    monkeypatch.setattr(_ac_module, "_PATTERN_WORK", 0.0)
    desc = build_descriptor(netc.parse(random_network(1100, source="DC 0 AC 1", seed=4)), outputs=["v(k1099)"])
    freqs = sweep_frequencies("dec", 5, 1e6, 1e10)
    trusted = _ac_module.ac(desc, freqs)[1]["v(k1099)"]
    redone = []
    original = _ac_module._pivoted
    monkeypatch.setattr(_ac_module, "_pivoted", lambda *a, **k: redone.append(len(a[5])) or original(*a, **k))
    monkeypatch.setattr(_ac_module, "_REFINED", -1.0)
    monkeypatch.setattr(_ac_module, "_ROUNDING", -1.0)
    pivoted = _ac_module.ac(desc, freqs)[1]["v(k1099)"]
    assert redone == [freqs.size]
    np.testing.assert_allclose(pivoted, trusted, rtol=1e-11, atol=0)


def test_little_work_stays_with_superlu_and_much_takes_the_pattern(monkeypatch):
    """The pattern's LU loads numba (about half a second): 2300 unknowns at 13 points stay with SuperLU per
    point, the same at 193 points (their factorizations' multiply-adds past ``_PATTERN_WORK``) take it."""
    taken = []
    original = _ac_module._patterned
    monkeypatch.setattr(_ac_module, "_patterned", lambda *a: taken.append(a[4].size) or original(*a))
    desc = build_descriptor(netc.parse(random_network(1100, source="DC 0 AC 1", seed=5)), outputs=["v(k1099)"])
    few = _ac_module.ac(desc, sweep_frequencies("lin", 13, 1e6, 1e10))[1]["v(k1099)"]
    assert not taken
    many = _ac_module.ac(desc, sweep_frequencies("lin", 193, 1e6, 1e10))[1]["v(k1099)"]
    assert taken == [193]
    np.testing.assert_allclose(many[::16], few, rtol=1e-11, atol=0)
