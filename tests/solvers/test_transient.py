"""Transient responses against closed forms: the exact hold, the Radau IIA stepper, grids, initial states."""

import math

import numpy as np
import pytest

import netc
from netc.netlist.diagnostics import CircuitError
from netc.netlist.elements import VoltageSource
from netc.netlist.waveforms import PiecewiseLinear, Pulse, Sine
from netc.solvers.timegrid import output_grid
from netc.solvers.transient import transient
from tests.solvers.handmade import Network, rlc_ladder, state_space


def test_grid_is_tstart_plus_k_tstep_with_tstop_appended_like_ngspice_interp():
    # ngspice .options interp, .tran 0.3m 1m: 0 0.3m 0.6m 0.9m 1m
    np.testing.assert_allclose(output_grid(0.3e-3, 1e-3), [0, 0.3e-3, 0.6e-3, 0.9e-3, 1e-3])
    np.testing.assert_allclose(output_grid(1e-3, 3e-3, 1e-3), [1e-3, 2e-3, 3e-3])
    grid = output_grid(0.1, 1.0)  # 10 steps of a float 0.1 land on 1.0, not 0.99999...
    assert grid.size == 11 and grid[-1] == 1.0


@pytest.mark.parametrize("args", [(0, 1), (1e-3, 0), (1e-3, 1e-3, 1e-3), (1e-12, 1e3)])
def test_impossible_grids_are_circuit_errors(args):
    with pytest.raises(CircuitError):
        output_grid(*args)


def rc(waveform, *, ic=None):
    text = f"rc\nV1 1 0 {waveform}\nR1 1 2 1k\nC1 2 0 1u{'' if ic is None else f' IC={ic}'}\n"
    return netc.parse(text)


def test_rc_step_is_one_minus_exp_on_the_exact_path():
    # a 1 ns edge into tau = 1 ms; the exact response to the ramp-then-hold, written out
    t, y = transient(netc.compile(rc("PULSE(0 1 0 1n 1n 1 2)"), outputs=["v(2)"]), tstep=1e-4, tstop=5e-3)
    tau, tr = 1e-3, 1e-9
    expected = 1 - tau / tr * np.exp(-t / tau) * math.expm1(tr / tau)
    expected[0] = 0.0
    np.testing.assert_allclose(y["v(2)"], expected, atol=1e-12)


def test_rc_ramp_response_is_exact_between_the_corners():
    # PWL ramp 0 -> 1 V over 2 ms: v = t/T - (tau/T)(1 - e^{-t/tau}) for t < T
    t, y = transient(netc.compile(rc("PWL(0 0 2m 1)"), outputs=["v(2)"]), tstep=0.1e-3, tstop=2e-3)
    expected = t / 2e-3 - (1e-3 / 2e-3) * (1 - np.exp(-t / 1e-3))
    np.testing.assert_allclose(y["v(2)"], expected, atol=1e-14)


def test_series_rlc_with_an_initial_capacitor_voltage_rings_down_as_the_closed_form():
    # v_C(t) = V0 e^{-a t} (cos wd t + a/wd sin wd t), a = R/2L, wd = sqrt(1/LC - a^2)
    R, L, C, V0 = 20.0, 10e-3, 1e-6, 5.0
    ckt = netc.parse(f"rlc\nR1 1 2 {R}\nL1 2 3 {L}\nC1 3 0 {C} IC={V0}\nR2 1 0 1e-9\n")
    t, y = transient(netc.compile(ckt, outputs=["v(3)"]), tstep=1e-5, tstop=2e-3, uic=True)
    a = R / (2 * L)
    wd = math.sqrt(1 / (L * C) - a * a)
    expected = V0 * np.exp(-a * t) * (np.cos(wd * t) + a / wd * np.sin(wd * t))
    np.testing.assert_allclose(y["v(3)"], expected, atol=1e-9 * V0)


