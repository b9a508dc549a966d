"""A change of units by 1e12 decides nothing: equilibration, block singularity and refinement on their own, then
the circuits of ``test_conductance_spread.UNITS_AT_TWELVE_DECADES`` through both reductions.

Every admittance times k (conductances, VCCS gains and capacitances times k, resistances and inductances over k)
keeps every node voltage a voltage source sets and multiplies every current by k. With the states x' = S x
(S: k for an inductor current, 1 for a capacitor voltage) and the current sources' columns over k (they drive
voltages 1/k as large), the model must follow the closed form

    A' = S A S^-1,   B' = S B Q,   C' = C S^-1,   D' = D Q,   Q = diag(1/k for a current source, else 1).
"""

from __future__ import annotations

import dataclasses
from fractions import Fraction

import numpy as np
import pytest

import netc
from netc.compiler.compile import reduce_circuit
from netc.compiler.states.btf import _residual, solve_block_triangular
from netc.compiler.states.scaling import equilibrate_matrix
from tests.compiler.test_conductance_spread import UNITS_AT_TWELVE_DECADES, with_every_admittance

#: a change of units off the powers of two (they would scale exactly and hide the rounding)
K_UNITS = 1e-12


def _floating_source(g: float) -> np.ndarray:
    """MNA of a voltage source V between nodes a and b, each held to ground by conductances of about g:
    rows KCL(a), KCL(b), the source's branch; columns v(a), v(b), i(V)."""
    return np.array([[3 * g, -g, 1.0], [-g, 2 * g, -1.0], [1.0, -1.0, 0.0]])


def _entry_range(M: np.ndarray) -> float:
    magnitude = np.abs(M[M != 0])
    return float(magnitude.max() / magnitude.min())


@pytest.mark.parametrize("g", [1e-3, 1e-16, 1e8])
def test_equilibration_brings_conductances_beside_an_incidence_near_one(g):
    # regression: largest-entry passes stopped at once (every row and column already had a 1), leaving the
    # conductances at 1e-16 beside the source's +-1 and the rank and singularity decisions on them
    M = _floating_source(g)
    rows, cols = equilibrate_matrix(M)
    scaled = M * rows[:, None] * cols[None, :]
    assert _entry_range(scaled) <= 16, scaled  # the unscaled entries span 3 / g (or 3 g)
    assert np.all(np.log2(rows) == np.round(np.log2(rows))) and np.all(np.log2(cols) == np.round(np.log2(cols)))


def test_equilibration_does_not_depend_on_the_scaling_the_matrix_came_with():
    rng = np.random.default_rng(12)
    M = _floating_source(1e-4)
    rows_given, cols_given = 10.0 ** rng.uniform(-12, 12, 3), 10.0 ** rng.uniform(-12, 12, 3)
    r0, c0 = equilibrate_matrix(M)
    r1, c1 = equilibrate_matrix(M * rows_given[:, None] * cols_given[None, :])
    base = M * r0[:, None] * c0[None, :]
    moved = M * rows_given[:, None] * cols_given[None, :] * r1[:, None] * c1[None, :]
    ratio = np.abs(moved[M != 0] / base[M != 0])
    assert ratio.max() / ratio.min() <= 8, (base, moved)  # the same matrix up to the rounding to powers of two


@pytest.mark.parametrize("g", [1e-16, 1e-3, 1e10])
def test_a_source_between_nodes_of_tiny_conductances_is_a_regular_block(g):
    # regression: the block's own largest-entry equilibration left its condition at 1 / g, and it was refused
    # as numerically singular at g = 1e-16 S
    K = _floating_source(g)
    R = np.array([[1e-3 * g], [0.0], [1.0]])  # a current of 1e-3 g into a, the source at 1 V
    X, _ = solve_block_triangular(K, R)
    # closed form: v(a) - v(b) = 1; KCL of the supernode 3g va - g vb - g va + 2g vb = 1e-3 g -> 2 va + vb = 1e-3
    va = (1 + 1e-3) / 3
    expected = np.array([va, va - 1, 1e-3 * g - 3 * g * va + g * (va - 1)])
    np.testing.assert_allclose(X[:, 0], expected, rtol=1e-13, atol=0)


