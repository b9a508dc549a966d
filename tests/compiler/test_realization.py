"""Canonical realizations, duals and similarity: the notes' worked examples (derived again) and properties."""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, example, given
from hypothesis import strategies as st

import netc
from netc import realize_api
from netc.compiler.lti import realization
from netc.compiler.lti.model import StateSpace
from netc.compiler.lti.realization import FORMS, controllable_form, jordan_form, modal_form, observable_form
from netc.compiler.lti.similarity import NotSimilarError, similarity
from tests.support.circuits import generate

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "samples"


def matrices(model):
    return [np.asarray(M, dtype=float) for M in model.dense()]


def H(model, s, i=0, j=0):
    """C (sI - A)^-1 B + D of one entry, evaluated directly."""
    A, B, C, D = matrices(model)
    n = A.shape[0]
    if n == 0:
        return complex(D[i, j])
    return complex(C[i] @ np.linalg.solve(s * np.eye(n) - A, B[:, j].astype(complex)) + D[i, j])


def ratio(num, den, s):
    return np.polyval(num, s) / np.polyval(den, s)


def assert_model(model, A, B, C, D, atol=1e-9):
    got = matrices(model)
    for name, g, want in zip("ABCD", got, (A, B, C, D)):
        np.testing.assert_allclose(g, np.asarray(want, dtype=float), atol=atol, rtol=0, err_msg=name)


# --- seed 000, exercise 6.4: H(s) = (s^2 - 2)/(s^2 + 2s + 1) ------------------------------------
#
# b2 = 1, b1 = 0, b0 = -2; a1 = 2, a0 = 1; d = b2 = 1, N̄ = N - d D = -2s - 3, so
# b̄1 = b1 - b2 a1 = -2 and b̄0 = b0 - b2 a0 = -3.
# (a) observable form: A = [[0, -a0], [1, -a1]] = [[0, -1], [1, -2]], B = [b̄0, b̄1] = [-3, -2],
#     C = [0, 1], D = 1. Check: C (sI - A)^-1 = [1, s]/(s^2 + 2s + 1), so
#     C (sI - A)^-1 B = (-3 - 2s)/(s + 1)^2 and H = (s^2 - 2)/(s + 1)^2.  The notes are right.
# (b) Jordan form: -2s - 3 = -2 (s + 1) - 1, so N̄/D = -2/(s + 1) - 1/(s + 1)^2:
#     r1 = -2 (the notes' c2), r2 = -1 (c1). With the lower block A = [[-1, 0], [1, -1]] and
#     C = [0, 1], C (sI - A)^-1 = [1/(s+1)^2, 1/(s+1)], hence B = [r2, r1] = [-1, -2].
#     The notes print [B] = [-3, -2] (the observable form's B) and "+ [0]" for D in the check.


def test_observable_form_of_exercise_6_4a():
    m = netc.realize(([1, 0, -2], [1, 2, 1]), "observable")
    assert_model(m, [[0, -1], [1, -2]], [[-3], [-2]], [[0, 1]], [[1]], atol=0)
    assert m.states == ("q1", "q2")


def test_jordan_form_of_exercise_6_4b_derives_the_input_vector_the_notes_misprint():
    m = jordan_form([1, 0, -2], [1, 2, 1])
    assert_model(m, [[-1, 0], [1, -1]], [[-1], [-2]], [[0, 1]], [[1]], atol=1e-12)
    assert not np.allclose(m.B.ravel(), [-3, -2])
    for s in (0.3 + 1j, -2.5, 4j):
        assert H(m, s) == pytest.approx(ratio([1, 0, -2], [1, 2, 1], s), rel=1e-12)


def test_similarity_of_exercise_6_4_forms_is_the_hand_derived_T():
    # T = [[t1, t2], [t3, t4]]: C_o T = C_j gives t3 = 0, t4 = 1; A_o T = T A_j gives
    # [[0, -1], [t1, t2 - 2]] = [[t2 - t1, -t2], [1, -1]], so t1 = t2 = 1; and T B_j = [-3, -2] = B_o.
    T = similarity(observable_form([1, 0, -2], [1, 2, 1]), jordan_form([1, 0, -2], [1, 2, 1]))
    np.testing.assert_allclose(T, [[1, 1], [0, 1]], atol=1e-12)


