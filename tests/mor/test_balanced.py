"""Balanced truncation: its bound holds, its Hankel singular values are the system's, unstable models are refused.

The responses compared against the bound come from the textbook dense MNA
(:mod:`tests.support.dense_mna`) on a grid of the test's own, finer than the
reduction's; the Hankel singular values from 50-digit solutions of the
Lyapunov equations (mpmath).
"""

from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest
import scipy.linalg as la
from hypothesis import given, settings
from hypothesis import strategies as st

import netc
from netc.compiler.lti.rounding import elimination_term
from netc.compiler.mor.balanced import balance, pair_scales
from netc.compiler.mor.projection import DenseStateSpace
from netc.compiler.mor.response import frequency_response
from tests.mor.netlists import LOST_DIRECTION, rc_ladder
from tests.support import dense_mna
from tests.support.circuits import Part, circuits

#: the bound is attained (truncating one state of a circuit without inductors misses by exactly 2 sigma_n at DC),
#: so only the roundoff of the Lyapunov solves is allowed
ROUNDOFF = 1e-6


@settings(max_examples=30)
@given(circuit=circuits(min_nodes=2, max_nodes=6, kinds=("R", "C", "L", "K", "E", "G", "V")), drop=st.integers(1, 4))
def test_the_error_is_within_twice_the_discarded_hankel_singular_values(circuit, drop):
    output = f"v({circuit.nodes[-1]})"
    n = circuit.expected_order
    order = max(1, n - drop)
    ckt = netc.parse(circuit.text)
    reduction = netc.reduce(ckt, order=order, method="balanced", inputs=[circuit.input], outputs=[output])
    assert reduction.method == "balanced" and reduction.model.shape[0] <= order
    w = np.concatenate([[0.0], np.geomspace(1e-4, 1e4, 600) / circuit.time_scale])
    full = dense_mna.ac_response(circuit.parts, w / (2 * np.pi), [output])[output]
    A, B, C, D = reduction.model.dense()
    reduced = frequency_response(A, B, C, D, 1j * w)[:, 0, 0]
    bound = reduction.error_bound
    # and the solves' own rounding, 1000 eps of the largest node voltage: an output zero by structure read
    # 5.9e-20 in the reference, an exact reduction's error 2.9e-12 of a faint output's peak was the
    # balanced coordinates' rounding (random profile, seed 2782007943)
    nodes = dense_mna.ac_response(circuit.parts, w / (2 * np.pi), [f"v({node})" for node in circuit.nodes])
    rounding = 1000 * np.finfo(float).eps * max(np.abs(values).max() for values in nodes.values())
    allowed = bound * (1 + ROUNDOFF) + 1e-12 * np.abs(full).max() + rounding
    assert np.abs(full - reduced).max() <= allowed
    assert reduction.accuracy.absolute <= allowed


def test_the_model_of_full_balanced_rank_is_within_its_bound():
    # LOST_DIRECTION has 4 Hankel singular values, the last 3.9e-11 of the first: the Gramians' eigen-decomposition
    # dropped that direction, the grid's reference (dense solves without refinement) read v(n3) 3.4e-9 off at 5.2
    # GHz, and the modal response hid the slow mode that carries it (BUGS.md #17; random profile, seed 3226921706)
    reduction = netc.reduce(netc.parse(LOST_DIRECTION), order=4, method="balanced", inputs=["V1"], outputs=["v(n3)"])
    # in 50-digit arithmetic (Lyapunov equations by their Kronecker form, mpmath) on the compiled model: the
    # factors keep the smallest value to about 2e-11 of the largest (it varies so with A's diagonal scaling)
    expected = [1.03785835011451e-2, 1.31088000703269e-3, 2.51155826776234e-4, 3.99968635833534e-13]
    assert reduction.hankel.size == 4 and reduction.model.shape[0] == 4
    np.testing.assert_allclose(reduction.hankel[:3], expected[:3], rtol=1e-9)
    assert abs(reduction.hankel[3] - expected[3]) <= 1e-10 * expected[0]
    assert reduction.accuracy.absolute <= reduction.error_bound + 1e-14 * max(e.peak for e in reduction.accuracy.pairs)


#: 4 states with poles -1.5e8 to -2973 rad/s, from V1, V2 and I1 to v(6), v(n1) and i(R1): sigma_4 is 3.0e-9 of sigma_1,
#: its Gramian directions below eps of their largest; eigh of the solved Gramians lost it, and the order-4 model
#: was 3.5e-6 off v(n1)/I1 against a bound of 0 (BUGS.md #17; random profile, seed 614219126)
FAINT_DIRECTION = """faint direction
R1 6 0 1850.0
R2 4 6 3650.0
R3 0 5 322.0
R4 3 4 961.0
R5 6 2 101.0
R6 1 6 115.0
V1 6 0 DC 0.0 AC 1.0
L1 4 5 1.01e-05
L2 2 4 1.53e-05
C1 0 3 2.67e-07
V2 6 1 DC -0.835
I1 1 4 DC -0.000168
R7 3 n1 20800.0
C2 n1 0 1.29e-08
R8 0 3 54400.0
.end
"""


