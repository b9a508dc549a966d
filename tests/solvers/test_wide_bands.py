"""Pencils whose band is wider than LAPACK's banded path takes: SuperLU in a symmetric minimum-degree order.

Transient step matrices of half-band above ``netc.solvers.factor.NARROW`` and
AC matrices past the banded path are factored by ``sparse_lu``; these tests
hold that path to independent references: the exact hold of the compiled
dense model (matrix exponentials), direct dense solves of (sE - A) x = b, and
the banded path it replaced, on meshes and on random RLC networks with
controlled sources.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import netc
from netc.compiler import build_descriptor
from netc.solvers import factor
from netc.solvers.factor import Factorizations, sparse_lu
from netc.solvers.ordering import permuted
from netc.solvers.transient import transient


def rc_mesh(side: int, source: str) -> str:
    """A side x side grid of 1 kOhm resistors, 1 nF from every node to ground, driven at a corner through 1 kOhm."""
    cards = ["mesh", f"V1 in 0 {source}", "Rin in x0_0 1k"]
    for i in range(side):
        for j in range(side):
            cards.append(f"C{i}_{j} x{i}_{j} 0 1n")
            if j + 1 < side:
                cards.append(f"Rh{i}_{j} x{i}_{j} x{i}_{j + 1} 1k")
            if i + 1 < side:
                cards.append(f"Rv{i}_{j} x{i}_{j} x{i + 1}_{j} 1k")
    return "\n".join(cards) + "\n"


def random_network(seed: int, nodes: int, span: int) -> str:
    """Random R, L (with series R), C, VCCS, VCVS and CCCS joining nodes up to ``span`` apart; stable by construction.

    Every node has a capacitor and a resistor to ground and a resistor to the
    next node; the controlled sources are weak beside the conductances.
    """
    rng = np.random.default_rng(seed)
    cards = ["random network", "V1 in 0 PULSE(0 1 0.2u 0.1u 0.1u 2u 5u)", "Rin in k0 50"]
    for k in range(nodes):
        cards.append(f"C{k} k{k} 0 {rng.uniform(0.5, 2) * 1e-9:.4g}")
        cards.append(f"Rg{k} k{k} 0 {rng.uniform(1, 5) * 1e3:.4g}")
        if k:
            cards.append(f"Rp{k} k{k - 1} k{k} {rng.uniform(10, 100):.4g}")
    for j in range(2 * nodes):
        a = int(rng.integers(0, nodes - 1))
        b = min(nodes - 1, a + 1 + int(rng.integers(0, span)))
        kind = rng.random()
        if kind < 0.4:
            cards.append(f"R{j} k{a} k{b} {rng.uniform(50, 500):.4g}")
        elif kind < 0.7:
            cards += [f"L{j} k{a} q{j} {rng.uniform(1, 10) * 1e-6:.4g}", f"Rq{j} q{j} k{b} {rng.uniform(20, 80):.4g}"]
        elif kind < 0.8:
            cards.append(f"Cx{j} k{a} k{b} {rng.uniform(0.1, 1) * 1e-9:.4g}")
        elif kind < 0.9:
            cards.append(f"G{j} k{b} 0 k{a} 0 {rng.uniform(-1, 1) * 1e-5:.4g}")
        elif kind < 0.95:
            cards += [
                f"E{j} e{j} 0 k{a} 0 {rng.uniform(-0.3, 0.3):.4g}",
                f"Re{j} e{j} k{b} {rng.uniform(2, 10) * 1e3:.4g}",
            ]
        else:
            cards += [f"Vs{j} k{a} s{j} 0", f"Rs{j} s{j} k{b} {rng.uniform(100, 500):.4g}",
                      f"F{j} k{b} 0 Vs{j} {rng.uniform(-0.02, 0.02):.4g}"]  # fmt: skip
    return "\n".join(cards) + "\n"


def _half_band(circuit, outputs) -> int:
    from netc.solvers.condense import condense
    from netc.solvers.ordering import toward

    reduced = condense(build_descriptor(circuit, outputs=outputs))
    targets = np.unique(np.concatenate([reduced.C.indices, reduced.F.indices]))
    return permuted(toward(targets, reduced.E, reduced.A), reduced.E, reduced.A).half


def test_wide_pencils_factor_leading_blocks_alone_through_superlu():
    # half-band 20: SuperLU, yet prefix stepping still solves the leading block M[:m, :m]
    rng = np.random.default_rng(7)
    n, m, c = 120, 47, 0.1 + 0.05j
    offsets = list(range(-20, 21))
    A = sp.diags_array([rng.standard_normal(n - abs(k)) for k in offsets], offsets=offsets) - 30 * sp.eye_array(n)
    E = sp.diags_array(1e-3 + rng.random(n))
    factors = Factorizations(permuted(np.arange(n), E, A))
    assert factors.leading and factors.band is None
    b = rng.standard_normal(m) + 1j * rng.standard_normal(m)
    for size, rhs in ((m, b), (n, np.resize(b, n))):
        x = factors.solver(c, size)(rhs)
        np.testing.assert_allclose((E - c * A).toarray()[:size, :size] @ x, rhs, atol=1e-10)


def test_sparse_lu_takes_diagonal_pivots_yet_pivots_off_a_zero_diagonal():
    # an MNA voltage-source row has a zero diagonal: threshold pivoting still has to find the off-diagonal pivot
    M = sp.csc_array(np.array([[1e-3, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 5.0]]))
    b = np.array([1.0, 2.0, 3.0])
    np.testing.assert_allclose(M @ sparse_lu(M).solve(b), b, atol=1e-14)


@pytest.mark.parametrize("source", ["PULSE(0 1 0 0.1u 0.1u 3u 8u)", "SIN(0 1 200k)", "PWL(0 0 1u 1 4u -0.5)"])
def test_radau_on_a_mesh_through_superlu_agrees_with_the_exact_hold_and_the_banded_path(monkeypatch, source):
    circuit = netc.parse(rc_mesh(12, source))
    outputs = ["v(x11_11)", "v(x3_4)", "v(x0_0)"]
    assert _half_band(circuit, outputs) > factor.NARROW
    exact = transient(netc.compile(circuit, outputs=outputs), tstep=5e-8, tstop=1e-5)[1]
    stepped = transient(build_descriptor(circuit, outputs=outputs), tstep=5e-8, tstop=1e-5)[1]
    monkeypatch.setattr(factor, "NARROW", 64)  # the LAPACK banded factorization, as before
    banded = transient(build_descriptor(circuit, outputs=outputs), tstep=5e-8, tstop=1e-5)[1]
    for name in outputs:
        scale = np.abs(exact[name]).max()
        assert np.abs(stepped[name] - exact[name]).max() <= 2e-3 * scale, name
        np.testing.assert_allclose(stepped[name], banded[name], rtol=0, atol=1e-9 * scale)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**31 - 1), nodes=st.integers(15, 40), span=st.integers(8, 20))
def test_random_rlc_networks_with_controlled_sources_step_as_the_exact_hold(seed, nodes, span):
    # the sparse factorization (a wide band), the banded one and the dense exponentials agree
    circuit = netc.parse(random_network(seed, nodes, span))
    outputs = [f"v(k{nodes - 1})", f"v(k{nodes // 2})"]
    exact = transient(netc.compile(circuit, outputs=outputs), tstep=5e-8, tstop=8e-6)[1]
    stepped = transient(build_descriptor(circuit, outputs=outputs), tstep=5e-8, tstop=8e-6)[1]
    original = factor.NARROW
    try:
        factor.NARROW = 64
        banded = transient(build_descriptor(circuit, outputs=outputs), tstep=5e-8, tstop=8e-6)[1]
    finally:
        factor.NARROW = original
    for name in outputs:
        scale = np.abs(exact[name]).max()
        assert np.abs(stepped[name] - exact[name]).max() <= 2e-3 * scale, name
        np.testing.assert_allclose(stepped[name], banded[name], rtol=0, atol=1e-8 * scale)


def test_ac_of_a_wide_mesh_equals_dense_solves_at_every_frequency():
    # half-band 14: SuperLU per frequency, on several threads
    circuit = netc.parse(rc_mesh(14, "DC 0 AC 1"))
    output = "v(x13_13)"
    assert _half_band(circuit, [output]) > factor.NARROW
    freqs = np.geomspace(1e2, 1e8, 31)
    ours = netc.ac(circuit, freqs, outputs=[output])[1][output]
    desc = build_descriptor(circuit, outputs=[output])
    E, A, B, C = (m.toarray() for m in (desc.E, desc.A, desc.B, desc.C))
    U = desc.ac_inputs()
    for k, f in enumerate(freqs):
        x = np.linalg.solve(2j * np.pi * f * E - A, B @ U)
        expected = (C @ x)[0]
        assert abs(ours[k] - expected) <= 1e-9 * abs(expected), f


def test_many_zero_volt_ammeters_drive_the_stepper_through_a_sparse_input_matrix(monkeypatch):
    # 30 sources, 29 of them 0 V ammeters: B's driven rows stay sparse, and the response is the exact hold's
    from netc.solvers import implicit

    cards = ["ammeters", "V1 in 0 PULSE(0 1 0 0.1u 0.1u 2u 5u)", "Rsource in n0 100"]
    for k in range(29):
        cards += [f"Va{k} n{k} m{k} 0", f"R{k} m{k} n{k + 1} 100", f"C{k} n{k + 1} 0 1n"]
    circuit = netc.parse("\n".join(cards) + "\nRload n29 0 1k\n")
    outputs = ["v(n29)", "i(Va10)"]
    exact = transient(netc.compile(circuit, outputs=outputs), tstep=5e-8, tstop=1e-5)[1]
    kinds, setup = [], implicit._Rules.__init__
    monkeypatch.setattr(
        implicit._Rules, "__init__", lambda self, *a: setup(self, *a) or kinds.append(sp.issparse(self._B))
    )
    sparse_inputs = transient(build_descriptor(circuit, outputs=outputs), tstep=5e-8, tstop=1e-5)[1]
    monkeypatch.setattr(implicit, "_DENSE_INPUTS", 0.0)
    dense_inputs = transient(build_descriptor(circuit, outputs=outputs), tstep=5e-8, tstop=1e-5)[1]
    assert kinds == [True, False]
    for name in outputs:
        scale = np.abs(exact[name]).max()
        assert np.abs(sparse_inputs[name] - exact[name]).max() <= 2e-3 * scale, name
        np.testing.assert_allclose(sparse_inputs[name], dense_inputs[name], rtol=0, atol=1e-12 * scale)