# --- seed 001, example 1.10: (p^2 + 2p - 1)/(p^3 + 2p^2 + 3p + 4) -------------------------------
#
# Strictly proper: d = 0, c = [b0 b1 b2] = [-1, 2, 1], the last row of A is -[a0 a1 a2] = [-4, -3, -2].
# Check: with xi'' ' = -4 xi - 3 xi' - 2 xi'' + x, y = -xi + 2 xi' + xi'' = N(p) xi and D(p) xi = x.


def test_controllable_form_of_example_1_10():
    m = controllable_form([1, 2, -1], [1, 2, 3, 4])
    assert_model(m, [[0, 1, 0], [0, 0, 1], [-4, -3, -2]], [[0], [0], [1]], [[-1, 2, 1]], [[0]], atol=0)


def test_observable_form_is_the_transpose_of_the_controllable_one():
    c, o = controllable_form([1, 2, -1], [1, 2, 3, 4]), observable_form([1, 2, -1], [1, 2, 3, 4])
    np.testing.assert_array_equal(o.A, c.A.T)
    np.testing.assert_array_equal(o.B, c.C.T)
    np.testing.assert_array_equal(o.C, c.B.T)


# --- seed 001, example 1.11: the RRLC circuit --------------------------------------------------
#
# D(p) = p^2 + (1/(R1 C) + 1/(R2 C)) p + 1/(LC), N(p) = (1/R2) p (p + 1/(R1 C)); with R1 = 1,
# R2 = 2, C = 0.25, L = 1: D = p^2 + 6p + 4, N = 0.5 p (p + 4) = 0.5 p^2 + 2p. beta2 = 1/R2 = 0.5,
# N̄ = N - 0.5 D = -p - 2 = -p/(R2^2 C) - 1/(R2 L C). Companion form:
# A = [[0, 1], [-1/LC, -(1/R1C + 1/R2C)]] = [[0, 1], [-4, -6]], c = [-1/(R2 LC), -1/(R2^2 C)] = [-2, -1], d = 0.5.


def test_companion_form_of_the_rrlc_circuit_keeps_its_direct_term():
    m = realize_api.realize(netc.load(SAMPLES / "s1_ex1_11_rrlc.cir"), "controllable")
    assert_model(m, [[0, 1], [-4, -6]], [[0], [1]], [[-2, -1]], [[0.5]])
    assert m.inputs == ("V1",) and m.outputs == ("i(R2)",)


def test_every_form_of_the_rrlc_circuit_has_its_transfer_function():
    circuit = netc.load(SAMPLES / "s1_ex1_11_rrlc.cir")
    model = netc.compile(circuit)
    for form in FORMS:
        m = realize_api.realize(circuit, form)
        for s in (0.1 + 0.7j, 3.0, -1 + 5j):
            assert H(m, s) == pytest.approx(H(model, s), rel=1e-10), form


# --- seed 001, examples 1.12 and 1.13 -----------------------------------------------------------
#
# 1.12: A = [[0, 1], [-1, -2]], b = [0, 1], c = [0, -2], d = 1 is itself a companion form:
#   H = -2p/(p^2 + 2p + 1) + 1 = (p^2 + 1)/(p^2 + 2p + 1), N̄ = -2p, so c = [0, -2] again.
# 1.13: N = p(p + 1) = p^2 + p, D = p^2 + 2p + 1: N̄ = -p - 1, c = [-1, -1], d = 1; its dual is
#   A' = [[0, -1], [1, -2]], b' = [-1, -1], c' = [0, 1], as printed. Both realize
#   (p^2 + 2p + 1) y = p (p + 1) x; the common factor (p + 1) makes them non-minimal.