def test_hankel_singular_values_far_below_the_largest_keep_their_digits():
    outputs = ["v(6)", "v(n1)", "i(R1)"]
    A, B, C, D = netc.compile(netc.parse(FAINT_DIRECTION), outputs=outputs).dense()
    # in 50-digit arithmetic (Kronecker form, mpmath), unscaled
    expected = [44.2855658797445, 7.33840829679968, 1.71080760815101e-6, 1.3228068608697e-7]
    np.testing.assert_allclose(balance(DenseStateSpace(A, B, C, D)).hankel, expected, rtol=1e-9)
    _assert_pairs_within_bounds(FAINT_DIRECTION, outputs, 4, 1 / 2973.0)


#: found by the random profile: its states' units spread the Gramians' entries over eight decades, so that
#: Lyapunov solves in those units put 1e-4 of roundoff into sigma_3 = 1.9775977e-6 (40-digit Kronecker solve)
SPREAD_UNITS = (
    Part("R1", "R", ("4", "0"), 6310.0),
    Part("R2", "R", ("6", "0"), 366.0),
    Part("R3", "R", ("3", "6"), 668.0),
    Part("R4", "R", ("5", "0"), 4860.0),
    Part("R5", "R", ("3", "1"), 1990.0),
    Part("R6", "R", ("0", "2"), 1860.0),
    Part("V1", "V", ("5", "0"), 0.0, ac=1.0),
    Part("C1", "C", ("2", "1"), 3.41e-08),
    Part("G1", "G", ("4", "6"), 6.1e-05, ("6", "5")),
    Part("E1", "E", ("n1", "3"), 0.184, ("6", "0")),
    Part("R7", "R", ("2", "n1"), 45000.0),
    Part("L1", "L", ("4", "3"), 0.000858),
    Part("V2", "V", ("3", "5"), 0.634),
    Part("L2", "L", ("3", "6"), 0.000206),
    Part("R8", "R", ("6", "2"), 30800.0),
    Part("K1", "K", (), -0.654, ("L1", "L2")),
)


def test_the_bound_holds_where_it_is_attained_on_a_model_whose_states_units_spread_widely():
    circuit = netc.parse("\n".join(["spread units", *(part.card for part in SPREAD_UNITS), ".end"]))
    reduction = netc.reduce(circuit, order=2, method="balanced", inputs=["V1"], outputs=["v(n1)"])
    assert reduction.hankel[2] == pytest.approx(1.97759772192e-6, rel=1e-8)
    A, B, C, D = reduction.model.dense()
    # all three poles are real and the truncation misses by 2 sigma_3 at DC: H(0) - Hr(0) against the bound
    full = dense_mna.ac_response(SPREAD_UNITS, np.array([0.0]), ["v(n1)"])["v(n1)"][0]
    reduced = (D - C @ np.linalg.solve(A, B))[0, 0]
    assert abs(full - reduced) == pytest.approx(reduction.error_bound, rel=1e-7)
    assert abs(full - reduced) <= reduction.error_bound * (1 + ROUNDOFF)


def _hankel_in_50_digits(A, B, C) -> np.ndarray:
    """The Hankel singular values of a diagonalizable (A, B, C) in 50-digit arithmetic (mpmath), in modal form:
    with A = V diag(l) V^-1, b = V^-1 B and c = C V, P = V X V^H and Q = V^-H Y V^-1 for X_ij = -(b b^H)_ij /
    (l_i + conj l_j) and Y_ij = -(c^H c)_ij / (conj l_i + l_j), so that sigma^2 = eig(P Q) = eig(X Y)."""
    mp.mp.dps = 50
    poles, V = mp.eig(mp.matrix(A.tolist()))
    b, c = mp.inverse(V) * mp.matrix(B.tolist()), mp.matrix(C.tolist()) * V
    n = len(poles)
    X, Y = mp.matrix(n, n), mp.matrix(n, n)
    for i in range(n):
        for j in range(n):
            X[i, j] = -mp.fsum(b[i, k] * mp.conj(b[j, k]) for k in range(b.cols)) / (poles[i] + mp.conj(poles[j]))
            Y[i, j] = -mp.fsum(mp.conj(c[k, i]) * c[k, j] for k in range(c.rows)) / (mp.conj(poles[i]) + poles[j])
    squares = mp.eig(X * Y, left=False, right=False)
    return np.array(sorted((float(mp.sqrt(abs(mp.re(e)))) for e in squares), reverse=True))