def test_without_uic_the_capacitor_ic_is_ignored_and_the_run_starts_from_the_operating_point():
    t, y = transient(netc.compile(rc("2", ic=1.0), outputs=["v(2)"]), tstep=1e-3, tstop=2e-3)
    np.testing.assert_allclose(y["v(2)"], 2.0)
    t, y = transient(netc.compile(rc("2", ic=1.0), outputs=["v(2)"]), tstep=1e-3, tstop=2e-3, uic=True)
    np.testing.assert_allclose(y["v(2)"], 2 - np.exp(-t / 1e-3), atol=1e-12)


def test_the_initial_operating_point_takes_the_waveform_at_t0_not_the_dc_value():
    # ngspice: with PULSE(1 2 ...), the transient starts from v = 1 even though DC says 5
    t, y = transient(netc.compile(rc("DC 5 PULSE(1 2 1 1m 1m 1 2)"), outputs=["v(2)"]), tstep=1e-3, tstop=3e-3)
    np.testing.assert_allclose(y["v(2)"], 1.0, atol=1e-12)


def test_node_ic_holds_the_node_for_the_initial_operating_point_only():
    # .ic v(2)=0.5 without uic: the OP holds v(2) at 0.5, then the capacitor charges to 1 from there
    ckt = rc("1")
    t, y = transient(netc.compile(ckt, outputs=["v(2)"]), tstep=1e-3, tstop=3e-3, node_ic={"2": 0.5})
    np.testing.assert_allclose(y["v(2)"], 1 - 0.5 * np.exp(-t / 1e-3), atol=1e-12)


def test_sine_input_through_an_rc_follows_the_closed_form_to_1e_9():
    # v' = (u - v)/tau, u = sin(w t): v = (sin wt - w tau cos wt + w tau e^{-t/tau}) / (1 + (w tau)^2)
    t, y = transient(netc.compile(rc("SIN(0 1 500)"), outputs=["v(2)"]), tstep=2e-5, tstop=6e-3)
    w, tau = 2 * math.pi * 500, 1e-3
    expected = (np.sin(w * t) - w * tau * np.cos(w * t) + w * tau * np.exp(-t / tau)) / (1 + (w * tau) ** 2)
    np.testing.assert_allclose(y["v(2)"], expected, atol=1e-9)


def test_second_order_step_response_of_the_notes_example():
    # y'' + 3y' + 2y = u (seed 002, example 2.3): y = 1/2 - e^{-t} + e^{-2t}/2
    source = VoltageSource("u", "in", "0", waveform=Pulse(0, 1, 0, 1e-12, 1e-12, 1e3, 2e3))
    model = state_space([[0, 1], [-2, -3]], [[0], [1]], [[1, 0]], [[0]], sources=(source,))
    t, y = transient(model, tstep=0.05, tstop=8.0)
    np.testing.assert_allclose(y["y1"], 0.5 - np.exp(-t) + 0.5 * np.exp(-2 * t), atol=1e-10)


def test_tstart_drops_the_early_points_but_integrates_from_zero():
    t, y = transient(netc.compile(rc("PULSE(0 1 0 1n 1n 1 2)"), outputs=["v(2)"]), tstep=1e-3, tstop=3e-3, tstart=2e-3)
    np.testing.assert_allclose(t, [2e-3, 3e-3])
    np.testing.assert_allclose(y["v(2)"], 1 - np.exp(-t / 1e-3), atol=1e-6)


@pytest.mark.parametrize(
    "waveform",
    [Pulse(0, 1, 1e-6, 1e-6, 1e-6, 5e-6, 20e-6), Sine(0, 1, 2e5), PiecewiseLinear((0, 2e-6, 6e-6), (0, 1, -0.5))],
    ids=["pulse", "sine", "pwl"],
)
def test_radau_on_a_ten_section_ladder_is_within_2e_3_of_full_scale_of_the_exact_hold(waveform):
    net = rlc_ladder(10, waveform=waveform)
    desc = net.descriptor(["v(n10)", "v(n3)"])
    model = netc_free_state_space(desc)
    t, exact = transient(model, tstep=1e-7, tstop=30e-6)
    t, stepped = transient(desc, tstep=1e-7, tstop=30e-6)
    for k, name in enumerate(desc.outputs):
        reference = exact[f"y{k + 1}"]
        assert np.abs(stepped[name] - reference).max() <= 2e-3 * np.abs(reference).max()