def test_example_1_12_model_is_its_own_companion_form():
    model = StateSpace(
        [[0, 1], [-1, -2]], [[0], [1]], [[0, -2]], [[1]], states=["v1", "v2"], inputs=["x"], outputs=["y"]
    )
    m = realize_api.realize(model, "controllable")
    assert_model(m, [[0, 1], [-1, -2]], [[0], [1]], [[0, -2]], [[1]], atol=1e-9)


def test_example_1_13_dual_is_the_printed_one():
    m = controllable_form([1, 1, 0], [1, 2, 1])
    assert_model(m, [[0, 1], [-1, -2]], [[0], [1]], [[-1, -1]], [[1]], atol=0)
    assert_model(m.dual(), [[0, -1], [1, -2]], [[-1], [-1]], [[0, 1]], [[1]], atol=0)


def test_non_minimal_function_reduces_to_p_over_p_plus_1():
    # p(p + 1)/(p + 1)^2 = p/(p + 1) = 1 - 1/(p + 1): controllable form A = -1, b = 1, c = -1, d = 1.
    m = realize_api.realize(([1, 1, 0], [1, 2, 1]), "minimal")
    assert_model(m, [[-1]], [[1]], [[-1]], [[1]], atol=1e-12)
    reduced = controllable_form([1, 1, 0], [1, 2, 1]).minimal()
    assert reduced.shape == (1, 1, 1)
    for s in (0.5, 2j, -3 + 1j):
        assert H(reduced, s) == pytest.approx(s / (s + 1), rel=1e-12)


# --- seed 000, 6.6 d) and seed 002, example 1.5: modal form with a complex pair -----------------
#
# G = (s + 1)/((s + 2)(s^2 + 2s + 5)); poles -2 and -1 ± 2j. Residue at -2:
# (-1)/((-2)^2 + 2(-2) + 5) = -1/5. At p = -1 + 2j: (p + 1)/((p + 2)(p - p*)) = 2j/((1 + 2j)(4j))
# = 1/(2 (1 + 2j)) = (1 - 2j)/10 = 1/10 - j/5 (the notes print 1/2 + j/5). With the block
# [[s, -w], [w, s]] = [[-1, -2], [2, -1]], b = [Re r, Im r] = [0.1, -0.2] and c = [2, 0]:
# 2 [(s + 1) 0.1 - 2 (-0.2)]/((s + 1)^2 + 4) = (0.2 s + 1)/(s^2 + 2s + 5), and
# -1/5/(s + 2) + (0.2 s + 1)/(s^2 + 2s + 5) = (s + 1)/((s + 2)(s^2 + 2s + 5)).


def test_modal_form_of_example_1_5_has_the_derived_residues():
    den = np.polymul([1, 2], [1, 2, 5])
    m = modal_form([1, 1], den)
    assert_model(m, [[-2, 0, 0], [0, -1, -2], [0, 2, -1]], [[-0.2], [0.1], [-0.2]], [[1, 2, 0]], [[0]], atol=1e-12)


def test_repeated_complex_poles_get_a_real_jordan_block():
    # 1/(s^2 + 2s + 5)^2: poles -1 ± 2j twice; 2x2 blocks with I2 below them.
    den = np.polymul([1, 2, 5], [1, 2, 5])
    m = jordan_form([1], den)
    A = matrices(m)[0]
    np.testing.assert_allclose(A[2:, :2], np.eye(2), atol=1e-12)
    np.testing.assert_allclose(A[:2, :2], [[-1, -2], [2, -1]], atol=1e-12)
    for s in (0.3 + 0.2j, 2.0, -1 + 1j):
        assert H(m, s) == pytest.approx(ratio([1], den, s), rel=1e-9)


def test_triple_real_pole_gets_one_chain():
    # (s^2 + 1)/(s + 2)^3 = 1/(s+2) - 4/(s+2)^2 + 5/(s+2)^3: b = [r3, r2, r1] = [5, -4, 1].
    m = jordan_form([1, 0, 1], np.poly([-2, -2, -2]))
    assert_model(m, [[-2, 0, 0], [1, -2, 0], [0, 1, -2]], [[5], [-4], [1]], [[0, 0, 1]], [[0]], atol=1e-6)


