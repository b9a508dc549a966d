"""AC analysis against closed forms and against a direct sparse solve, on every solver path."""

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from netc.netlist.diagnostics import CircuitError
from netc.solvers import sweep_frequencies
from netc.solvers.ac import ac
from tests.solvers.handmade import Network, rlc_ladder


def direct(desc, freqs):
    """(jwE - A) X = B U solved by SuperLU at each frequency: the reference."""
    rows = []
    for f in freqs:
        s = 2j * np.pi * f
        x = spla.spsolve(sp.csc_array(s * desc.E - desc.A), desc.B @ desc.ac_inputs())
        rows.append(desc.C @ x + s * (desc.F @ x) + desc.D @ desc.ac_inputs())
    return np.array(rows).T


def test_rc_lowpass_is_1_over_1_plus_jwRC_and_source_current_follows_spice_sign():
    net = Network().V("V1", "1", "0", ac=1.0).R("1", "2", 1e3).C("2", "0", 1e-6)
    freqs = np.array([0.0, 1e3 / (2 * np.pi), 1e5])
    _, y = ac(net.descriptor(["v(2)", "i(V1)"]), freqs)
    h = 1 / (1 + 2j * np.pi * freqs * 1e-3)
    np.testing.assert_allclose(y["v(2)"], h, rtol=1e-12)
    np.testing.assert_allclose(y["i(V1)"], -(1 - h) / 1e3, rtol=1e-12)


def test_phases_in_degrees_superpose():
    # two current sources into 1 ohm: 1 A at 0 deg and 1 A at 90 deg -> 1 + j
    net = Network().I("I1", "0", "1", ac=1.0).R("1", "0", 1.0)
    net.I("I2", "0", "1")
    desc = net.descriptor(["v(1)"])
    sources = (desc.sources[0], type(desc.sources[1])("I2", "0", "1", ac_magnitude=1.0, ac_phase=90.0))
    desc = type(desc)(**{**desc.__dict__, "sources": sources})
    _, y = ac(desc, [1.0])
    np.testing.assert_allclose(y["v(1)"], [1 + 1j], atol=1e-15)


def test_series_rlc_resonance_peaks_at_1_over_2pi_sqrt_LC():
    net = Network().V("V1", "1", "0", ac=1.0).R("1", "2", 10.0).L("L1", "2", "3", 1e-3).C("3", "0", 1e-6)
    f0 = 1 / (2 * np.pi * np.sqrt(1e-3 * 1e-6))
    _, y = ac(net.descriptor(["i(L1)"]), [f0])
    np.testing.assert_allclose(y["i(L1)"], [0.1], rtol=1e-9)


@pytest.mark.parametrize("sections", [3, 30, 400])
def test_ladders_agree_with_a_direct_solve_on_the_dense_and_banded_paths(sections):
    desc = rlc_ladder(sections).descriptor([f"v(n{sections})", "v(n1)", "i(L0)"])
    freqs = sweep_frequencies("dec", 10, 1e3, 1e8)
    _, y = ac(desc, freqs)
    reference = direct(desc, freqs)
    for row, name in enumerate(desc.outputs):
        np.testing.assert_allclose(y[name], reference[row], rtol=1e-8, atol=1e-12 * np.abs(reference[row]).max())


def test_the_tridiagonal_path_for_one_far_output_agrees_with_a_direct_solve():
    desc = rlc_ladder(2000).descriptor(["v(n2000)"])
    freqs = sweep_frequencies("dec", 5, 1e3, 1e8)
    _, y = ac(desc, freqs)
    reference = direct(desc, freqs)[0]
    np.testing.assert_allclose(y["v(n2000)"], reference, rtol=1e-8, atol=1e-12 * np.abs(reference).max())


def test_every_node_of_a_ladder_agrees_with_a_direct_solve_and_is_solved_in_a_narrow_band():
    # a deck that names no outputs asks for every node voltage: the targets all start Cuthill-McKee's levels,
    # so the inductor currents landed thousands of places from their nodes (SuperLU per point, 3 s for this
    # ladder's 2000 sections) where reverse Cuthill-McKee keeps a band of a few unknowns
    from netc.solvers.condense import condense
    from netc.solvers.ordering import narrowest, permuted, toward

    sections = 300
    desc = rlc_ladder(sections).descriptor([f"v(n{k})" for k in range(sections + 1)] + ["v(in)", "i(L7)"])
    freqs = sweep_frequencies("dec", 5, 1e3, 1e8)
    _, y = ac(desc, freqs)
    reference = direct(desc, freqs)
    for row, name in enumerate(desc.outputs):
        np.testing.assert_allclose(y[name], reference[row], rtol=1e-8, atol=1e-12 * np.abs(reference[row]).max())
    reduced = condense(desc)
    targets = np.unique(reduced.C.indices)
    wide = toward(targets, reduced.E, reduced.A)
    assert permuted(wide, reduced.E, reduced.A).half > sections
    narrow = narrowest(wide, reduced.E, reduced.A)
    assert sorted(narrow) == sorted(wide)
    assert permuted(narrow, reduced.E, reduced.A).half <= 3