def netc_free_state_space(desc):
    """The ladder's exact state-space model: condense the descriptor, then E^-1 (dense; E is diagonal)."""
    from netc.solvers.condense import condense

    r = condense(desc)
    inverse = np.linalg.inv(r.E.toarray())
    return state_space(
        inverse @ r.A.toarray(), inverse @ r.B.toarray(), r.C.toarray(), r.D.toarray(), sources=desc.sources
    )


def test_a_descriptor_with_a_jump_restarts_with_backward_euler_and_stays_consistent():
    # a PWL step from 0 to 1 at 1 ms into an RC: v = 1 - e^{-(t - 1m)/tau} after the step
    net = Network().V("V1", "1", "0", waveform=PiecewiseLinear((0, 1e-3, 1e-3, 9e-3), (0, 0, 1, 1))).R("1", "2", 1e3)
    net.C("2", "0", 1e-6)
    t, y = transient(net.descriptor(["v(2)", "v(1)"]), tstep=1e-4, tstop=5e-3)
    expected = np.where(t > 1e-3, 1 - np.exp(-(t - 1e-3) / 1e-3), 0.0)
    np.testing.assert_allclose(y["v(2)"], expected, atol=2e-3)
    np.testing.assert_allclose(y["v(1)"], np.where(t > 1e-3, 1.0, 0.0), atol=1e-12)


def test_floating_nodes_stop_the_initial_operating_point_with_their_names():
    net = Network().V("V1", "1", "0", 1.0).C("1", "2", 1e-6).C("2", "0", 1e-6)
    with pytest.raises(CircuitError, match="node 2"):
        transient(net.descriptor(["v(2)"]), tstep=1e-4, tstop=1e-3)


def assert_stepped_agrees_with_the_exact_hold(circuit, outputs):
    """The descriptor stepped by Radau IIA against the compiled model's exact hold, to 2e-3 of full scale."""
    from netc.compiler import build_descriptor

    t, exact = transient(netc.compile(circuit, outputs=outputs), tstep=2e-7, tstop=4e-5)
    t, stepped = transient(build_descriptor(circuit, outputs=outputs), tstep=2e-7, tstop=4e-5)
    for name in outputs:
        assert np.abs(stepped[name] - exact[name]).max() <= 2e-3 * np.abs(exact[name]).max(), name


def _cascade(stages: int) -> tuple[np.ndarray, np.ndarray]:
    """A, B of ``stages`` first-order lags in cascade (time constant 1 ms): the last one couples to the first
    through a product of ``stages`` small factors over a short step, far below 1e-308."""
    A = (np.diag(-np.ones(stages)) + np.diag(np.ones(stages - 1), -1)) * 1e3
    return A, np.eye(stages, 1)


@pytest.mark.parametrize("order", [1, 3])
def test_hold_matrices_built_from_powers_of_the_shortest_length_equal_their_own_exponentials(order):
    # E(k h) = E(h)^k: lengths 8, 9 and 10 times the first come from products, not from expm
    from netc.solvers.hold import HoldMatrices

    A, B = _cascade(40)
    hold = HoldMatrices(A, B)
    for h in (1e-5, 8.000000000000021e-05, 9e-5, 1e-4, 3.7e-5):
        phi, gammas = hold(h, order)
        phi_alone, gammas_alone = HoldMatrices(A, B)(h, order)
        for ours, alone in zip([phi, *gammas], [phi_alone, *gammas_alone]):
            np.testing.assert_allclose(ours, alone, rtol=0, atol=1e-13 * np.abs(alone).max())
    assert sorted(hold._powers[order][1]) == [1, 2, 4, 8, 9, 10]  # 3.7 h is no multiple: its own expm


def test_hold_powers_cost_the_products_counted_and_no_more():
    from netc.solvers.hold import HoldMatrices, _products

    class Counted(np.ndarray):
        products = 0

        def __matmul__(self, other):
            Counted.products += 1
            return np.ndarray.__matmul__(self, other)

    A, B = _cascade(5)
    hold = HoldMatrices(A, B)
    hold(1e-5, 1)
    base, powers = hold._powers[1]
    powers[1] = powers[1].view(Counted)
    for k in (8, 9, 10, 12, 4, 16):
        expected, before = _products(k, powers), Counted.products
        hold(k * base, 1)
        assert Counted.products - before == expected
    assert Counted.products == 3 + 1 + 1 + 1 + 0 + 1