def test_two_close_distinct_poles_stay_two_modes():
    # 1/((s + 1)(s + 1 + g)) = (1/g) [1/(s + 1) - 1/(s + 1 + g)], g = 2^-15 (den exact in binary):
    # den = (s + 1 + g/2)^2 - g^2/4 is g^2/4 at the mean, 5.8e-11 of its |coefficient| bound 4 and 2.6e5
    # rounding units: two modes of residues -1/g and 1/g, not one double pole.
    g = 2.0**-15
    den = [1, 2 + g, 1 + g]
    m = modal_form([1], den)
    A, B, C, D = matrices(m)
    np.testing.assert_allclose(A, [[-1 - g, 0], [0, -1]], rtol=0, atol=1e-12)
    # a root moves by eps 4 / |den'| = 4 eps / g under rounding, so 1/gap is good to 4 eps / g^2 = 1e-6
    np.testing.assert_allclose(B.ravel(), [-1 / g, 1 / g], rtol=1e-6)
    assert C.tolist() == [[1.0, 1.0]] and D.tolist() == [[0.0]]
    for s in (0.3 + 0.2j, 2.0, -1 + 1j):
        assert agrees(m, ratio([1], den, s), s)


def test_a_models_far_from_normal_triple_pole_is_one_chain():
    # A = T^-1 J T, J = -2 I with 200 below the diagonal: the eigenvalues split by about
    # (eps 200^2)^(1/3) 2 = 4e-4 relative, far beyond rounding, yet the model has one chain of -2.
    J = -2.0 * np.eye(3) + np.diag([200.0, 200.0], -1)
    T = np.eye(3) + 0.5 * np.random.default_rng(3).normal(size=(3, 3))
    A = np.linalg.solve(T, J @ T)
    model = StateSpace(A, np.linalg.solve(T, [[1.0], [0], [0]]), T[2:], [[0.0]], states="abc", inputs="u", outputs="y")
    m = realize_api.realize(model, "jordan")
    np.testing.assert_allclose(matrices(m)[0], [[-2, 0, 0], [1, -2, 0], [0, 1, -2]], rtol=0, atol=1e-3)
    for s in (0.3 + 0.2j, 2.0, -1 + 1j):
        assert agrees(m, H(model, s), s)


def test_improper_function_has_no_realization():
    with pytest.raises(netc.NetcError, match="improper"):
        controllable_form([1, 0, 0], [1, 1])


def test_constant_function_has_no_states():
    m = controllable_form([3], [2])
    assert m.shape == (0, 1, 1) and m.D.tolist() == [[1.5]]


def test_leading_coefficient_of_den_is_divided_out():
    m = controllable_form([2, 4], [2, 6, 8])  # (s + 2)/(s^2 + 3s + 4)
    assert_model(m, [[0, 1], [-4, -3]], [[0], [1]], [[2, 1]], [[0]], atol=0)


# --- duals and similarity -----------------------------------------------------------------------


def test_dual_of_a_circuit_model_swaps_inputs_and_outputs_and_keeps_siso_h():
    model = netc.compile(netc.load(SAMPLES / "course_series_rlc_ic_vc.cir"))
    d = model.dual()
    assert d.inputs == model.outputs and d.outputs == model.inputs
    assert d.states == ("v_C1'", "i_L1'")
    for s in (1j, 0.5 + 2j):
        assert H(d, s) == pytest.approx(H(model, s), rel=1e-12)


def test_models_with_different_poles_are_not_similar():
    a = controllable_form([1], [1, 3, 2])
    b = controllable_form([1], [1, 3, 3])
    with pytest.raises(NotSimilarError, match="not similar"):
        similarity(a, b)


