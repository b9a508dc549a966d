"""PRIMA: moments matched at the expansion point, responses against closed forms, exactness, passivity.

References are independent of netc: the chain-matrix product of an RC ladder
(:func:`tests.mor.netlists.ladder_response`) and the textbook dense MNA of
:mod:`tests.support.dense_mna`, whose moments about s0 are computed here by
plain dense solves.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import netc
from netc.compiler.mor.multipoint import expansion
from netc.compiler.mor.pencil import factor
from netc.compiler.mor.prima import prima
from netc.compiler.mor.response import frequency_response
from netc.compiler.mor.system import mna_system
from tests.mor.netlists import ladder_response, rc_ladder, rlc_line
from tests.support import dense_mna
from tests.support.circuits import circuits, generate


def _splu_response(system, freqs):
    """(C + sF)(sE - A)^-1 B + D by scipy's sparse LU at each frequency, written out here (one input and output)."""
    import scipy.sparse.linalg as spla

    out = []
    for f in freqs:
        s = 2j * np.pi * f
        x = spla.splu((s * system.E - system.A).tocsc()).solve(system.B.astype(complex))
        out.append((system.C @ x + s * (system.F @ x) + system.D)[0, 0])
    return np.array(out)


def _dense_moments(parts, output: str, s0: float, count: int) -> np.ndarray:
    """m_k of H(s) = sum m_k (s - s0)^k for the MNA pencil (G + s C) x = b: m_k = c^T (-K)^k (G + s0 C)^-1 b, K = (G + s0 C)^-1 C."""
    mna = dense_mna.pencil(parts)
    row = np.zeros(len(mna.unknowns))
    row[mna.index(output)] = 1.0
    shifted = mna.G + s0 * mna.C
    x = np.linalg.solve(shifted, mna.b)
    moments = []
    for _ in range(count):
        moments.append(row @ x)
        x = -np.linalg.solve(shifted, mna.C @ x)
    return np.array(moments).real


def _model_moments(A, B, C, D, s0: float, count: int) -> np.ndarray:
    """m_k of Hr(s) = Cr (s I - Ar)^-1 Br + Dr about s0: (-1)^k Cr (s0 I - Ar)^-(k+1) Br, plus Dr for k = 0."""
    inverse = np.linalg.inv(s0 * np.eye(A.shape[0]) - A)
    moments, x = [], inverse @ B
    for k in range(count):
        moments.append((-1) ** k * (C @ x)[0, 0] + (D[0, 0] if k == 0 else 0.0))
        x = inverse @ x
    return np.array(moments)


@pytest.mark.parametrize("seed", range(8))
def test_the_first_moments_at_dc_are_the_full_models(seed):
    circuit = generate(seed, n_nodes=6, kinds=("R", "C", "L", "V"))
    order, count = 4, 6
    tau = circuit.time_scale  # moments grow like tau^k: compare them as m_k / tau^k
    normal = tau ** -np.arange(count)
    # the node the source reaches the most, so that the moments are not all zero
    output = max(
        (f"v({n})" for n in circuit.nodes),
        key=lambda o: np.abs(_dense_moments(circuit.parts, o, 0.0, count) * normal).max(),
    )
    reduction = netc.reduce(
        netc.parse(circuit.text), order=order, method="prima", inputs=[circuit.input], outputs=[output]
    )
    assert reduction.expansion_points == (0.0,)
    full = _dense_moments(circuit.parts, output, 0.0, count) * normal
    reduced = _model_moments(*reduction.model.dense(), 0.0, count) * normal
    # one input: q states match q moments (PRIMA's one-sided projection)
    np.testing.assert_allclose(reduced[:order], full[:order], rtol=0, atol=1e-8 * np.abs(full).max())


@pytest.mark.parametrize("seed", range(4))
def test_the_first_moments_at_a_real_expansion_point_are_the_full_models(seed):
    circuit = generate(seed, n_nodes=5, kinds=("R", "C", "L", "V"))
    s0 = 1 / circuit.time_scale
    output = f"v({circuit.nodes[-1]})"
    ckt = netc.parse(circuit.text)
    system = mna_system(ckt, netc.descriptor(ckt, outputs=[output]), [circuit.input])
    basis = prima(system, 3, points=(s0,), pencils={})
    assert basis.points == (s0,)
    model = basis.model(3)
    reduced = _model_moments(model.A, model.B, model.C, model.D, s0, 3)
    full = _dense_moments(circuit.parts, output, s0, 3)
    normal = circuit.time_scale ** -np.arange(3)
    np.testing.assert_allclose(reduced * normal, full * normal, rtol=0, atol=1e-8 * np.abs(full * normal).max())


