"""The full model's response on the grid, by each of its solvers, against plain sparse LU solves."""

from __future__ import annotations

import numpy as np
import pytest

import netc
from netc.compiler.mor import reference
from netc.compiler.mor.reference import full_response
from netc.compiler.mor.system import mna_system
from tests.mor.netlists import LOST_DIRECTION, ladder_response, rc_ladder, rc_mesh, rlc_line


def _system(text: str):
    circuit = netc.parse(text)
    return mna_system(circuit, netc.descriptor(circuit))


def _splu(system, omega: np.ndarray) -> np.ndarray:
    """(C + sF)(sE - A)^-1 B + D by scipy's sparse LU at each frequency, written out here."""
    import scipy.sparse.linalg as spla

    out = []
    for w in omega:
        s = 1j * w
        x = spla.splu((s * system.E - system.A).tocsc()).solve(system.B.astype(complex))
        out.append(system.C @ x + s * (system.F @ x) + system.D)
    return np.array(out)


@pytest.mark.parametrize(
    ("text", "method"),
    [
        (rc_mesh(6, 6), "dense"),
        (rc_ladder(3000), "banded"),
        (rc_mesh(20, 20), "sparse LU"),
        (rc_mesh(40, 40, c=1e-9), "shifted block GMRES"),
        (rlc_line(400), "banded"),
    ],
)
def test_each_solver_gives_the_sparse_lu_answer(text, method):
    system = _system(text)
    omega = np.concatenate([[0.0], np.geomspace(1e2, 1e8, 25)])
    found = full_response(system, omega)
    assert method in found.method
    expected = _splu(system, omega)
    assert np.abs(found.H - expected).max() <= 1e-9 * np.abs(expected).max()


def test_the_ladder_response_is_the_chain_matrix():
    system = _system(rc_ladder(3000))
    f = np.concatenate([[0.0], np.geomspace(1e-2, 1e3, 30)])
    found = full_response(system, 2 * np.pi * f)
    np.testing.assert_allclose(found.H[:, 0, 0], ladder_response(3000, f), rtol=0, atol=1e-9)


def test_a_solution_that_misses_the_backward_error_is_solved_by_lu(monkeypatch):
    system = _system(rc_mesh(40, 40, c=1e-9))
    omega = np.geomspace(1e3, 1e7, 9)
    monkeypatch.setattr(reference, "BACKWARD", 1e-30)  # no iterative solution can meet it
    found = full_response(system, omega)
    assert "9 frequencies by sparse LU" in found.method
    expected = _splu(system, omega)
    assert np.abs(found.H - expected).max() <= 1e-12 * np.abs(expected).max()


@pytest.mark.parametrize("sections", [3, 400])
def test_a_pole_on_the_grid_gives_an_infinite_response(sections):
    # a current source charging capacitors with no path to ground: a pole at s = 0
    text = rc_ladder(sections, source="I1 0 n0 AC 1\nC0 n0 0 1n")
    found = full_response(_system(text), np.array([0.0, 1e3]))
    assert np.isinf(found.H[0]).all() and np.isfinite(found.H[1]).all()


def test_refinement_recovers_the_far_end_of_a_long_ladder():
    # without the refinement step the banded LU lost 1.7e-10 of the peak here (a condition number near 1e11)
    system = _system(rc_ladder(10_000))
    f = np.array([0.0, 1e-4, 3.9e-4, 4e-3])
    found = full_response(system, 2 * np.pi * f)
    assert "banded" in found.method
    np.testing.assert_allclose(found.H[:, 0, 0], ladder_response(10_000, f), rtol=0, atol=1e-12)


def test_the_dense_solves_are_refined_where_the_matrix_is_ill_conditioned():
    # at 5.19 GHz LOST_DIRECTION's s E - A has a condition number of 4e11: an unrefined LU read v(n3) 1.2e-9 off
    import mpmath as mp

    circuit = netc.parse(LOST_DIRECTION)
    descriptor = netc.descriptor(circuit, outputs=["v(n3)"])
    system = mna_system(circuit, descriptor)
    assert system.size <= reference.DENSE_UNKNOWNS
    omega = 2 * np.pi * np.array([1e8, 5.19e9, 1e11])
    H = full_response(system, omega).H
    mp.mp.dps = 40
    E, A, C, F = (x.toarray() for x in (system.E, system.A, system.C, system.F))
    for w, h in zip(omega, H, strict=True):
        x = mp.inverse(mp.matrix((1j * w * E - A).tolist())) * mp.matrix(system.B.tolist())
        exact = np.array((mp.matrix((C + 1j * w * F).tolist()) * x).tolist(), dtype=complex) + system.D
        np.testing.assert_allclose(h, exact, rtol=0, atol=1e-15)