def test_the_dense_residual_is_accurate_to_its_own_rounding_where_the_solution_spans_many_decades():
    # regression: an extended-precision residual is accurate only to 2^-64 of |K| |X|, which stalled the
    # refinement at 5e-14 of a small entry of A (test_btf's coupled coils of very different sizes)
    rng = np.random.default_rng(7)
    K = rng.standard_normal((6, 6)) * (rng.random((6, 6)) < 0.6) + np.eye(6)
    X = rng.standard_normal((6, 2)) * 10.0 ** rng.integers(-8, 9, (6, 2))
    R = K @ X + rng.standard_normal((6, 2)) * 1e-9
    got = _residual(K, X, R)
    exact = [[Fraction(R[i, k]) - sum(Fraction(K[i, j]) * Fraction(X[j, k]) for j in range(6)) for k in range(2)]
             for i in range(6)]  # fmt: skip
    exact = np.array([[float(e) for e in row] for row in exact])
    np.testing.assert_allclose(got, exact, rtol=4 * np.finfo(float).eps, atol=0)  # 2^-64 |K| |X| is 1e-3 of it


@pytest.mark.parametrize(
    "method",
    ["sparse", "dense"],
)
@pytest.mark.parametrize("which", range(len(UNITS_AT_TWELVE_DECADES)))
def test_every_admittance_times_1e_12_changes_the_model_as_the_units_do(which, method):
    # regression: the sparse reduction refused all three ("a diagonal block is numerically singular"), and the
    # compiler fell back to the dense one, which found the equations dependent or one state of two
    circuit = UNITS_AT_TWELVE_DECADES[which]
    outputs = [f"v({n})" for n in circuit.nodes]
    original = reduce_circuit(netc.parse(circuit.text), outputs, method=method)
    scaled = reduce_circuit(netc.parse(with_every_admittance(circuit, K_UNITS).text), outputs, method=method)
    assert scaled.states == original.states
    S = np.array([K_UNITS if name.startswith("i_") else 1.0 for name in original.states])
    Q = np.array([1 / K_UNITS if name.lower().startswith("i") else 1.0 for name in original.descriptor.inputs])
    a, b = original.shifted, scaled.shifted
    assert len(a.D) == len(b.D) == 1  # no input derivatives either way
    expected = {
        "A": S[:, None] * a.A / S[None, :],
        "B": S[:, None] * a.B * Q[None, :],
        "C": a.C / S[None, :],
        "D": a.D[0] * Q[None, :],
    }
    for name, got in zip("ABCD", (b.A, b.B, b.C, b.D[0])):
        want = expected[name]
        scale = np.abs(want).max(axis=1, keepdims=True) + np.abs(want).max(axis=0, keepdims=True)
        error = np.abs(got - want) / np.where(scale > 0, scale, 1.0)
        assert error.max(initial=0.0) <= 1e-9, (name, got, want)


@pytest.mark.parametrize("which", range(len(UNITS_AT_TWELVE_DECADES)))
def test_the_operating_point_in_other_units_is_the_same_operating_point(which):
    # regression: the DC pivots were judged after largest-entry scaling, and the second circuit was refused
    # as "nodes 2, n2 have no DC path to ground"
    circuit = UNITS_AT_TWELVE_DECADES[which]
    sources = [dataclasses.replace(p, value=p.value * K_UNITS) if p.kind == "I" else p for p in circuit.parts]
    scaled = with_every_admittance(dataclasses.replace(circuit, parts=tuple(sources)), K_UNITS)
    original, got = (netc.operating_point(netc.parse(c.text)) for c in (circuit, scaled))
    # closed form: every voltage as it is, every current (sources' included) k times
    expected = {name: value * (K_UNITS if name.startswith("i(") else 1.0) for name, value in original.items()}
    for kind in ("v(", "i("):
        names = [name for name in expected if name.startswith(kind)]
        size = max(abs(expected[name]) for name in names)
        for name in names:
            assert abs(got[name] - expected[name]) <= 1e-12 * size, (name, got[name], expected[name])
