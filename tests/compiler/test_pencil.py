"""The dense reduction's pencil (``netc.compiler.states.pencil``): exact elimination against closed forms and QZ."""

import numpy as np
import pytest
import scipy.linalg as la

import netc
from netc.compiler.compile import reduce_circuit
from netc.compiler.mna.assemble import assemble_mna
from netc.compiler.states.candidates import find_candidates
from netc.compiler.states.normal_tree import dynamic_rank
from netc.compiler.states.pencil import reduce_pencil

#: a floating capacitor with 2^-33 ohm across it (8.6e9 S), kilohms elsewhere, and an inductor to ground: the
#: two nodes' KCL rows cancel their 8.6e9 S entries exactly in their sum, the only row that sees R1 and R2.
#: Values are powers of two, so the stamped 2^33 + 1/R1 is exact and the closed form is the equations' own
SHORTED_CAPACITOR = """a floating capacitor across 2^-33 ohm
V1 1 0 AC 1
R1 1 2 1024
C1 2 3 5.9604644775390625e-08
RB 2 3 1.16415321826934814453125e-10
R2 3 0 32768
L1 3 0 1.220703125e-04
.end
"""


def test_a_capacitor_across_8e9_siemens_keeps_both_poles_in_the_dense_reduction():
    # regression: the SVD's rank decisions, relative to the 8.3e9 S entries, lost the inductor's pole
    reduced = reduce_circuit(netc.parse(SHORTED_CAPACITOR), ["v(3)"], method="dense")
    assert sorted(reduced.states) == ["i_L1", "v_C1"]
    # closed form (source off), w = v(2) - v(3), i = i(L1): the supernode's KCL v(2)/R1 + v(3)/R2 + i = 0
    # gives v(3) = -(w/R1 + i) Rp (Rp = R1 || R2); then C w' = -w/RB - (v(3) + w)/R1 and L i' = v(3)
    R1, R2, RB, C, L = 2.0**10, 2.0**15, 2.0**-33, 2.0**-24, 2.0**-13
    Rp = R1 * R2 / (R1 + R2)
    M = np.array([[(-1 / RB - 1 / R1 + Rp / R1**2) / C, Rp / R1 / C], [-Rp / R1 / L, -Rp / L]])  # rows: w', i'
    order = [reduced.states.index("v_C1"), reduced.states.index("i_L1")]  # v_C1 = v(2) - v(3) = w
    A = np.asarray(reduced.shifted.A)[np.ix_(order, order)]
    np.testing.assert_allclose(A, M, rtol=1e-12)


@pytest.mark.parametrize("seed", range(6))
def test_random_pencils_reduce_to_their_finite_eigenvalues_and_their_response(seed):
    # E with three dynamic rows, one of them (odd seeds) a kernel direction that is no coordinate axis
    rng = np.random.default_rng(seed)
    n = 6
    E = np.zeros((n, n))
    E[:3, :3] = rng.standard_normal((3, 3))
    if seed % 2:
        E[:3, 3] = E[:3, 0] + E[:3, 1]
    A, B = rng.standard_normal((n, n)), rng.standard_normal((n, 2))
    V, X, Az, Bz = reduce_pencil(E, A, B)
    finite = la.eigvals(A, E)  # QZ, an independent method
    finite = finite[np.isfinite(finite)]
    np.testing.assert_allclose(np.poly(Az), np.poly(finite).real, rtol=1e-10, atol=1e-12)
    for s in (0.3j, 2.0 + 1j, -0.7):
        direct = la.solve(s * E - A, B)
        zeta = la.solve(s * np.eye(Az.shape[0]) - Az, sum(b * s**k for k, b in enumerate(Bz)))
        got = V @ zeta + sum(x * s**k for k, x in enumerate(X))
        np.testing.assert_allclose(got, direct, rtol=1e-10, atol=1e-12 * np.abs(direct).max())


def test_dependent_algebraic_equations_are_refused():
    # two source branches fixing the same node voltage: 0 = v - u1 and 0 = v - u2, v also on a capacitor
    E = np.diag([1.0, 0.0, 0.0])
    A = np.array([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    with pytest.raises(netc.NetcError, match="dependent"):
        reduce_pencil(E, A, np.eye(3))


_RANKED = {
    "a loop of capacitors": ("V1 1 0 AC 1\nR1 1 2 1k\nC1 2 3 2\nC2 3 4 3\nC3 4 2 5\nR2 4 0 1k\n", 2),
    "capacitors in parallel and to ground": ("V1 1 0 AC 1\nR1 1 2 1k\nC1 2 0 2\nC2 2 0 3\nC3 2 3 1\nR2 3 0 1\n", 2),
    "a perfectly coupled pair": ("V1 1 0 AC 1\nR1 1 2 1\nL1 2 0 2\nL2 3 0 8\nR2 3 0 1\nK1 L1 L2 -1\n", 1),
    "a loosely coupled pair": ("V1 1 0 AC 1\nR1 1 2 1\nL1 2 0 2\nL2 3 0 8\nR2 3 0 1\nK1 L1 L2 0.5\n", 2),
    "capacitors of both signs": ("V1 1 0 AC 1\nR1 1 2 1\nC1 2 3 2\nC2 3 0 -2\nR2 3 0 1\n", None),
    "three coupled coils": (
        "V1 1 0 AC 1\nR1 1 2 1\nL1 2 0 1\nL2 3 0 1\nL3 4 0 1\nR2 3 4 1\nR3 4 0 1\n"
        "K1 L1 L2 -0.5\nK2 L2 L3 -0.5\nK3 L1 L3 -0.5\n",
        None,
    ),
}


@pytest.mark.parametrize("name", sorted(_RANKED))
def test_the_rank_of_E_the_topology_fixes_is_the_rank_of_E(name):
    # values of a few digits: E's rank is unambiguous in floating point, and the topology's must match it
    text, expected = _RANKED[name]
    descriptor, index = assemble_mna(netc.parse(f"{name}\n{text}"), None)
    rank = dynamic_rank(find_candidates(index, descriptor.E), index)
    assert rank == expected
    if rank is not None:
        assert rank == np.linalg.matrix_rank(descriptor.E.toarray())