def test_a_node_fed_only_by_a_current_source_is_named():
    net = Network().V("V1", "1", "0", ac=1.0).R("1", "0", 1.0).I("I1", "0", "2", ac=1.0).I("I2", "2", "0")
    with pytest.raises(CircuitError) as caught:
        ac(net.descriptor(["v(2)"]), [1e3])
    assert "node 2" in caught.value.diagnostics[0].message


def test_the_segmented_chain_gives_the_single_sweep_answer():
    from netc.solvers.chain import last_unknown
    from netc.solvers.condense import condense
    from netc.solvers.frontal import eliminate
    from netc.solvers.ordering import permuted, toward

    desc = rlc_ladder(700).descriptor(["v(n700)"])
    reduced = condense(desc)
    order = toward(np.unique(reduced.C.indices), reduced.E, reduced.A)
    band = permuted(order, reduced.E, reduced.A).banded()
    rhs = (reduced.B @ desc.ac_inputs())[order].astype(complex)
    s = 2j * np.pi * sweep_frequencies("dec", 10, 1e3, 1e8)
    single, _ = eliminate(band, rhs, s, width=2)
    for segments in (4, 13, 50):
        x, suspect = last_unknown(band, rhs, s, segments=segments)
        np.testing.assert_allclose(x, single[-1], rtol=1e-9, atol=1e-12 * np.abs(single[-1]).max())
        assert not suspect.any()


def _tridiagonal(n: int, rng):
    from netc.solvers.ordering import Banded

    E, A = rng.uniform(0.5, 2.0, (3, n)), rng.uniform(-2.0, 2.0, (3, n))
    E[0, 0] = E[2, -1] = A[0, 0] = A[2, -1] = 0.0  # no entries outside the matrix
    A[1] += 5.0  # diagonally dominant: no cancellation
    return Banded(E, A, 1)


def _dense_solve(band, rhs, s):
    n = band.size
    E = sum(np.diag(band.E[1 + d, max(0, -d) : n - max(0, d)], d) for d in (-1, 0, 1))
    A = sum(np.diag(band.A[1 + d, max(0, -d) : n - max(0, d)], d) for d in (-1, 0, 1))
    return np.array([np.linalg.solve(sk * E - A, rhs)[-2:] for sk in s]).T


@pytest.mark.parametrize("n", [2, 3, 65, 700])
def test_the_chain_with_every_row_different_and_e_off_diagonal_agrees_with_a_dense_solve(n):
    from netc.solvers.frontal import eliminate

    rng = np.random.default_rng(n)
    band = _tridiagonal(n, rng)
    rhs = rng.standard_normal(n) + 1j * rng.standard_normal(n)
    s = 2j * np.pi * np.logspace(-1, 2, 7)
    x, suspect = eliminate(band, rhs, s, width=2)
    np.testing.assert_allclose(x, _dense_solve(band, rhs, s), rtol=1e-10)
    assert not suspect.any()


@pytest.mark.parametrize("n", [3, 65, 200, 700])
def test_the_chain_with_real_couplings_of_every_size_agrees_with_a_dense_solve(n):
    """Couplings l u that are numbers other than -1 and a source at the first row only: the scaled two-step
    recurrence (`frontal._ratios`), over shared kinds (n <= 256) and per-row ones, with |r| != 1."""
    from netc.solvers.frontal import eliminate

    rng = np.random.default_rng(n)
    band = _tridiagonal(n, rng)
    band.E[0], band.E[2] = 0.0, 0.0  # real off-diagonal entries: l_k u_(k-1) are numbers
    if n <= 256:  # two kinds of rows, as in a ladder, with couplings of many sizes
        band.E[1], band.A[1] = np.where(np.arange(n) % 2, 1.0, 0.5), np.where(np.arange(n) % 2, 6.0, 7.0)
    band.A[0, 1:] *= rng.uniform(0.1, 3.0, n - 1)
    rhs = np.zeros(n, dtype=complex)
    rhs[0] = 1.0 - 2.0j
    s = 2j * np.pi * np.logspace(-1, 2, 7)
    x, suspect = eliminate(band, rhs, s, width=2)
    np.testing.assert_allclose(x, _dense_solve(band, rhs, s), rtol=1e-10)
    assert not suspect.any()