def test_a_10000_section_ladder_to_30_states_matches_the_chain_matrix_from_dc_to_100_times_its_pole():
    sections = 10_000
    reduction = netc.reduce(netc.parse(rc_ladder(sections)), order=30)
    assert reduction.method == "prima" and reduction.model.shape == (30, 1, 1)
    # the slowest pole of a uniform RC ladder open at its end: (2 sin(pi / (2 (2 N + 1))))^2 / RC
    pole = (2 * np.sin(np.pi / (2 * (2 * sections + 1)))) ** 2 / (1e3 * 1e-9)
    assert abs(reduction.grid.dominant) == pytest.approx(pole, rel=1e-6)
    f = np.concatenate([[0.0], np.geomspace(pole / 2 / np.pi / 1e3, 100 * pole / 2 / np.pi, 200)])
    A, B, C, D = reduction.model.dense()
    reduced = frequency_response(A, B, C, D, 2j * np.pi * f)[:, 0, 0]
    full = ladder_response(sections, f)
    assert np.abs(reduced - full).max() / np.abs(full).max() < 1e-6
    assert reduction.error < 1e-6
    assert reduction.passivity.passive and reduction.passivity.certified


@pytest.mark.parametrize("seed", range(6))
def test_with_as_many_states_as_the_circuit_the_model_is_reproduced(seed):
    circuit = generate(seed, n_nodes=4, kinds=("R", "C", "L", "V"))
    n = circuit.expected_order
    output = f"v({circuit.nodes[0]})"
    reduction = netc.reduce(
        netc.parse(circuit.text), order=n + 3, method="prima", inputs=[circuit.input], outputs=[output]
    )
    assert reduction.exact and reduction.model.shape[0] <= n
    f = np.geomspace(1e-3, 1e3, 25) / circuit.time_scale
    full = dense_mna.ac_response(circuit.parts, f, [output])[output]
    A, B, C, D = reduction.model.dense()
    reduced = frequency_response(A, B, C, D, 2j * np.pi * f)[:, 0, 0]
    assert np.abs(reduced - full).max() <= 1e-8 * np.abs(full).max()


def _port_circuit(circuit) -> tuple[str, str]:
    """The circuit's current source I1 and the voltage across it, the port output v(b, a) of ``I1 a b``."""
    source = next(p for p in circuit.parts if p.kind == "I")
    a, b = source.nodes
    return source.name, f"v({b},{a})" if a != "0" else f"v({b})"


@settings(max_examples=25)
@given(circuit=circuits(min_nodes=2, max_nodes=6, kinds=("R", "C", "L", "K", "I")), order=st.integers(1, 8))
def test_prima_keeps_random_rlc_circuits_passive_at_their_port(circuit, order):
    source, port = _port_circuit(circuit)
    reduction = netc.reduce(netc.parse(circuit.text), order=order, method="prima", inputs=[source], outputs=[port])
    A, B, C, D = reduction.model.dense()
    # positive real: stable, and Re Z(jw) >= 0 (one port) on a wide grid of its own
    poles = np.linalg.eigvals(A)
    scale = np.abs(poles).max(initial=1.0)
    assert poles.real.max(initial=-1.0) <= 1e-9 * scale
    w = np.geomspace(1e-4, 1e4, 400) / circuit.time_scale
    Z = frequency_response(A, B, C, D, 1j * w)[:, 0, 0]
    assert Z.real.min() >= -1e-9 * np.abs(Z).max()
    assert reduction.passivity.passive and reduction.passivity.certified


def test_an_rlc_line_stays_passive_and_stable_whatever_the_outputs():
    reduction = netc.reduce(netc.parse(rlc_line(200)), order=20)
    assert reduction.passivity.passive and reduction.passivity.certified
    A = reduction.model.A
    assert np.linalg.eigvalsh(A + A.T).max() <= 1e-9 * np.abs(A).max()  # dissipative with storage |z|^2 / 2


def test_a_voltage_source_port_is_positive_real_as_the_current_it_delivers():
    # the ladder's input admittance: the source delivers -i(V1), so -H is positive real
    reduction = netc.reduce(netc.parse(rc_ladder(300)), order=6, outputs=["i(V1)"])
    assert reduction.passivity.passive and reduction.passivity.positive_real is not None
    A, B, C, D = reduction.model.dense()
    Y = -frequency_response(A, B, C, D, 1j * np.geomspace(1e2, 1e9, 300))[:, 0, 0]
    assert Y.real.min() >= -1e-9 * np.abs(Y).max()