def test_the_hankel_singular_values_are_those_of_the_compiled_model_and_the_truncation_is_balanced():
    circuit = netc.parse(rc_ladder(12))
    reduction = netc.reduce(circuit, order=4, method="balanced")
    A, B, C, _ = netc.compile(circuit, outputs=["v(n12)"]).dense()
    # all twelve, down to 1.5e-13 of the largest, each to 1e-6 of itself (6.3e-8 at worst; the eigen-decomposition
    # of solved Gramians had those below 1e-8 of the largest 2e-4 to 0.7 of themselves off)
    np.testing.assert_allclose(reduction.hankel, _hankel_in_50_digits(A, B, C), rtol=1e-6)
    assert reduction.error_bound == pytest.approx(2 * reduction.hankel[4:].sum(), rel=1e-12)
    assert reduction.full_states == 12
    # a truncated balanced model is balanced: both of its Gramians are diag(sigma_1 .. sigma_4)
    Ar, Br, Cr, _ = reduction.model.dense()
    sigma = np.diag(reduction.hankel[:4])
    np.testing.assert_allclose(la.solve_continuous_lyapunov(Ar, -Br @ Br.T), sigma, atol=1e-9 * sigma[0, 0])
    np.testing.assert_allclose(la.solve_continuous_lyapunov(Ar.T, -Cr.T @ Cr), sigma, atol=1e-9 * sigma[0, 0])


def test_a_first_order_circuit_has_one_hankel_singular_value_half_its_dc_gain():
    # H(s) = a / (s + a) as x' = -a x + a u, y = x: P = a^2 / (2a) = a / 2, Q = 1 / (2a), sigma = sqrt(P Q) = 1/2
    circuit = netc.parse("rc\nV1 1 0 AC 1\nR1 1 2 1k\nC1 2 0 1u\n.save v(2)\n.end\n")
    reduction = netc.reduce(circuit, order=1, method="balanced")
    np.testing.assert_allclose(reduction.hankel, [0.5], rtol=1e-12)
    assert reduction.exact and reduction.error < 1e-12


def test_balanced_truncation_refuses_a_model_with_a_pole_at_the_origin(tmp_path):
    # C1 is charged by a current source with no resistive path: an integrator, a pole at s = 0
    path = tmp_path / "integrator.cir"
    path.write_text("integrator\nI1 0 1 AC 1\nC1 1 0 1u\nR1 1 2 1k\nC2 2 0 1u\n.save v(2)\n.end\n")
    with pytest.raises(netc.CircuitError) as caught:
        netc.reduce(netc.load(path), order=1, method="balanced")
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.span.file == str(path) and diagnostic.span.line == 1
    assert "asymptotically stable" in diagnostic.message and "--method prima" in diagnostic.hint
    # auto goes to PRIMA and says why
    reduction = netc.reduce(netc.load(path), order=1)
    assert reduction.method == "prima"


def test_scales_fit_the_peaks_of_every_pair():
    r, s = pair_scales(np.array([[1.0, 1e3], [1e-2, 10.0]]))  # exactly r_i s_j for r = (1, 1e-2), s = (1, 1e3)
    np.testing.assert_allclose(np.outer(r, s), [[1.0, 1e3], [1e-2, 10.0]], rtol=1e-12)
    r, s = pair_scales(np.array([[2.0, 0.0], [0.0, 0.0]]))  # pairs without response do not count
    assert r[0] * s[0] == pytest.approx(2.0) and r[1] == 1.0 and s[1] == 1.0


def _descriptor_response(circuit, inputs, outputs, w):
    """H(jw) by dense solves of the MNA descriptor, (C + s F)(s E - A)^-1 B + D with columns for ``inputs``,
    and the solves' first-order rounding bound n eps |C + s F| |M^-1| (P^T |L| |U| |X| + |B|), M = s E - A
    (`rounding.elimination_term`: with the factors' growth, which |M| would understate): an output that is
    zero by structure reads the rounding of unknowns it does not see."""
    d = netc.descriptor(circuit, outputs=outputs)
    columns = [d.inputs.index(name) for name in inputs]
    E, A, B, C, F, D = (m.toarray() for m in (d.E, d.A, d.B, d.C, d.F, d.D))
    B, D = B[:, columns], D[:, columns]
    responses, floors = [], []
    for x in w:
        M, output = 1j * x * E - A, C + 1j * x * F
        factors = la.lu_factor(M)
        X = la.lu_solve(factors, B.astype(complex))
        responses.append(output @ X + D)
        floors.append(np.abs(output) @ np.abs(np.linalg.inv(M)) @ (elimination_term(factors, X) + np.abs(B)))
    return np.array(responses), M.shape[0] * np.finfo(float).eps * np.array(floors)


