"""The Kalman decomposition's four sizes: consistent with each other, with ``minimal()``, exact ranks and PBH."""

import numpy as np
import pytest
import scipy.linalg as la
import sympy
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st

import netc
from netc.compiler.lti.kalman import kalman
from netc.compiler.lti.minimal import _balance, balance
from netc.compiler.lti.model import StateSpace
from netc.netlist.diagnostics import NetcError
from tests.support.circuits import generate

PARTS = (
    "controllable_observable",
    "controllable_unobservable",
    "uncontrollable_observable",
    "uncontrollable_unobservable",
)


def compiled(seed: int) -> StateSpace | None:
    try:
        return netc.compile(netc.parse(generate(seed, n_nodes=4).text))
    except NetcError:
        return None


def state_space(A, B, C, D=None) -> StateSpace:
    A, B, C = (np.asarray(M, dtype=float) for M in (A, B, C))
    D = np.zeros((C.shape[0], B.shape[1])) if D is None else D
    names = lambda prefix, k: [f"{prefix}{i + 1}" for i in range(k)]  # noqa: E731
    return StateSpace(
        A, B, C, D, states=names("x", A.shape[0]), inputs=names("u", B.shape[1]), outputs=names("y", C.shape[0])
    )


def assert_consistent(model: StateSpace) -> dict[str, int]:
    k = kalman(model)
    n = model.shape[0]
    sizes = k.dimensions
    assert set(sizes) == set(PARTS)
    assert all(v >= 0 for v in sizes.values()) and sum(sizes.values()) == n
    assert sizes["controllable_observable"] == model.minimal().shape[0] == k.minimal.shape[0]
    assert sizes["controllable_observable"] + sizes["controllable_unobservable"] == k.controllability.rank
    return sizes


# --- seeds 23 and 49 (issue 16) --------------------------------------------------------------------
#
# Each model has a state k with row k of A zero but for A[k, k], B[k] nonzero and an output that is
# x_k itself (a row of C equal to e_k): that output's transfer from an input j with B[k, j] != 0 is
# B[k, j] / (s - A[k, k]) exactly, so the pole A[k, k] is in the transfer matrix, neither
# uncontrollable nor unobservable. A balance of (A^T, C^T) alone scaled that state by 2^-18 and the
# observability staircase dropped it: the uncontrollable-observable size came out -1.


def decoupled_state_read_by_an_output(A, B, C):
    for k in range(A.shape[0]):
        row = np.delete(A[k], k)
        reads = [i for i in range(C.shape[0]) if np.array_equal(C[i], np.eye(A.shape[0])[k])]
        if not row.any() and B[k].any() and reads:
            return k
    return None


@pytest.mark.parametrize("seed", [23, 49])
def test_a_state_an_output_reads_directly_is_observable_and_no_size_is_negative(seed):
    model = compiled(seed)
    A, B, C, _ = (np.asarray(M, dtype=float) for M in model.dense())
    k = decoupled_state_read_by_an_output(A, B, C)
    assert k is not None
    n = A.shape[0]
    sizes = assert_consistent(model)
    assert sizes == dict(zip(PARTS, (n, 0, 0, 0)))
    result = kalman(model)
    assert result.observability.rank == n and result.observability.modes == ()
    assert result.controllability.rank == n and result.hidden == ()
    # the pole A[k, k] is the minimal model's: the closed form B[k, j] / (s - A[k, k]) above
    poles = la.eigvals(np.asarray(result.minimal.dense()[0]))
    assert np.min(np.abs(poles - A[k, k])) <= 1e-9 * abs(A[k, k])


# --- exact ranks (sympy) on integer models with a known Kalman structure ---------------------------


@st.composite
def integer_models(draw):
    """(A, B, C) in integers: Kalman's canonical form with distinct integer poles, moved by a unimodular T."""
    sizes = [draw(st.integers(0, 2)) for _ in PARTS]
    n = sum(sizes)
    assume(n >= 1)
    ints = st.integers(-3, 3)
    poles = draw(st.permutations(range(1, n + 1)))
    A = np.zeros((n, n), dtype=np.int64)
    for i in range(n):
        A[i, i] = -poles[i]
    starts = np.cumsum([0, *sizes])
    block = [range(starts[p], starts[p + 1]) for p in range(4)]
    # co, c-o-bar, c-bar-o, c-bar-o-bar: which blocks may feed which (Kalman's zero pattern)
    allowed = {(0, 0), (0, 2), (1, 0), (1, 1), (1, 2), (1, 3), (2, 2), (3, 2), (3, 3)}
    for p, q in allowed:  # each diagonal block upper triangular: the poles stay on the diagonal
        for i in block[p]:
            for j in block[q]:
                if p != q or i < j:
                    A[i, j] = draw(ints)
    m, p_out = draw(st.integers(1, 2)), draw(st.integers(1, 2))
    B = np.zeros((n, m), dtype=np.int64)
    C = np.zeros((p_out, n), dtype=np.int64)
    for i in [*block[0], *block[1]]:
        B[i] = [draw(ints) for _ in range(m)]
    for j in [*block[0], *block[2]]:
        C[:, j] = [draw(ints) for _ in range(p_out)]
    T = np.eye(n, dtype=np.int64)
    for _ in range(draw(st.integers(0, 2 * n))):
        i, j = draw(st.integers(0, n - 1)), draw(st.integers(0, n - 1))
        if i != j:
            E = np.eye(n, dtype=np.int64)
            E[i, j] = draw(st.sampled_from([-1, 1]))
            T = T @ E
    Ti = np.array(sympy.Matrix(T).inv(), dtype=np.int64)
    return T @ A @ Ti, T @ B, C @ Ti