@pytest.mark.parametrize("h", [1e-13, 1e-10, 1e-6])
def test_hold_gammas_of_tiny_lengths_keep_their_small_but_real_terms(h):
    # x' = -x + u: Gamma_k = h sum_j (-h)^j / (j + k + 1)!, about h / (k + 1)!; flushing must look at
    # Gamma_k, not at G_k = Gamma_k h^k (4e-54 for Gamma_3 at h = 1e-13)
    from netc.solvers.hold import HoldMatrices

    _, gammas = HoldMatrices(np.array([[-1.0]]), np.array([[1.0]]))(h, 3)
    expected = [h * sum((-h) ** j / math.factorial(j + k + 1) for j in range(8)) for k in range(4)]
    np.testing.assert_allclose([g[0, 0] for g in gammas], expected, rtol=1e-6)


def test_the_exact_hold_is_linear_in_its_input_however_small():
    # states are flushed relative to their own size: an input of 1e-52 A gives 1e-52 times the response to 1 A
    from netc.solvers.hold import HoldMatrices, propagate
    from netc.solvers.waveforms import SourceSignals

    A, B = _cascade(3)
    times = np.linspace(0, 1e-2, 11)
    responses = []
    for level in (1.0, 1e-52):
        signals = SourceSignals.from_sources([VoltageSource("V1", "1", "0", waveform=Pulse(0, level, 0, 1e-3, 1e-3, 1, 2))],
                                             tstep=1e-3, tstop=1e-2)  # fmt: skip
        responses.append(propagate(HoldMatrices(A, B), signals, np.zeros(3), times))
    np.testing.assert_allclose(responses[1], 1e-52 * responses[0], rtol=1e-12, atol=0)


def test_an_interval_of_no_length_leaves_the_state_as_it_is():
    from netc.solvers.hold import HoldMatrices, propagate
    from netc.solvers.waveforms import SourceSignals

    A, B = _cascade(2)
    signals = SourceSignals.from_sources([VoltageSource("V1", "1", "0", dc=1.0)], tstep=1e-4, tstop=2e-4)
    states = propagate(HoldMatrices(A, B), signals, np.zeros(2), np.array([0, 1e-4, 1e-4, 2e-4]))
    assert np.isfinite(states).all() and (states[:, 1] == states[:, 2]).all() and states[0, 3] > states[0, 1] > 0


def test_the_exact_hold_of_a_long_cascade_never_meets_a_subnormal_float():
    # the first stage couples to the last through ~(t / tau)^200 / 200!: such entries and states are flushed
    from netc.solvers.hold import HoldMatrices, propagate
    from netc.solvers.waveforms import SourceSignals

    A, B = _cascade(200)
    hold = HoldMatrices(A, B)
    source = VoltageSource("V1", "1", "0", waveform=Pulse(0, 1, 0, 1e-5, 1e-5, 2e-2, 4e-2))
    signals = SourceSignals.from_sources([source], tstep=1e-4, tstop=1e-2)
    times = np.union1d(np.linspace(0, 1e-2, 101), [1e-5])
    states = propagate(hold, signals, np.zeros(200), times)

    def subnormal(v):
        return int(np.count_nonzero((v != 0) & (np.abs(v) < np.finfo(float).tiny)))

    kept = [m for powers in hold._powers.values() for m in powers[1].values()]
    assert subnormal(states) == 0 and sum(map(subnormal, kept)) == 0 and states[20, -1] > 0


