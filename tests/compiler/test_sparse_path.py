"""The sparse reduction: ladders of 2000 and 10^4 sections against their closed forms, and against the
dense reduction where that is affordable.

RC ladder (``V1 n0 0``, ``Rk n(k-1) nk R``, ``Ck nk 0 C``): C v_k' = (v_(k-1) - 2 v_k + v_(k+1))/R for
k < n and C v_n' = (v_(n-1) - v_n)/R, v_0 = V1; so A = tridiag(1, -2, 1)/(RC) with A[n-1, n-1] =
-1/(RC) and B = e_1/(RC).

RLC ladder (``Rk n(k-1) mk R``, ``Lk mk nk L``, ``Ck nk 0 C``, ``RL nn 0 RL``), states in netlist
order i_L1, v_C1, i_L2, v_C2, ...: L i_k' = v_(k-1) - R i_k - v_k, C v_k' = i_k - i_(k+1), and for the
last node C v_n' = i_n - v_n/RL.

Timings are not asserted (bench/ prints them); memory is, as the proof that no dense n x n matrix is
built: one would take 800 MB at 10^4 states.
"""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

import netc
from netc.compiler import compile_model
from tests.compiler.test_properties import dense, model_response

R, C, L, RL = 1e3, 1e-6, 1e-3, 1e3


def rc_ladder(n: int, *, bridged: bool = False) -> str:
    lines = [f"rc ladder of {n}", "V1 n0 0 DC 0 AC 1"]
    for k in range(1, n + 1):
        lines += [f"R{k} n{k - 1} n{k} {R:g}", f"C{k} n{k} 0 {C:g}"]
    if bridged:  # C0 across R1 closes a loop with C1 and V1: C0 is eliminated, the states are shifted
        lines.append(f"C0 n0 n1 {C:g}")
    return "\n".join([*lines, ".end", ""])


#: an on-chip line, the sections of the course benchmark caizj__Tree_l7.sp: 0.3 Ohm, 2 nH, 0.5 pF, 1 pF load
ON_CHIP = {"r": 0.3, "l": 2e-9, "c": 0.5e-12, "load": 1e3, "extra": 1e-12}


def rlc_ladder(n: int, *, r: float = R / 100, l: float = L, c: float = C, load: float = RL, extra=None) -> str:  # noqa: E741
    """``extra``: a capacitor Cx of that value in parallel with the last one (a loop of two capacitors)."""
    lines = [f"rlc ladder of {n}", "V1 n0 0 DC 0 AC 1"]
    for k in range(1, n + 1):
        lines += [f"R{k} n{k - 1} m{k} {r:g}", f"L{k} m{k} n{k} {l:g}", f"C{k} n{k} 0 {c:g}"]
    lines.append(f"RL n{n} 0 {load:g}")
    if extra is not None:
        lines.append(f"Cx n{n} 0 {extra:g}")
    return "\n".join([*lines, ".end", ""])


def rc_closed_form(n: int) -> tuple[sp.csr_array, np.ndarray]:
    a = 1.0 / (R * C)
    main = np.full(n, -2.0 * a)
    main[-1] = -a
    A = sp.diags_array([np.full(n - 1, a), main, np.full(n - 1, a)], offsets=[-1, 0, 1], format="csr")
    B = np.zeros((n, 1))
    B[0, 0] = a
    return A, B


def rlc_closed_form(
    n: int,
    *,
    r: float = R / 100,
    l: float = L,  # noqa: E741 - the inductance per section, as the card writes it
    c: float = C,
    load: float = RL,
    extra=None,
) -> tuple[sp.csr_array, np.ndarray]:
    """``extra`` (Cx parallel to C_n) adds to the last node's capacitance: C_n v_n' = ... becomes (C + Cx) v_n'."""
    rows, cols, vals = [], [], []
    for k in range(n):
        i, v = 2 * k, 2 * k + 1  # i_L(k+1), v_C(k+1)
        node = c + (extra or 0.0) if k == n - 1 else c
        rows += [i, i]
        cols += [i, v]
        vals += [-r / l, -1.0 / l]
        if k:
            rows.append(i), cols.append(v - 2), vals.append(1.0 / l)  # + v_(k-1)/L
        rows.append(v), cols.append(i), vals.append(1.0 / node)
        if k < n - 1:
            rows.append(v), cols.append(i + 2), vals.append(-1.0 / node)
        else:
            rows.append(v), cols.append(v), vals.append(-1.0 / (load * node))
    A = sp.csr_array((vals, (rows, cols)), shape=(2 * n, 2 * n))
    B = np.zeros((2 * n, 1))
    B[0, 0] = 1.0 / l
    return A, B


def assert_sparse_equal(got, expected, *, rtol=1e-12):
    difference = sp.csr_array(got) - sp.csr_array(expected)
    scale = abs(sp.csr_array(expected)).max()
    assert (abs(difference).max() if difference.nnz else 0.0) <= rtol * scale