def test_models_with_different_direct_terms_are_not_similar():
    with pytest.raises(NotSimilarError, match="direct terms"):
        similarity(controllable_form([1, 0], [1, 1]), controllable_form([2, 1], [1, 1]))


def test_controllable_and_uncontrollable_models_are_not_similar():
    with pytest.raises(NotSimilarError, match="dimensions"):
        similarity(controllable_form([1, 1], [1, 2, 1]), observable_form([1, 1], [1, 2, 1]))


def test_similarity_of_the_rrlc_circuit_onto_its_companion_form():
    circuit = netc.load(SAMPLES / "s1_ex1_11_rrlc.cir")
    physical, companion = netc.compile(circuit), realize_api.realize(circuit, "controllable")
    T = similarity(physical, companion)
    A, B, C, _ = matrices(physical)
    Ac, Bc, Cc, _ = matrices(companion)
    np.testing.assert_allclose(np.linalg.solve(T, A @ T), Ac, atol=1e-9)
    np.testing.assert_allclose(np.linalg.solve(T, B), Bc, atol=1e-9)
    np.testing.assert_allclose(C @ T, Cc, atol=1e-9)


# --- properties ---------------------------------------------------------------------------------


def random_model(seed: int, n: int, m: int = 1, p: int = 1) -> StateSpace:
    """A random stable (A, B, C, D): a Gaussian A shifted left of its spectral radius."""
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n))
    A -= (np.max(np.abs(np.linalg.eigvals(A))) + 0.5) * np.eye(n) if n else 0
    return StateSpace(
        A,
        rng.normal(size=(n, m)),
        rng.normal(size=(p, n)),
        rng.normal(size=(p, m)),
        states=[f"x{k}" for k in range(n)],
        inputs=[f"u{k}" for k in range(m)],
        outputs=[f"y{k}" for k in range(p)],
    )


def agrees(m, ref: complex, s: complex, floor: float = 0.0) -> bool:
    """H of ``m`` at s is ref to 1e-9 relative, or to the rounding of ``m``'s own evaluation.

    The second term, 1e-13 ||C|| ||(sI - A)^-1|| ||B||, is what evaluating ``m`` itself
    can be trusted to: a modal form of clustered poles has residues far larger than H
    (1/gap each), and its partial fractions cancel.
    """
    A, B, C, _ = matrices(m)
    n = A.shape[0]
    own = np.linalg.norm(C) * np.linalg.norm(B) * np.linalg.norm(np.linalg.inv(s * np.eye(n) - A), 2) if n else 0.0
    return abs(H(m, s) - ref) <= 1e-9 * max(abs(ref), floor) + 1e-13 * own


def probe_points(seed: int, scale: float) -> list[complex]:
    rng = np.random.default_rng(seed + 1)
    return list(scale * (rng.uniform(0.2, 2.0, 4) * np.exp(1j * rng.uniform(-1.5, 1.5, 4))))


@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 6))
def test_every_realization_of_a_random_model_has_its_transfer_function(seed, n):
    model = random_model(seed, n)
    scale = float(np.max(np.abs(np.linalg.eigvals(model.A))))
    for form in FORMS + ("dual", "minimal"):
        m = realize_api.realize(model, form)
        for s in probe_points(seed, scale):
            assert agrees(m, H(model, s), s), form


@given(seed=st.integers(0, 2**32 - 1), nodes=st.integers(1, 3))
def test_every_realization_of_a_generated_circuit_has_its_transfer_function(seed, nodes):
    rc = generate(seed, n_nodes=nodes, kinds=("R", "C", "L", "V"))
    circuit = netc.parse(rc.text)
    output = f"v({rc.nodes[-1]})"
    model = netc.compile(circuit, outputs=[output])
    if model.shape[0] == 0:
        return
    j = model.inputs.index(rc.input)
    scale = float(np.max(np.abs(np.linalg.eigvals(model.A))))
    # the size H has when nothing cancels: an output the input does not reach is rounding noise
    size = abs(model.D[0, j]) + np.linalg.norm(model.C[0]) * np.linalg.norm(model.B[:, j]) / scale
    for form in FORMS:
        m = realize_api.realize(circuit, form, input=rc.input, output=output)
        for s in probe_points(seed, scale):
            assert agrees(m, H(model, s, j=j), s, floor=1e-3 * size), form