@settings(max_examples=20)
@given(circuit=circuits(min_nodes=3, max_nodes=6, kinds=("R", "C", "L", "V", "I")), drop=st.integers(1, 3))
def test_each_pair_of_a_model_with_several_inputs_and_outputs_is_within_its_bound(circuit, drop):
    outputs = [f"v({circuit.nodes[0]})", f"v({circuit.nodes[-1]})", "i(R1)"]
    _assert_pairs_within_bounds(circuit.text, outputs, max(1, circuit.expected_order - drop), circuit.time_scale)


#: v(2)/I1 is 0 by structure (I1, L1 and C1 in a loop between 2 and 3); the reference's dense solve read 1.9e-13
#: there beside v(3)/I1 of 116, which is no output (random profile, seed 3764924994)
CIRCULATING = """circulating current
R1 0 2 550.0
R2 3 2 116.0
R3 0 1 17800.0
V1 1 0 DC 0.0 AC 1.0
R4 0 n1 64700.0
V2 n1 1 DC -0.52
I1 2 3 DC 0.000129
L1 3 2 0.000114
C1 3 2 6.59e-09
R5 0 2 17600.0
.end
"""


def test_a_pair_zero_by_structure_is_judged_on_the_references_rounding():
    _assert_pairs_within_bounds(CIRCULATING, ["v(2)", "v(n1)", "i(R1)"], 1, 1 / 1.15e6)


#: I1 and I2 run between nodes 6 and 1 of a part joined to the rest only through node 6 and V3's node 3: their
#: current returns where it left, and reaches only C3, which no output sees (the pairs' full responses are
#: rounding, 1e-11). Counted as responses, they were scaled up 2.5e8 times, P spanned 1e26, and the balancing
#: kept 3 of the 5 Hankel singular values: the order-4 model was off by 0.49 against a bound of 0 (random
#: profile, seed 3200972087).
RETURNING_CURRENT = """returning current
R1 0 6 13600.0
R2 4 0 2690.0
R3 6 5 1270.0
R4 6 1 1250.0
R5 3 6 431.0
R6 4 2 106.0
V1 4 0 DC 0.0 AC 1.0
R7 2 6 782.0
C1 3 2 5.65e-08
C2 4 6 1.88e-09
C3 1 5 1.96e-07
R8 3 5 69500.0
L1 2 4 0.00209
L2 0 6 0.000427
R9 3 1 9120.0
I1 6 1 DC 0.000164
R10 6 n1 12300.0
V2 n1 4 DC -0.443
V3 3 6 DC 0.862
I2 1 6 DC -0.000299
.end
"""


def test_inputs_that_reach_no_output_do_not_cost_the_balancing_its_small_hankel_values():
    outputs = ["v(6)", "v(n1)", "i(R1)"]
    _assert_pairs_within_bounds(RETURNING_CURRENT, outputs, 4, 1 / 2174.0)
    reduction = netc.reduce(netc.parse(RETURNING_CURRENT), order=4, method="balanced", outputs=outputs)
    # in 50-digit arithmetic (Lyapunov equations by their Kronecker form, mpmath) with the same scales
    np.testing.assert_allclose(
        reduction.hankel[:4], [2.3149103845, 0.8127692002, 0.5532842374, 0.0103435591], rtol=1e-8
    )
    pairs = {(e.input, e.output): e for e in reduction.accuracy.pairs}
    assert pairs["I1", "v(6)"].peak == 0 and pairs["I2", "i(R1)"].peak == 0  # rounding, not a response


def _assert_pairs_within_bounds(text: str, outputs: list[str], order: int, time_scale: float) -> None:
    ckt = netc.parse(text)
    reduction = netc.reduce(ckt, order=order, method="balanced", outputs=outputs)
    inputs = reduction.model.inputs
    assert len(inputs) >= 2
    w = np.concatenate([[0.0], np.geomspace(1e-4, 1e4, 300) / time_scale])
    full, rounding = _descriptor_response(ckt, inputs, outputs, w)
    A, B, C, D = reduction.model.dense()
    difference = np.abs(full - frequency_response(A, B, C, D, 1j * w)).max(axis=0)
    bounds = np.array([[e.bound for e in reduction.accuracy.pairs if e.input == u] for u in inputs]).T
    # a pair with no transfer (peak 0) is judged on the rounding of the largest pair, 1e-13 of it (4e-14 against
    # 27.8, random profile seed 3621782634), and on the reference's own: v(2)/I1 is 0 by structure and read
    # 1.9e-13 beside v(3)/I1 of 116, which is no output (seed 3764924994)
    allowed = bounds * (1 + ROUNDOFF) + 1e-9 * np.abs(full).max(axis=0) + 1e-13 * np.abs(full).max()
    assert np.all(difference <= allowed + rounding.max(axis=0))
    assert reduction.error <= reduction.error_bound_relative * (1 + ROUNDOFF) + 1e-9
