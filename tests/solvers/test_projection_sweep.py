"""The projection sweep of ``netc.solvers.ac`` (``netc.solvers.projection_sweep``) against direct solves and ngspice.

The reference is an independent direct solve: scipy's ``spsolve`` of the
uncondensed descriptor's (sE - A) X = B U at each frequency, Y = (C + sF) X
+ D U, with no ordering, condensation or projection. The sweep promises an
error of about 1e-10 of each output's magnitude, and of 1e-18 of its peak
over the band for points more than 160 dB below it; the tests allow 1e-8
relative (and 1e-16 of the peak below that).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import netc
from bench.shapes import random_network, rc_mesh
from netc.compiler import build_descriptor
from netc.netlist.diagnostics import CircuitError
from netc.solvers import ac as _ac_module
from netc.solvers import projection_sweep as projection
from netc.solvers import sweep_frequencies
from netc.solvers.ac import ac
from tests.support import ngspice

#: the factorization cost (in solves) from which ``ac`` takes the sweep
_SWEEP_FACTOR_COST = _ac_module._SWEEP_FACTOR_COST


def direct(desc, freqs) -> dict[str, np.ndarray]:
    """Y = (C + sF) X + D U with (sE - A) X = B U solved by spsolve at each frequency (the reference)."""
    U = desc.ac_inputs()
    E, A = sp.csc_array(desc.E), sp.csc_array(desc.A)
    b = np.asarray(desc.B @ U, dtype=complex)
    C, F, D = sp.csr_array(desc.C), sp.csr_array(desc.F), sp.csr_array(desc.D)
    Y = np.empty((len(desc.outputs), len(freqs)), dtype=complex)
    for k, f in enumerate(freqs):
        s = 2j * np.pi * f
        x = spla.spsolve(sp.csc_array(s * E - A), b)
        Y[:, k] = C @ x + s * (F @ x) + D @ U
    return {name: Y[i] for i, name in enumerate(desc.outputs)}


@pytest.fixture(autouse=True)
def small_systems_too(monkeypatch):
    """The sweep serves systems of 2000 unknowns or more whose factorizations cost many solves (meshes, not
    sparse random networks); these tests hold it to its answers on the others too."""
    monkeypatch.setattr(_ac_module, "_SWEEP_SIZE", 80)
    monkeypatch.setattr(_ac_module, "_SWEEP_FACTOR_COST", 0.0)


@pytest.fixture
def sweeps(monkeypatch):
    """The ``Sweep`` results of every projection sweep run while the test runs."""
    seen = []
    original = projection.projected_sweep

    def recording(*args, **kwargs):
        result = original(*args, **kwargs)
        seen.append(result)
        return result

    monkeypatch.setattr(_ac_module, "projected_sweep", recording)
    return seen


def _compare(text: str, outputs, freqs, *, relative=1e-8, floor=1e-8):
    desc = build_descriptor(netc.parse(text), outputs=outputs)
    _, ours = ac(desc, freqs)
    reference = direct(desc, freqs)
    for name in outputs:
        size = np.abs(reference[name])
        scale = np.maximum(size, floor * size.max())
        error = np.abs(ours[name] - reference[name]) / scale
        assert error.max() <= relative, (name, float(error.max()), freqs[int(np.argmax(error))])
    return ours, reference


def test_a_mesh_is_solved_from_few_factorizations_to_the_direct_solution(sweeps):
    freqs = sweep_frequencies("dec", 20, 1e3, 1e9)
    _compare(rc_mesh(14, source="DC 0 AC 1"), ["v(x13_13)"], freqs)
    assert len(sweeps) == 1 and sweeps[0].pending.size == 0
    assert sweeps[0].shifts.size <= freqs.size // 4


def test_a_50_by_50_mesh_takes_the_sweep_by_default(sweeps, monkeypatch):
    monkeypatch.setattr(_ac_module, "_SWEEP_SIZE", 2000)
    monkeypatch.setattr(_ac_module, "_SWEEP_FACTOR_COST", _SWEEP_FACTOR_COST)
    freqs = sweep_frequencies("dec", 10, 1e3, 1e8)
    _compare(rc_mesh(50, source="DC 0 AC 1"), ["v(x49_49)"], freqs)
    assert len(sweeps) == 1 and sweeps[0].shifts.size <= freqs.size // 4


def test_accepted_points_of_a_50_by_50_mesh_keep_1e_10_of_the_output_against_a_lu_per_frequency(sweeps, monkeypatch):
    """The promise itself: 1e-10 of each output (of 1e-8 of its peak below that), not the tests' 1e-8.

    Past 50 MHz the far corner is 1e-14 to 1e-17 of its peak; judged by the
    series of its changes alone, a point there was accepted 3.7 times past
    the promise. The dual-weighted residual (the adjoint at the shift times
    the correction's residual) estimates that error too.
    """
    monkeypatch.setattr(_ac_module, "_SWEEP_SIZE", 2000)
    desc = build_descriptor(netc.parse(rc_mesh(50, source="DC 0 AC 1")), outputs=["v(x49_49)"])
    freqs = sweep_frequencies("dec", 20, 1e3, 1e8)
    ours = ac(desc, freqs)[1]["v(x49_49)"]
    assert len(sweeps) == 1 and sweeps[0].pending.size < freqs.size // 2
    monkeypatch.setattr(_ac_module, "_SWEEP_POINTS", 10**9)  # the reference: a pivoting LU per frequency
    reference = ac(desc, freqs)[1]["v(x49_49)"]
    assert len(sweeps) == 1
    size = np.abs(reference)
    error = np.abs(ours - reference) / np.maximum(size, 1e-8 * size.max())
    assert error.max() <= 1e-10, (float(error.max()), freqs[int(np.argmax(error))])


def test_a_large_random_network_is_factored_per_frequency_by_default(sweeps, monkeypatch):
    """2200 unknowns and 41 points, enough for a sweep by size, but its factors cost about 8 solves: LU per point."""
    monkeypatch.setattr(_ac_module, "_SWEEP_SIZE", 2000)
    monkeypatch.setattr(_ac_module, "_SWEEP_FACTOR_COST", _SWEEP_FACTOR_COST)
    desc = build_descriptor(netc.parse(random_network(1100, source="DC 0 AC 1", seed=6)), outputs=["v(k1099)"])
    assert desc.size >= 2000
    freqs = sweep_frequencies("dec", 10, 1e6, 1e10)
    ours = ac(desc, freqs)[1]["v(k1099)"]
    assert not sweeps
    reference = direct(desc, freqs)["v(k1099)"]
    np.testing.assert_allclose(ours, reference, rtol=1e-10, atol=1e-10 * np.abs(reference).max())


def _fill_cost(pattern: np.ndarray) -> float:
    from netc.solvers.ordering import permuted

    pencil = permuted(np.arange(pattern.shape[0]), sp.csr_array(pattern), sp.csr_array(pattern))
    return _ac_module._fill_order(pencil.E, pencil.A).cost


def test_the_factorization_cost_of_a_path_and_of_a_dense_pattern():
    """Multiply-adds of a factorization over those of a solve, against closed forms.

    A path of n unknowns factors without fill in any minimum-degree order:
    each of n - 1 pivots has one entry below it and two in its row of U
    (itself and one), and L and U hold 2n - 1 entries each: (n - 1)/(2n - 1).
    A dense n x n pattern: the k-th pivot has n - 1 - k entries below it and
    n - k in its row, sum (n - 1) n (n + 1) / 3, over n (n + 1): (n - 1)/3.
    """
    n = 40
    path = np.eye(n) + np.eye(n, k=1) + np.eye(n, k=-1)
    assert _fill_cost(path) == pytest.approx((n - 1) / (2 * n - 1), rel=1e-12)
    assert _fill_cost(np.ones((n, n))) == pytest.approx((n - 1) / 3, rel=1e-12)


def test_a_small_system_is_factored_per_frequency(sweeps, monkeypatch):
    monkeypatch.setattr(_ac_module, "_SWEEP_SIZE", 2000)
    _compare(rc_mesh(14, source="DC 0 AC 1"), ["v(x13_13)"], sweep_frequencies("dec", 20, 1e3, 1e9))
    assert not sweeps


def test_a_random_rlc_network_with_controlled_sources(sweeps):
    freqs = sweep_frequencies("dec", 25, 1e5, 1e10)
    _compare(random_network(150, source="DC 0 AC 1", seed=3), ["v(k149)", "v(k75)"], freqs)
    assert sweeps


def test_several_outputs_of_every_kind(sweeps):
    """Node voltages, a difference, a source current and a capacitor current (whose row of F is not zero)."""
    text = rc_mesh(12, source="DC 0 AC 1")
    outputs = ["v(x11_11)", "v(x0_5)", "v(x3_3,x6_6)", "i(V1)", "i(C5_5)"]
    _compare(text, outputs, sweep_frequencies("dec", 15, 1e4, 1e9))
    assert sweeps and sweeps[0].Y.shape[0] >= 4


def _resonant_grid(side: int, *, seed: int) -> str:
    """A grid (about 1 Ohm links, 1 nF at every node) driven at a corner, coupled through 2 kOhm to four LC tanks.

    The tanks (1 nF with 1, 2, 3 and 5 uH: 5.0, 3.6, 2.9 and 2.3 MHz) ring
    with a quality of about 60 to 90: sharp, separate peaks.
    """
    rng = np.random.default_rng(seed)
    cards = ["resonant grid", "I1 0 x0_0 DC 0 AC 1", "Rload x0_0 0 100k"]
    for i in range(side):
        for j in range(side):
            node = f"x{i}_{j}"
            cards.append(f"C{i}_{j} {node} 0 1n")
            if j + 1 < side:
                cards.append(f"Rh{i}_{j} {node} x{i}_{j + 1} {rng.uniform(0.5, 2):.4g}")
            if i + 1 < side:
                cards.append(f"Rv{i}_{j} {node} x{i + 1}_{j} {rng.uniform(0.5, 2):.4g}")
    corners = [(0, side - 1), (side - 1, 0), (side // 2, side // 2), (side - 1, side - 1)]
    for k, ((i, j), inductance) in enumerate(zip(corners, ["1u", "2u", "3u", "5u"])):
        cards += [f"Rt{k} x{i}_{j} t{k} 2k", f"Lt{k} t{k} 0 {inductance}", f"Ct{k} t{k} 0 1n"]
    return "\n".join(cards) + "\n"


def test_a_resonant_high_q_network_gets_shifts_at_its_peaks(sweeps):
    freqs = sweep_frequencies("lin", 400, 1e6, 8e6)
    ours, reference = _compare(_resonant_grid(10, seed=5), ["v(t0)", "v(t3)", "v(x9_9)"], freqs)
    size = np.abs(reference["v(t0)"])
    assert size.max() > 20 * np.median(size)  # the peak is sharp
    assert sweeps and sweeps[0].shifts.size < freqs.size // 4


def _spread_mesh(side: int, seed: int) -> str:
    """An RC mesh whose resistors and capacitors spread over 1e+-6 of their nominal values."""
    rng = np.random.default_rng(seed)
    cards = ["spread mesh", "V1 in 0 DC 0 AC 1", "Rin in x0_0 1k"]
    for i in range(side):
        for j in range(side):
            node = f"x{i}_{j}"
            cards.append(f"C{i}_{j} {node} 0 {1e-9 * 10 ** rng.uniform(-6, 6):.4g}")
            if j + 1 < side:
                cards.append(f"Rh{i}_{j} {node} x{i}_{j + 1} {1e3 * 10 ** rng.uniform(-6, 6):.4g}")
            if i + 1 < side:
                cards.append(f"Rv{i}_{j} {node} x{i + 1}_{j} {1e3 * 10 ** rng.uniform(-6, 6):.4g}")
    return "\n".join(cards) + "\n"


def test_an_ill_conditioned_mesh_values_spread_1e6_either_way(sweeps):
    _compare(_spread_mesh(12, seed=2), ["v(x11_11)", "v(x6_6)"], sweep_frequencies("dec", 20, 1e-2, 1e9))
    assert sweeps and sweeps[0].pending.size < sweeps[0].Y.shape[1]


def test_a_complex_excitation_and_the_dc_point(sweeps):
    """Two sources with AC phases (complex b), on a linear sweep that starts at 0 Hz (s = 0)."""
    text = rc_mesh(12, source="DC 0 AC 1 30", analyses=["I2 0 x11_0 DC 0 AC 1m -75"])
    _compare(text, ["v(x11_11)", "v(x5_5)"], sweep_frequencies("lin", 60, 0.0, 5e7))
    assert sweeps and sweeps[0].pending.size == 0


def test_when_the_projection_cannot_converge_the_rest_is_factored_per_frequency(sweeps):
    """A long random network over a wide band with few points: the shift budget runs out, the LU takes the rest."""
    freqs = sweep_frequencies("dec", 3, 1e5, 1e10)
    _compare(random_network(400, source="DC 0 AC 1", seed=8), ["v(k399)"], freqs)
    assert sweeps and sweeps[0].pending.size > 0


def test_the_sweep_is_deterministic():
    desc = build_descriptor(netc.parse(random_network(150, source="DC 0 AC 1", seed=4)), outputs=["v(k149)"])
    freqs = sweep_frequencies("dec", 20, 1e5, 1e10)
    first, second = ac(desc, freqs)[1]["v(k149)"], ac(desc, freqs)[1]["v(k149)"]
    assert np.array_equal(first, second)


def test_a_singular_pencil_still_names_what_is_undetermined():
    """A node whose resistor to ground a VCCS of -1/R cancels: (sE - A) is singular at every frequency."""
    text = rc_mesh(12, source="DC 0 AC 1", analyses=["Rz lonely 0 1k", "Gz lonely 0 lonely 0 -1m"])
    desc = build_descriptor(netc.parse(text), outputs=["v(x11_11)", "v(lonely)"])
    with pytest.raises(CircuitError, match="lonely"):
        ac(desc, sweep_frequencies("dec", 10, 1e3, 1e8))


@pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
def test_a_mesh_agrees_with_ngspice(sweeps):
    text = rc_mesh(12, source="DC 0 AC 1")
    sweep = ("dec", 20, 1e3, 1e9)
    freqs, reference = ngspice.run_ac(text, ["v(x11_11)"], sweep)
    ours = netc.ac(netc.parse(text), sweep_frequencies(*sweep), outputs=["v(x11_11)"])[1]["v(x11_11)"]
    size = np.abs(reference["v(x11_11)"])
    shown = size >= 1e-12 * size.max()
    assert np.max(np.abs(ours - reference["v(x11_11)"])[shown] / size[shown]) <= 1e-6
    assert sweeps


@settings(
    max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture]
)
@given(
    seed=st.integers(0, 2**31 - 1),
    nodes=st.integers(90, 180),
    start=st.floats(2.0, 7.0),
    decades=st.floats(1.0, 4.0),
    points=st.integers(4, 30),
)
def test_random_networks_and_bands_match_the_direct_solve(seed, nodes, start, decades, points):
    freqs = sweep_frequencies("dec", points, 10**start, 10 ** (start + decades))
    _compare(random_network(nodes, source="DC 0 AC 1", seed=seed), [f"v(k{nodes - 1})", "v(k1)"], freqs)