# ============================================================================ closed forms, large


@pytest.mark.parametrize("n", [2000])
def test_rc_ladder_of_2000_sections_is_the_closed_form_and_sparse(n):
    model = compile_model(netc.parse(rc_ladder(n)), outputs=[f"v(n{n})", "v(n1)"], method="sparse")
    assert model.states == tuple(f"v_C{k}" for k in range(1, n + 1))
    assert sp.issparse(model.A) and sp.issparse(model.B) and sp.issparse(model.C) and sp.issparse(model.D)
    A, B = rc_closed_form(n)
    assert_sparse_equal(model.A, A)
    np.testing.assert_allclose(dense(model.B), B, rtol=1e-12, atol=0)
    C = np.zeros((2, n))
    C[0, -1], C[1, 0] = 1.0, 1.0
    np.testing.assert_array_equal(dense(model.C), C)
    np.testing.assert_array_equal(dense(model.D), np.zeros((2, 1)))
    assert model.A.nnz == 3 * n - 2


@pytest.mark.parametrize("n", [2000])
def test_rlc_ladder_of_2000_sections_is_the_closed_form_and_sparse(n):
    model = compile_model(netc.parse(rlc_ladder(n)), outputs=[f"v(n{n})"], method="sparse")
    assert model.states == tuple(name for k in range(1, n + 1) for name in (f"i_L{k}", f"v_C{k}"))
    assert sp.issparse(model.A)
    A, B = rlc_closed_form(n)
    assert_sparse_equal(model.A, A)
    np.testing.assert_allclose(dense(model.B), B, rtol=1e-12, atol=0)


def test_ten_thousand_section_ladder_compiles_without_a_dense_matrix():
    n = 10_000
    ckt = netc.parse(rc_ladder(n))
    tracemalloc.start()
    try:
        model = netc.compile(ckt, outputs=[f"v(n{n})"])  # the default method picks the sparse path
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert model.shape == (n, 1, 1)
    assert all(sp.issparse(m) for m in (model.A, model.B, model.C, model.D))
    assert peak < 100e6, f"peak {peak / 1e6:.0f} MB: a dense {n} x {n} array is 800 MB"  # measured ~tens of MB
    A, _ = rc_closed_form(n)
    assert_sparse_equal(model.A, A)
    # the slowest mode of the ladder: A's eigenvalue nearest 0 is -(2 - 2 cos(pi/(2n + 1)))/(RC)
    s = 1j * 1e-3 / (R * C)
    response = model_response(model.A, model.B, model.C, model.D, s)
    assert np.isfinite(response).all() and abs(response[0, 0]) <= 1.0 + 1e-9


@pytest.mark.parametrize("n", [1, 1000])
def test_a_picofarad_capacitor_in_parallel_with_the_last_one_keeps_the_ladder_sparse_and_exact(n):
    # issue 16 item 7: the loop Cx || C_n was refused by the exact solve ("a diagonal block is numerically
    # singular": its relation row held 1 next to picofarads) and the ladder fell to the dense reduction
    model = compile_model(netc.parse(rlc_ladder(n, **ON_CHIP)), outputs=[f"v(n{n})"], method="sparse")
    assert model.states == tuple(name for k in range(1, n + 1) for name in (f"i_L{k}", f"v_C{k}"))
    assert [(e.element, e.reason) for e in model.eliminated] == [("Cx", f"in a loop with C{n}")]
    A, B = rlc_closed_form(n, **ON_CHIP)
    assert_sparse_equal(model.A, A)
    np.testing.assert_allclose(dense(model.B), B, rtol=1e-12, atol=0)


def test_ten_thousand_sections_with_a_parallel_capacitor_compile_sparse_in_linear_memory():
    n = 10_000
    ckt = netc.parse(rlc_ladder(n, **ON_CHIP))
    tracemalloc.start()
    try:
        model = netc.compile(ckt, outputs=[f"v(n{n})"])
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert model.shape == (2 * n, 1, 1) and sp.issparse(model.A)
    assert peak < 200e6, f"peak {peak / 1e6:.0f} MB: a dense {2 * n} x {2 * n} array is 3.2 GB"
    assert_sparse_equal(model.A, rlc_closed_form(n, **ON_CHIP)[0])