@given(seed=st.integers(0, 2**32 - 1), n=st.integers(0, 6), m=st.integers(1, 3), p=st.integers(1, 3))
def test_the_dual_of_the_dual_is_the_model(seed, n, m, p):
    model = random_model(seed, n, m, p)
    twice = model.dual().dual()
    for a, b in zip(matrices(model), matrices(twice)):
        np.testing.assert_array_equal(a, b)
    assert (twice.states, twice.inputs, twice.outputs) == (model.states, model.inputs, model.outputs)


@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 6), m=st.integers(1, 2), p=st.integers(1, 2))
def test_similarity_recovers_a_random_transform(seed, n, m, p):
    model = random_model(seed, n, m, p)
    rng = np.random.default_rng(seed + 7)
    T = rng.normal(size=(n, n)) + 2 * np.eye(n)
    if np.linalg.cond(T) > 1e4:
        T = np.eye(n) + 0.3 * rng.normal(size=(n, n))
    A, B, C, D = matrices(model)
    Ti = np.linalg.inv(T)
    other = StateSpace(Ti @ A @ T, Ti @ B, C @ T, D, states=model.states, inputs=model.inputs, outputs=model.outputs)
    found = similarity(model, other)
    np.testing.assert_allclose(found, T, rtol=0, atol=1e-8 * np.linalg.norm(T) * np.linalg.cond(T))


@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 5))
def test_similarity_of_an_uncontrollable_observable_model_uses_observability(seed, n):
    """The observable form of N/D with a common factor is observable but not controllable.

    The other roots are kept 5 % apart, from each other and from N's: the random profile's seed
    61736050 drew poles -1.254, -1.227, -1.216 and a zero at -1.209, a near cancellation inside
    a cluster where the companion form's rank (4 or 5) is rounding, not a property of the model.
    """
    rng = np.random.default_rng(seed)
    common = -rng.uniform(0.5, 3.0)
    poles = np.concatenate([[common], -rng.uniform(0.5, 3.0, n - 1)])
    rest = rng.normal(size=n - 1)
    roots = np.concatenate([poles, np.roots(rest)])
    assume(all(abs(x - y) > 0.05 * abs(x) for i, x in enumerate(roots) for y in roots[i + 1 :]))
    den = np.poly(poles)
    num = np.polymul([1, -common], rest)
    a = observable_form(num, den)
    T = np.eye(n) + 0.3 * rng.normal(size=(n, n))
    A, B, C, D = matrices(a)
    Ti = np.linalg.inv(T)
    b = StateSpace(Ti @ A @ T, Ti @ B, C @ T, D, states=a.states, inputs=a.inputs, outputs=a.outputs)
    np.testing.assert_allclose(similarity(a, b), T, atol=1e-7 * np.linalg.cond(T))


@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 5))
# random profile: poles -3.8212 and -3.8178 (distinct to 50 digits, mpmath) vanish at their mean to
# 9.5e-11 of den's bound; the former 1e-10 test made them a double pole and the modal form missed H
@example(seed=7103, n=4)
def test_forms_of_random_coefficients_realize_them(seed, n):
    rng = np.random.default_rng(seed)
    pairs = int(rng.integers(0, n // 2 + 1))
    real = -rng.uniform(0.2, 5, n - 2 * pairs)
    upper = -rng.uniform(0.2, 3, pairs) + 1j * rng.uniform(0.5, 3, pairs)
    den = np.poly(np.concatenate([real, upper, upper.conj()])).real
    num = rng.normal(size=n + 1)
    for form in FORMS:
        m = realization.canonical_form(num, den, form)
        for s in probe_points(seed, 2.0):
            assert agrees(m, ratio(num, den, s), s, floor=1e-3), form