@pytest.mark.parametrize(
    "netlist",
    [
        # coupled inductors and a floating capacitor: E is not diagonal
        "k\nV1 1 0 PULSE(0 1 1u 1u 1u 20u 50u)\nR1 1 2 50\nL1 2 0 100u\nL2 3 0 100u\nK1 L1 L2 0.8\n"
        "C1 3 4 10n\nR2 4 0 100\nC2 2 4 1n\n",
        # a resistive mesh with capacitors: a band wider than one
        "mesh\nV1 a 0 PULSE(0 1 0 1u 1u 5u 20u)\nR1 a b 1k\nR2 b c 1k\nR3 a c 2k\nR4 c d 1k\nR5 b d 3k\n"
        "C1 b 0 1n\nC2 c 0 2n\nC3 d 0 1n\nC4 b d 500p\nR6 d 0 5k\n",
    ],
    ids=["coupled-inductors", "mesh"],
)
def test_radau_on_general_pencils_agrees_with_the_exact_hold(netlist):
    circuit = netc.parse(netlist)
    outputs = [f"v({n})" for n in circuit.nodes]
    assert_stepped_agrees_with_the_exact_hold(circuit, outputs)


def test_radau_capacitor_currents_read_through_x_prime_agree_with_the_exact_hold():
    # i(C) = C v' is y = F x' on a descriptor: the derivative at each step's end comes from the stages
    circuit = netc.parse(
        "rc\nV1 1 0 PULSE(0 1 1u 1u 1u 20u 50u)\nR1 1 2 1k\nC1 2 0 1n\nR2 2 3 500\nC2 3 0 2n\n"
        "R3 3 4 500\nC3 4 0 1n\nL1 4 5 1m\nR5 5 0 100\n"
    )
    outputs = ["i(C1)", "i(C3)", "v(2)"]
    assert_stepped_agrees_with_the_exact_hold(circuit, outputs)


def _sallen_key(stages: int, source: str, impedance: float) -> str:
    """Unity-gain Sallen-Key stages, each op-amp a VCVS follower of gain 1e5, at an impedance level."""
    cards = [f"V1 in 0 DC 0 {source}"]
    previous = "in"
    for k in range(stages):
        r, c1, c2 = 10e3 * impedance, 20e-9 / impedance, 10e-9 / impedance
        cards += [f"Ra{k} {previous} a{k} {r:g}", f"Rb{k} a{k} b{k} {r:g}", f"C1_{k} a{k} o{k} {c1:g}"]
        cards += [f"C2_{k} b{k} 0 {c2:g}", f"E{k} o{k} 0 b{k} o{k} 1e5"]
        previous = f"o{k}"
    return "sallen-key\n" + "\n".join(cards) + "\n"


@pytest.mark.parametrize("impedance", [1e-3, 1.0, 1e3])
@pytest.mark.parametrize("source", ["SIN(0 1 500)", "PULSE(0 1 0 10u 10u 2m 4m)"])
@pytest.mark.parametrize("stages", [1, 3])
def test_radau_steps_circuits_whose_currents_have_no_dc_reference(stages, source, impedance):
    # V1 feeds only capacitors and follower outputs: every branch current is 0 at DC and starts from 0, so
    # the currents' error floor comes from the voltages' through the circuit's conductance; without it the
    # step fell below 1e-16 s at t = 0. Agreement with the exact hold must not depend on the impedance level.
    from netc.compiler import build_descriptor

    circuit = netc.parse(_sallen_key(stages, source, impedance))
    outputs = [f"v(o{stages - 1})", "i(V1)"]
    t, exact = transient(netc.compile(circuit, outputs=outputs), tstep=1e-5, tstop=4e-3)
    t, stepped = transient(build_descriptor(circuit, outputs=outputs), tstep=1e-5, tstop=4e-3)
    for name in outputs:
        assert np.abs(stepped[name] - exact[name]).max() <= 2e-3 * np.abs(exact[name]).max(), name