@pytest.mark.parametrize("seed", range(12))
def test_the_chain_flags_a_vanishing_pivot_and_no_regular_one_with_couplings_over_six_decades(seed):
    """Couplings l_k u_(k-1) of 1e-3 to 1e3 and both signs (|r| != 1 in `frontal._ratios`): pivot i is made to
    vanish at s0 exactly; s0 is flagged and a regular s beside it is not (the review found the rescaled
    recurrence comparing |p_i| with |r_(i-1)| too, which flagged regular frequencies of 168 of 300 chains)."""
    from netc.solvers.frontal import eliminate
    from netc.solvers.ordering import Banded

    rng = np.random.default_rng(seed)
    n, s0 = int(rng.integers(8, 60)), float(rng.uniform(0.5, 5))
    i = int(rng.integers(3, n - 3))
    E, A = np.zeros((3, n)), np.zeros((3, n))
    E[1], A[1] = rng.uniform(0.5, 2, n), rng.uniform(-3, 3, n)
    A[0, 1:] = 10.0 ** rng.uniform(-3, 3, n - 1) * rng.choice([-1, 1], n - 1)
    A[2, :-1] = rng.uniform(0.5, 2, n - 1) * rng.choice([-1, 1], n - 1)
    pivot = s0 * E[1, 0] - A[1, 0]  # the pivots of M = s E - A, whose off-diagonals are -A
    for k in range(1, i):
        pivot = (s0 * E[1, k] - A[1, k]) - A[2, k - 1] * A[0, k] / pivot
    E[1, i], A[1, i] = 0.0, -A[2, i - 1] * A[0, i] / pivot
    s = np.array([s0, 1.37 * s0 + 0.2]) + 0j
    _, suspect = eliminate(Banded(E, A, 1), np.eye(n)[0].astype(complex), s, width=2)
    assert suspect.tolist() == [True, False]


def test_the_chain_flags_a_frequency_whose_pivot_vanishes():
    from netc.solvers.frontal import eliminate
    from netc.solvers.ordering import Banded

    # rows 0 and 1 of [[s, 1], [1, 2s], ...]: pivot 2s - 1/s is 0 at s = 1/sqrt(2)
    n = 40
    E, A = np.zeros((3, n)), np.zeros((3, n))
    E[1, :2] = [1.0, 2.0]
    A[1, 2:] = -3.0
    A[0, 1:], A[2, :-1] = -1.0, -1.0
    s = np.array([0.5, 1 / np.sqrt(2), 2.0]) + 0j
    _, suspect = eliminate(Banded(E, A, 1), np.eye(n)[0].astype(complex), s, width=2)
    assert suspect.tolist() == [False, True, False]


def test_the_segmented_chain_flags_a_pivot_that_vanishes_inside_a_segment():
    from netc.solvers.chain import last_unknown
    from netc.solvers.ordering import Banded

    # 400 rows in 4 segments of 99 interior rows; rows 37, 38 alone read [[s, 1], [1, 2s]]: pivot 2s - 1/s = 0 at s = 1/sqrt(2)
    n, r = 400, 37
    E, A = np.zeros((3, n)), np.zeros((3, n))
    A[1], A[0, 1:], A[2, :-1] = -3.0, -1.0, -1.0
    E[1, r : r + 2], A[1, r : r + 2] = [1.0, 2.0], 0.0
    A[0, r], A[2, r - 1] = 0.0, 0.0
    s = np.array([0.5, 1 / np.sqrt(2), 2.0]) + 0j
    _, suspect = last_unknown(Banded(E, A, 1), np.eye(n)[0].astype(complex), s, segments=4)
    assert suspect.tolist() == [False, True, False]


def test_the_factors_in_the_order_found_once_solve_both_ways_like_a_dense_solve():
    """Each frequency's SuperLU factors, in the fill order found once for the pattern: M X = R and M^H X = R."""
    import netc
    from bench.shapes import random_network
    from netc.compiler import build_descriptor
    from netc.solvers.ac import _factor
    from netc.solvers.condense import condense
    from netc.solvers.ordering import permuted, toward

    desc = build_descriptor(netc.parse(random_network(60, source="DC 0 AC 1", seed=2)), outputs=["v(k59)"])
    reduced = condense(desc)
    order = toward(np.array([reduced.names.index("v(k59)")]), reduced.E, reduced.A)
    pencil = permuted(order, reduced.E, reduced.A)
    factor = _factor(reduced, order, pencil)
    R = np.random.default_rng(1).standard_normal((order.size, 3)) + 1j
    for s in [0.0, 2j * np.pi * 1e6, 2j * np.pi * 3e9]:
        M = (s * pencil.E - pencil.A).toarray()
        solve = factor(s)
        np.testing.assert_allclose(solve(R), np.linalg.solve(M, R), rtol=1e-10, atol=0)
        np.testing.assert_allclose(solve(R, trans="H"), np.linalg.solve(M.conj().T, R), rtol=1e-10, atol=0)
        np.testing.assert_allclose(solve(R[:, 0]), np.linalg.solve(M, R[:, 0]), rtol=1e-10, atol=0)