def test_a_ring_that_couples_every_node_voltage_stays_on_the_exact_path():
    # caizj__bus32seg16.sp closes its lines into a ring: its capacitors fix only differences of node
    # voltages, the ring's resistors their common level, so node voltages and capacitor currents form one
    # diagonal block of 2 n - 1 unknowns (here 2099, beyond the 2000 the solve used to allow)
    n = 1050
    lines = [f"ring of {n}", "I1 0 p1 DC 0 AC 1", "R0 p1 0 1k"]
    lines += [f"R{k} p{k} p{k % n + 1} 100" for k in range(1, n + 1)]
    lines += [f"C{k} p{k} p{k + 1} 1n" for k in range(1, n)]
    model = compile_model(netc.parse("\n".join([*lines, ".end", ""])), outputs=[f"v(p{n // 2})"], method="sparse")
    assert model.states == tuple(f"v_C{k}" for k in range(1, n))
    A, B, C, D = (dense(m) for m in (model.A, model.B, model.C, model.D))  # A is dense: every state couples
    E, G, b, c = (model.descriptor.E, model.descriptor.A, model.descriptor.B, model.descriptor.C)
    for s in (2e3j, 1e5 + 3e5j):
        x = spla.spsolve(sp.csc_array(s * E - G, dtype=complex), b.toarray().astype(complex).ravel())
        reference = (c @ x)[0]
        got = (C @ np.linalg.solve(s * np.eye(n - 1) - A, B) + D)[0, 0]
        assert abs(got - reference) <= 1e-9 * abs(reference), s


def test_large_bridged_ladder_keeps_its_input_shift_sparse():
    n = 2000
    model = compile_model(netc.parse(rc_ladder(n, bridged=True)), outputs=[f"v(n{n})"], method="sparse")
    assert [e.element for e in model.eliminated] == ["C0"]
    assert model.input_shift is not None and sp.issparse(model.input_shift) and sp.issparse(model.A)


# ============================================================================ sparse = dense where both run


@pytest.mark.parametrize("n", [1, 2, 40])
def test_rc_ladder_sparse_equals_dense(n):
    _same(rc_ladder(n), [f"v(n{n})", "v(n1)", "i(R1)", f"i(C{n})"])


@pytest.mark.parametrize("n", [1, 25])
def test_rlc_ladder_sparse_equals_dense(n):
    _same(rlc_ladder(n), [f"v(n{n})", "i(L1)", f"v(m{n})", "i(RL)"])


@pytest.mark.parametrize("n", [1, 12])
def test_on_chip_ladder_with_a_parallel_capacitor_sparse_equals_dense(n):
    _same(rlc_ladder(n, **ON_CHIP), [f"v(n{n})", "i(L1)", "i(Cx)", "i(RL)"])


@pytest.mark.parametrize("n", [1, 20])
def test_bridged_ladder_sparse_equals_dense_including_the_shift(n):
    _same(rc_ladder(n, bridged=True), [f"v(n{n})", "v(n1)", "i(R1)"])


def _same(text: str, outputs: list[str]) -> None:
    ckt = netc.parse(text)
    first = compile_model(ckt, outputs=outputs, method="dense")
    second = compile_model(ckt, outputs=outputs, method="sparse")
    assert first.states == second.states
    assert [e.element for e in first.eliminated] == [e.element for e in second.eliminated]
    for name in "ABCD":
        a, b = dense(getattr(first, name)), dense(getattr(second, name))
        np.testing.assert_allclose(b, a, rtol=1e-9, atol=1e-9 * max(np.abs(a).max(initial=0), 1e-300), err_msg=name)
    if first.input_shift is None:
        assert second.input_shift is None
    else:
        np.testing.assert_allclose(dense(second.input_shift), dense(first.input_shift), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(second.x0, first.x0)


def test_the_closed_forms_are_right_for_a_small_ladder():
    # The closed forms themselves, against the dense reduction at n = 3 (so that a wrong formula
    # cannot make the large-ladder tests pass or fail for the wrong reason).
    for text, closed in ((rc_ladder(3), rc_closed_form(3)), (rlc_ladder(3), rlc_closed_form(3))):
        model = compile_model(netc.parse(text), outputs=["v(n3)"], method="dense")
        np.testing.assert_allclose(dense(model.A), closed[0].toarray(), rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(dense(model.B), closed[1], rtol=1e-12, atol=1e-9)


def test_dense_method_agrees_with_the_mna_solve_on_a_capacitor_loop_circuit():
    # The default (sparse) path is exact here; method="dense" must be too.
    from tests.compiler.test_properties import descriptor_response

    ckt = netc.parse("""dense method, capacitor loop
R5 1 2 1000
V1 2 0 DC 0.0 AC 1.0
C1 2 0 2e-08
C3 4 1 1e-08
L1 5 n1 1e-05
L2 n1 4 0.01
R6 5 1 1000
C5 2 5 1e-07
R7 5 n2 20000
C6 n2 1 1e-06
L3 1 3 0.0001
C7 3 5 6.7e-09
.end
""")
    outputs = [f"v({n})" for n in ckt.nodes]
    for method in ("auto", "dense"):
        model = compile_model(ckt, outputs=outputs, method=method)
        for s in (300 + 200j, 3e3 + 1e3j, 3e4 - 2e4j, 1e5j):
            reference = descriptor_response(model.descriptor, s)[0]
            got = model_response(model.A, model.B, model.C, model.D, s)
            assert np.abs(got - reference).max() <= 1e-9 * np.abs(reference).max(), (method, s)