def exact_sizes(A, B, C) -> dict[str, int]:
    """The four sizes from exact ranks: nc = rank K_c, no = rank K_o, and the minimal order rank K_o K_c."""
    A, B, C = sympy.Matrix(A), sympy.Matrix(B), sympy.Matrix(C)
    n = A.shape[0]
    Kc = sympy.Matrix.hstack(*[A**k * B for k in range(n)])
    Ko = sympy.Matrix.vstack(*[C * A**k for k in range(n)])
    nc, no, r = Kc.rank(), Ko.rank(), (Ko * Kc).rank()
    return dict(zip(PARTS, (r, nc - r, no - r, n - nc - no + r)))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(integer_models())
# the random profile (seed 2150300839): u1 reaches only the unobservable states, so its response is zero by
# structure, and the minimal realization's orthogonal steps leave it at 7e-17; the check took that for a mode
# that acts and kept the model whole (a controllable-unobservable part of size -1)
@example((np.array([[-1, 0, 0], [0, -2, 0], [0, -1, -3]]), np.array([[0, 1], [1, 0], [-1, 0]]), np.array([[1, 0, 0]])))
def test_the_four_sizes_are_the_exact_ranks_of_an_integer_model(abc):
    A, B, C = abc
    model = state_space(A, B, C)
    assert assert_consistent(model) == exact_sizes(A, B, C)


# --- the project's random circuits: PBH bounds and state scaling ------------------------------------


def pbh(shifted: np.ndarray, M: np.ndarray) -> float:
    """The smallest singular value of [A - pI, M], each block scaled to norm 1: PBH's rank test, unit-free."""
    size_m = np.linalg.norm(M)
    if size_m == 0:
        return 0.0
    stacked = np.hstack([shifted / max(np.linalg.norm(shifted), 1e-300), M / size_m])
    return float(la.svdvals(stacked)[-1])


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 400))
def test_pbh_bounds_the_controllable_and_observable_sizes_on_random_circuits(seed):
    model = compiled(seed)
    assume(model is not None and model.shape[0] >= 1)
    sizes = assert_consistent(model)
    k = kalman(model)
    Ab, Bb, Cb = balance(*(np.asarray(M, dtype=float) for M in model.dense()[:3]))
    n = Ab.shape[0]
    values = la.eigvals(Ab)
    gap = [np.min(np.abs(np.delete(values, i) - v), initial=np.inf) for i, v in enumerate(values)]
    simple = [v for v, g in zip(values, gap) if g > 1e-3 * abs(v)]
    for M, rank in ((Bb, k.controllability.rank), (Cb.conj().T, k.observability.rank)):
        A_side = Ab if M is Bb else Ab.T
        tests = [pbh(A_side - v * np.eye(n), M) for v in simple]
        assert sum(t > 1e-4 for t in tests) <= rank  # clearly reached modes
        assert sum(t < 1e-13 for t in tests) <= n - rank  # clearly hidden modes
    assert sizes["controllable_observable"] <= min(k.controllability.rank, k.observability.rank)


# A diagonal scaling of the states must change no size. LAPACK's balance alone left 3 of 300 circuits
# changed at 1e+-3 (the examples below: a state coupled by a small entry stayed where its units put it,
# and a direction of B or C fell under its threshold); the balance of `netc.compiler.lti.balancing`,
# the minimizer of the balanced model's norm, moves with the scaling. Measured with 3 scalings of each of
# 300 circuits: none changes at 1e+-3 or at 1e+-6 (52 of 900 with LAPACK's balance alone at 1e+-6).


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 400), st.lists(st.floats(-6, 6), min_size=8, max_size=8))
@example(40, [-1.83, 2.83, 1.03])
@example(119, [-0.96, -2.92, 2.59])
@example(197, [-0.84, 2.33, 2.23, -0.7, -2.43])
def test_a_diagonal_state_scaling_up_to_1e6_changes_no_size(seed, exponents):
    model = compiled(seed)
    assume(model is not None and model.shape[0] >= 2)
    A, B, C, D = (np.asarray(M, dtype=float) for M in model.dense())
    n = A.shape[0]
    s = 10.0 ** np.resize(exponents, n)
    scaled = state_space(A * (1 / s)[:, None] * s[None, :], B / s[:, None], C * s[None, :], D)
    assert assert_consistent(scaled) == assert_consistent(model)


def test_the_balance_moves_with_a_diagonal_scaling():
    # seed 40 at the first example's scaling: LAPACK's balance put the states 2^-4, 2^-10 and 2^-5.5 apart
    model = compiled(40)
    A, B, C, _ = (np.asarray(M, dtype=float) for M in model.dense())
    s = 2.0 ** np.array([-6.0, 9.0, 3.0])  # powers of two: the scaled model is exact
    ours = _balance(A, B, C)[3]
    theirs = _balance(A * (1 / s)[:, None] * s[None, :], B / s[:, None], C * s[None, :])[3]
    ratio = np.log2(theirs * s / ours)
    assert np.max(np.abs(ratio - ratio[0])) <= 1.0  # the same balanced model, to the rounding to powers of two