def test_the_radau_tableau_and_its_transformation_meet_their_conditions():
    # Radau IIA: b = the last row of A (stiffly accurate) has order 5, the nodes are the Radau points,
    # and a^-1 = T diag(lambda) T^-1 with the conjugate pair; bhat with gamma_0 has order 3 (Hairer-Wanner IV.8)
    from netc.solvers.implicit import _A, _EMBEDDED, _GAMMA0, _LAMBDA, _NODES, _T, _T_INVERSE

    b, c = _A[-1], _NODES
    for q in range(5):  # the quadrature b is exact to degree 4 ...
        assert b @ c**q == pytest.approx(1 / (q + 1), abs=1e-14)
    for q in range(3):  # ... and every stage to degree 2 (stage order 3)
        np.testing.assert_allclose(_A @ c**q, c ** (q + 1) / (q + 1), atol=1e-14)
    np.testing.assert_allclose(sorted(c), [(4 - math.sqrt(6)) / 10, (4 + math.sqrt(6)) / 10, 1], atol=1e-15)
    values = np.array([_LAMBDA[0], _LAMBDA[1], np.conj(_LAMBDA[1])])
    np.testing.assert_allclose(_T @ np.diag(values) @ _T_INVERSE, np.linalg.inv(_A), atol=1e-12)
    np.testing.assert_allclose(_T_INVERSE[2], np.conj(_T_INVERSE[1]), atol=1e-14)
    assert _GAMMA0 == pytest.approx(1 / _LAMBDA[0]) and _LAMBDA[1].imag > 0
    for q in range(3):
        assert _GAMMA0 * (q == 0) + _EMBEDDED @ c**q == pytest.approx(1 / (q + 1), abs=1e-14)
    assert _EMBEDDED @ c**3 != pytest.approx(1 / 4)  # a genuinely lower order: the difference estimates the error
    z = -1e8  # L-stable: R(z) = 1 + z b (I - z A)^-1 1 -> 0
    assert abs(1 + z * b @ np.linalg.solve(np.eye(3) - z * _A, np.ones(3))) < 1e-6


def test_complex_step_coefficients_factor_complex_matrices_on_every_backend():
    import scipy.sparse as sp

    from netc.solvers.factor import Factorizations
    from netc.solvers.ordering import permuted

    rng = np.random.default_rng(4)
    n, c = 100, 0.03 + 0.04j
    for half in (0, 1, 3, 70):
        offsets = range(-half, half + 1)
        A = sp.diags_array(
            [rng.standard_normal(n - abs(k)) for k in offsets], offsets=list(offsets)
        ) - 10 * sp.eye_array(n)
        pencil = permuted(np.arange(n), sp.eye_array(n), A)
        factors = Factorizations(pencil)
        b = rng.standard_normal(n) + 1j * rng.standard_normal(n)
        x = factors.solver(c)(b)
        np.testing.assert_allclose((sp.eye_array(n) - c * A) @ x, b, atol=1e-10)
        assert factors.solver(c.real) is not factors.solver(c)  # the key holds the imaginary part


def test_the_factorization_backends_agree():
    import scipy.sparse as sp

    from netc.solvers.factor import Factorizations
    from netc.solvers.ordering import permuted

    rng = np.random.default_rng(3)
    n = 200
    for half in (0, 1, 3, 70):
        offsets = range(-half, half + 1)
        A = sp.diags_array(
            [rng.standard_normal(n - abs(k)) for k in offsets], offsets=list(offsets)
        ) - 10 * sp.eye_array(n)
        E = sp.eye_array(n)
        pencil = permuted(np.arange(n), E, A)
        assert pencil.half == half
        b = rng.standard_normal(n)
        x = Factorizations(pencil).solver(0.1)(b)
        np.testing.assert_allclose((E - 0.1 * A) @ x, b, atol=1e-10)


@pytest.mark.parametrize("n, half", [(1, 0), (2, 0), (2, 1), (3, 1), (3, 2)])
def test_the_factorization_backends_solve_the_tiniest_pencils(n, half):
    # LAPACK's ?gttrf wrapper refuses n = 2; every size and band still has to solve
    import scipy.sparse as sp

    from netc.solvers.factor import Factorizations
    from netc.solvers.ordering import permuted

    offsets = list(range(-half, half + 1))
    A = sp.diags_array([np.full(n - abs(k), 1.0 + k) for k in offsets], offsets=offsets) - 10 * sp.eye_array(n)
    E = sp.eye_array(n)
    pencil = permuted(np.arange(n), E, A)
    assert pencil.half == half
    b = np.arange(1.0, n + 1)
    x = Factorizations(pencil).solver(0.1)(b)
    np.testing.assert_allclose((E - 0.1 * A) @ x, b, atol=1e-12)