def test_a_singular_dc_matrix_expands_as_low_as_the_pencil_allows_and_leaves_dc_off_the_grid():
    # I1 charges the ladder with no resistive path to ground: a pole at s = 0, so no expansion (or grid point) there;
    # expanding at the circuit's rate, 2 / RC, instead of near 0 missed the slow response entirely (error 1.0)
    text = rc_ladder(2000, source="I1 0 n0 AC 1\nC0 n0 0 1n")
    reduction = netc.reduce(netc.parse(text), order=20, method="prima")
    (s0,) = reduction.expansion_points
    assert 0 < s0 < 1e-6 * 2 / (1e3 * 1e-9)
    assert reduction.grid.omega.min() > 0
    # the slowest pole besides the origin: a path of n = 2001 equal capacitors, (2 sin(pi / (2 n)))^2 / RC
    assert abs(reduction.grid.dominant) == pytest.approx((2 * np.sin(np.pi / 4002)) ** 2 / 1e-6, rel=1e-6)
    assert reduction.error < 1e-8


def test_a_band_spreads_expansion_points_across_it_real_for_rc_imaginary_with_inductors():
    # the first points are 0 and 2 pi f geometrically over the band (j 2 pi f with inductors); the others were
    # added where the error was largest, so they are grid frequencies in the band
    rc = netc.reduce(netc.parse(rc_ladder(100)), order=12, band=(0.0, 1e6))
    points = np.array(rc.expansion_points, dtype=complex)
    assert points[0] == 0 and np.all(points.imag == 0)
    np.testing.assert_allclose(points[1:3].real, 2 * np.pi * np.array([1e4, 1e6]))
    assert set(np.round(points[3:].real / (2 * np.pi), 6)) <= set(np.round(rc.grid.freq, 6))
    assert rc.grid.freq.max() == pytest.approx(1e6) and rc.grid.freq[0] == 0.0
    rlc = netc.reduce(netc.parse(rlc_line(100)), order=40, band=(0.0, 1e6))
    points = np.array(rlc.expansion_points, dtype=complex)
    np.testing.assert_allclose(points[1:3], 2j * np.pi * np.array([1e4, 1e6]))
    assert np.all(points[3:].real == 0) and np.all(np.abs(points[3:].imag) <= 2 * np.pi * 1e6)


def test_points_where_the_error_is_largest_bring_a_line_within_reach():
    # 300 sections of a lossy LC line over 0-300 kHz: the first points leave its middle unmatched
    circuit = netc.parse(rlc_line(300))
    band = (0.0, 3e5)
    reduction = netc.reduce(circuit, order=40, band=band)
    system = mna_system(circuit, netc.descriptor(circuit))
    start = expansion(system, columns=80, band=band, dc=factor(system.E, system.A, 0.0))
    first = start.basis().model(40)
    A, B, C, D = reduction.model.dense()
    f = reduction.grid.freq
    full = _splu_response(system, f)
    error = lambda M: np.abs(frequency_response(*M, 2j * np.pi * f)[:, 0, 0] - full).max() / np.abs(full).max()  # noqa: E731
    assert len(reduction.expansion_points) > len(start.points)
    assert error((A, B, C, D)) < 0.1 * error((first.A, first.B, first.C, first.D))
    assert error((A, B, C, D)) == pytest.approx(reduction.error, rel=1e-6)


@pytest.mark.parametrize("seed", range(4))
def test_the_response_at_an_imaginary_expansion_point_and_its_slope_are_the_full_models(seed):
    circuit = generate(seed, n_nodes=5, kinds=("R", "C", "L", "V"))
    w0 = 1 / circuit.time_scale
    output = f"v({circuit.nodes[-1]})"
    ckt = netc.parse(circuit.text)
    system = mna_system(ckt, netc.descriptor(ckt, outputs=[output]), [circuit.input])
    model = prima(system, 4, points=(1j * w0,), pencils={}).model(4)  # two complex vectors: two moments
    f = w0 / (2 * np.pi) * np.array([1.0, 1.0 - 1e-4, 1.0 + 1e-4, -1.0])  # -w0: the conjugate point
    full = dense_mna.ac_response(circuit.parts, f, [output])[output]
    reduced = frequency_response(model.A, model.B, model.C, model.D, 2j * np.pi * f)[:, 0, 0]
    scale = np.abs(full).max()
    assert np.abs(reduced[[0, 3]] - full[[0, 3]]).max() <= 1e-9 * scale  # H at j w0 and -j w0
    slope = lambda h: (h[2] - h[1]) / (2e-4 * w0)  # noqa: E731 - central difference, error ~ (1e-4)^2
    assert abs(slope(reduced) - slope(full)) <= 1e-6 * abs(slope(full)) + 1e-9 * scale / w0