@pytest.mark.parametrize("half", [0, 1, 3])
def test_leading_blocks_of_banded_pencils_factor_alone(half):
    # a step on a prefix of m unknowns solves the leading block M[:m, :m]; a small diagonal makes LAPACK interchange rows
    import scipy.sparse as sp

    from netc.solvers.factor import Factorizations
    from netc.solvers.ordering import permuted

    rng = np.random.default_rng(5)
    n, m, c = 60, 23, 0.1
    offsets = list(range(-half, half + 1))
    A = sp.diags_array([rng.standard_normal(n - abs(k)) for k in offsets], offsets=offsets)
    E = sp.diags_array(1e-3 * rng.random(n))
    factors = Factorizations(permuted(np.arange(n), E, A))
    assert factors.leading
    b = rng.standard_normal(m)
    x = factors.solver(c, m)(b)
    np.testing.assert_allclose((E - c * A).toarray()[:m, :m] @ x, b, atol=1e-10)
    wide = sp.eye_array(100) + sp.diags_array(np.ones(30), offsets=70)  # a band SuperLU takes
    with pytest.raises(ValueError, match="leading blocks"):
        Factorizations(permuted(np.arange(100), sp.eye_array(100), wide)).solver(c, m)


def _ladder_descriptor():
    """300 sections driven at one end and read near it and at the other, which the wave reaches in 9.5 us."""
    return rlc_ladder(300, waveform=Pulse(0, 1, 0, 1e-7, 1e-7, 1, 2)).descriptor(["v(n300)", "i(L299)", "v(n10)"])


def test_radau_is_linear_in_its_inputs_however_small():
    # negligible values and input jumps are judged against the run's own scale: 1e-52 V in gives 1e-52 times the response
    outputs = ["v(n300)", "i(L299)", "v(n10)"]
    responses = []
    for level in (1.0, 1e-52):
        descriptor = rlc_ladder(300, waveform=Pulse(0, level, 0, 1e-7, 1e-7, 1, 2)).descriptor(outputs)
        responses.append(transient(descriptor, tstep=1e-7, tstop=1.2e-5)[1])
    for name in outputs:
        assert np.abs(responses[0][name]).max() > 1e-3
        np.testing.assert_allclose(responses[1][name], 1e-52 * responses[0][name], rtol=1e-9, atol=0)


def _coupled_lines_descriptor():
    """Two LC lines of 150 sections, a resistor and a capacitor between them at every node: a wider band, E not diagonal."""
    net = Network().V("V1", "in", "0", 0.0, waveform=Pulse(0, 1, 0, 1e-7, 1e-7, 1, 2)).R("in", "a0", 50.0)
    net.R("in", "b0", 80.0)
    for k in range(150):
        net.L(f"La{k}", f"a{k}", f"a{k + 1}", 1e-6).C(f"a{k + 1}", "0", 1e-9)
        net.L(f"Lb{k}", f"b{k}", f"b{k + 1}", 1.5e-6).C(f"b{k + 1}", "0", 1e-9).R(f"a{k + 1}", f"b{k + 1}", 500.0)
        net.C(f"a{k + 1}", f"b{k + 1}", 2e-10)
    return net.R("a150", "0", 50.0).R("b150", "0", 50.0).descriptor(["v(a150)", "v(b5)"])


@pytest.mark.parametrize("make", [_ladder_descriptor, _coupled_lines_descriptor], ids=["ladder", "coupled-lines"])
def test_stepping_a_growing_prefix_agrees_with_stepping_every_unknown(monkeypatch, make):
    # ahead of the wave the unknowns are zero, and the stepper leaves them out until the wave comes near
    from netc.solvers import implicit
    from netc.solvers.condense import condense

    desc, prefixes = make(), []
    step = implicit._Rules.step
    monkeypatch.setattr(
        implicit._Rules, "step", lambda self, p, *args: prefixes.append(p.active) or step(self, p, *args)
    )
    _, prefixed = transient(desc, tstep=1e-7, tstop=2e-5)
    size = condense(desc).size
    assert prefixes[0] < size / 2 and prefixes[-1] == size and prefixes == sorted(prefixes)
    monkeypatch.setattr(implicit._Rules, "first_prefix", lambda self, p: self.size)
    _, whole = transient(desc, tstep=1e-7, tstop=2e-5)
    for name in desc.outputs:
        np.testing.assert_allclose(prefixed[name], whole[name], rtol=0, atol=1e-13 * np.abs(whole[name]).max())


def test_outward_orders_a_chain_from_its_inputs_and_keeps_it_tridiagonal():
    # a path 0 - 1 - ... - 9 read at 2 and 9, driven at 0: toward() starts in the middle, outward() at the input
    import scipy.sparse as sp

    from netc.solvers.ordering import outward, permuted, toward

    A = sp.diags_array([np.ones(9), -2 * np.ones(10), np.ones(9)], offsets=[-1, 0, 1])
    order = toward(np.array([2, 9]), A)
    assert order[0] == 6
    np.testing.assert_array_equal(outward(np.array([0]), order, A), np.arange(10))
    assert permuted(order, sp.eye_array(10), A).half > 1


def test_no_stepped_state_holds_a_subnormal_float(monkeypatch):
    # ahead of a wave the exact solution decays below 1e-308, where arithmetic is 100x slower: such tails are flushed
    from netc.solvers import implicit

    subnormal = []
    step = implicit._Rules.step

    def recording(self, p, *args):
        new, *rest = step(self, p, *args)
        for v in (new.x, new.g):
            subnormal.append(int(np.count_nonzero((v != 0) & (np.abs(v) < np.finfo(float).tiny))))
        return new, *rest

    monkeypatch.setattr(implicit._Rules, "step", recording)
    transient(_ladder_descriptor(), tstep=1e-7, tstop=2e-5)
    assert len(subnormal) > 100 and max(subnormal) == 0


def test_a_two_unknown_tridiagonal_descriptor_agrees_with_the_exact_hold():
    # two RC sections: after condensing, the pencil is 2 x 2 and tridiagonal (the ?gttrf case that failed)
    circuit = netc.parse("rc2\nV1 1 0 PULSE(0 1 1u 1u 1u 20u 50u)\nR1 1 2 1k\nC1 2 0 1n\nR2 2 3 500\nC2 3 0 2n\n")
    outputs = ["v(3)", "v(2)"]
    assert_stepped_agrees_with_the_exact_hold(circuit, outputs)


def test_an_ic_line_without_uic_holds_its_node_during_the_operating_point_like_ngspice():
    ckt = netc.parse("rc\nV1 1 0 1\nR1 1 2 1k\nC1 2 0 1u\n.ic v(2)=0.25\n")
    t, y = transient(netc.compile(ckt, outputs=["v(2)"]), tstep=1e-3, tstop=3e-3)
    np.testing.assert_allclose(y["v(2)"], 1 - 0.75 * np.exp(-t / 1e-3), atol=1e-12)


def test_stops_put_corners_near_grid_points_on_them():
    from netc.solvers.timegrid import stops

    grid = np.array([0.0, 1.0, 2.0])
    times, reported = stops(grid, np.array([0.5, 1.0 + 1e-12, 1.5, 3.0]))
    np.testing.assert_array_equal(times, [0.0, 0.5, 1.0, 1.5, 2.0])
    np.testing.assert_array_equal(times[reported], grid)


def test_uic_charges_a_capacitor_from_the_ic_of_one_of_its_nodes():
    # ngspice's uic: the unknowns are zero but the .ic nodes, so .ic v(x)=2 puts 2 V on C1 from x to y; at 0+ it
    # drives R1 and R2 in series (x = 1, y = -1), decaying with (R1 + R2) C = 2 ms (the review of this stop:
    # netc held x = y = 0, as it took a capacitor's voltage from .ic only where both its nodes had one)
    text = "ic on one node\nR1 0 x 1k\nC1 x y 1u\nR2 y 0 1k\n.ic v(x)=2\n.tran 10u 3m uic\n"
    t, y = netc.transient(netc.parse(text), outputs=["v(x)", "v(y)"])
    np.testing.assert_allclose(y["v(x)"], np.exp(-t / 2e-3), rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(y["v(y)"], -np.exp(-t / 2e-3), rtol=1e-6, atol=1e-9)
