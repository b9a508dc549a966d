"""The compiled loops of a Newton iteration against their definitions written with numpy: the device groups'
control voltages, stamps and convergence test (incidence matrices, `netc.compiler.devices.node_matrix`), the
dense linear solve (numpy's LAPACK) and the truncation test (a closed form on a parabola)."""

import numpy as np
import pytest

import netc
from netc.compiler.devices import node_matrix, terminal_currents
from netc.compiler.nonlinear import build_system
from netc.compiler.nonlinear.groups import incidence
from netc.compiler.nonlinear.pattern import Pattern
from netc.solvers.newton.linear import LinearSolver, Singular
from netc.solvers.ntran.formulas import truncation_step

from .test_system import EVERYTHING


@pytest.fixture(scope="module")
def system():
    return build_system(netc.parse(EVERYTHING))


def _random_controls(group, rng):
    return rng.uniform(-1.0, 1.0, size=(len(group), len(group.topology.controls)))


def test_control_voltages_are_the_incidence_of_the_controls_times_the_node_voltages(system):
    rng = np.random.default_rng(1)
    x = rng.standard_normal(system.size)
    for group in system.groups:
        nodes = np.append(x, 0.0)[group.nodes]  # ground (-1) reads the appended 0
        expected = nodes @ incidence(group.topology, group.topology.controls)
        assert np.allclose(group.voltages(x), expected, rtol=1e-15, atol=0), group.kind


def test_the_companion_model_is_the_node_matrix_and_the_terminal_currents_less_the_jacobian_times_v(system):
    rng = np.random.default_rng(2)
    for group in system.groups:
        v = _random_controls(group, rng)
        evaluation = group.evaluate(v, 1e-12)
        blocks, currents = group.companion(evaluation, v)
        linear = np.einsum("nbk,nk->nb", evaluation.conductance, v)
        assert np.allclose(blocks, node_matrix(group.topology, evaluation.conductance), rtol=1e-13, atol=1e-30)
        expected = terminal_currents(group.topology, evaluation.current - linear)
        assert np.allclose(currents, expected, rtol=1e-12, atol=1e-24), group.kind


def test_the_stamps_add_the_companion_and_the_charges_currents_at_the_slots_of_the_instances_nodes(system):
    rng = np.random.default_rng(3)
    pattern = system.pattern
    alpha = 2.5e9
    for group in system.groups:
        roles = group.nodes.shape[1]
        slots = pattern.slots(group.nodes[:, :, None].repeat(roles, 2), group.nodes[:, None, :].repeat(roles, 1))
        places = group.places(pattern)
        np.testing.assert_array_equal(places.slots, slots)
        v = _random_controls(group, rng)
        evaluation = group.evaluate(v, 1e-12)
        history = rng.standard_normal(evaluation.charge.shape) * 1e-3
        data, rhs = np.zeros(pattern.count), np.zeros(system.size)
        group.stamp(data, rhs, places, evaluation, v)
        group.stamp_charges(data, rhs, places, evaluation.charge, evaluation.capacitance, v, alpha=alpha,
                            history=history)  # fmt: skip
        # the definition: node blocks G + alpha Cap, node currents of i - G v and of alpha (q - Cap v) + history
        topology = group.topology
        blocks = node_matrix(topology, evaluation.conductance) + alpha * node_matrix(
            topology, evaluation.capacitance, charges=True
        )
        constant = alpha * (evaluation.charge - np.einsum("nqk,nk->nq", evaluation.capacitance, v)) + history
        currents = terminal_currents(topology, evaluation.current - np.einsum("nbk,nk->nb", evaluation.conductance, v))
        currents = currents + constant @ incidence(topology, topology.charges).T
        expected_data, expected_rhs = np.zeros(pattern.count), np.zeros(system.size)
        inside = slots >= 0
        np.add.at(expected_data, slots[inside], blocks[inside])
        np.add.at(expected_rhs, group.nodes[group.nodes >= 0], -currents[group.nodes >= 0])
        scale = np.abs(blocks).max()
        assert np.allclose(data, expected_data, rtol=1e-12, atol=1e-14 * scale), group.kind
        assert np.allclose(rhs, expected_rhs, rtol=1e-12, atol=1e-14 * np.abs(currents).max()), group.kind


def test_the_transient_stamp_is_the_companion_stamp_and_the_charges_stamp_in_one_call(system):
    # one compiled call per group per Newton iteration of a transient: the same sums, a charge on a current's
    # node roles added with it (another order, so equal to rounding)
    rng = np.random.default_rng(5)
    pattern = system.pattern
    for group in system.groups:
        roles = group.nodes.shape[1]
        slots = pattern.slots(group.nodes[:, :, None].repeat(roles, 2), group.nodes[:, None, :].repeat(roles, 1))
        places = group.places(pattern)
        np.testing.assert_array_equal(places.slots, slots)
        v = _random_controls(group, rng)
        evaluation = group.evaluate(v, 1e-12)
        history = rng.standard_normal(evaluation.charge.shape) * 1e-3
        start = rng.standard_normal(pattern.count), rng.standard_normal(system.size)
        separate = start[0].copy(), start[1].copy()
        group.stamp(*separate, places, evaluation, v)
        group.stamp_charges(*separate, places, evaluation.charge, evaluation.capacitance, v, alpha=3e9, history=history)
        fused = start[0].copy(), start[1].copy()
        group.stamp_transient(*fused, places, evaluation, (evaluation.charge, evaluation.capacitance), v, alpha=3e9,
                              history=history)  # fmt: skip
        for ours, theirs in zip(fused, separate):
            np.testing.assert_allclose(
                ours, theirs, rtol=1e-13, atol=1e-13 * np.max(np.abs(theirs)), err_msg=group.kind
            )
        assert not np.array_equal(fused[1], start[1])  # it stamped something


def test_the_device_test_is_ngspices_bound_on_the_extrapolated_currents_and_skips_the_instances_asked(system):
    rng = np.random.default_rng(4)
    reltol, abstol = 1e-3, 1e-12
    for group in system.groups:
        v = _random_controls(group, rng)
        evaluation = group.evaluate(v, 1e-12)
        for size in (0.0, 1e-9, 1e-6, 1e-3, 1e-1):
            at = v + size * rng.standard_normal(v.shape)
            change = np.einsum("nbk,nk->nb", evaluation.conductance, at - v)
            now = evaluation.current
            moved = np.any(np.abs(change) > reltol * np.maximum(np.abs(now + change), np.abs(now)) + abstol, axis=1)
            assert group.settled(evaluation, v, at, reltol=reltol, abstol=abstol) == (not moved.any())
            assert group.settled(evaluation, v, at, reltol=reltol, abstol=abstol, skip=moved)


def _ladder_pattern(n: int, rng) -> Pattern:
    extra = rng.integers(0, n, size=(2, n // 2))
    rows = np.concatenate([np.arange(n), np.arange(n - 1), np.arange(1, n), extra[0]])
    cols = np.concatenate([np.arange(n), np.arange(1, n), np.arange(n - 1), extra[1]])
    return Pattern(n, rows, cols)


@pytest.mark.parametrize("n", [1, 2, 7, 40, 150])
def test_the_dense_solve_is_backward_stable_on_random_circuit_like_matrices(n):
    rng = np.random.default_rng(n)
    pattern = _ladder_pattern(n, rng)
    assert pattern.dense
    solver = LinearSolver(pattern)
    diagonal = pattern.rows == pattern.cols
    for spread in (0.0, 6.0):  # entries of one size, and over six decades (ill-conditioned)
        data = rng.standard_normal(pattern.count) * 10.0 ** rng.uniform(-spread, 0, pattern.count)
        data[diagonal] += 4.0 * np.sign(data[diagonal]) * (spread == 0)  # well conditioned at spread 0
        rhs = rng.standard_normal(n)
        matrix = pattern.matrix(data)
        x = solver.solve(data, rhs)
        # backward stable, as threshold pivoting at 1e-3 is on these; and LAPACK's answer when well posed
        assert np.abs(matrix @ x - rhs).max() <= 1e-12 * (np.abs(matrix) @ np.abs(x) + np.abs(rhs)).max()
        if spread == 0:
            assert np.allclose(x, np.linalg.solve(matrix, rhs), rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize(("stages", "gain"), [(50, 3.8), (20, 100.0), (9, 999.0)])
def test_the_dense_solve_of_a_ring_of_gain_stages_is_backward_stable(stages, gain):
    # every diagonal passes ngspice's threshold (1e-3 of its column), and keeping them fills the loop's column
    # with gain ** stages (a residual of 6e9 on 50 stages at condition 1.7): the solve pivots partially instead
    n = stages
    rows = np.concatenate([np.arange(n), np.arange(1, n), [0]])
    cols = np.concatenate([np.arange(n), np.arange(n - 1), [n - 1]])
    pattern = Pattern(n, rows, cols)
    solver = LinearSolver(pattern)
    data = np.where(pattern.rows == pattern.cols, 1e-4, -gain * 1e-4)  # the pattern's slots are in its own order
    rhs = np.random.default_rng(n).standard_normal(n) * 1e-4
    matrix = pattern.matrix(data)
    x = solver.solve(data, rhs)
    assert np.abs(matrix @ x - rhs).max() <= 1e-12 * (np.abs(matrix) @ np.abs(x) + np.abs(rhs)).max()
    assert np.allclose(x, np.linalg.solve(matrix, rhs), rtol=1e-12, atol=1e-14 * np.abs(x).max())


def test_the_dense_solve_refuses_a_singular_or_non_finite_matrix():
    pattern = Pattern(3, np.array([0, 1, 2, 0, 1]), np.array([0, 1, 2, 1, 0]))
    solver = LinearSolver(pattern)
    data = np.array([1.0, 2.0, 3.0, 4.0, 1.0])  # slots in CSC order: (0,0) (1,0) (0,1) (1,1) (2,2)
    assert np.allclose(pattern.matrix(data) @ solver.solve(data, np.ones(3)), np.ones(3))
    for singular in ([1.0, 2.0, 2.0, 4.0, 1.0], [1.0, 2.0, 3.0, 4.0, 0.0]):  # rows 0 and 1 proportional; row 2 empty
        with pytest.raises(Singular, match="singular"):
            solver.solve(np.array(singular), np.ones(3))
    with pytest.raises(Singular, match="not finite"):
        solver.solve(np.array([1.0, 0.0, 0.0, np.inf, 1.0]), np.ones(3))
    with pytest.raises(Singular, match="not finite"):
        solver.solve(np.array([1.0, 0.0, 0.0, 1.0, 1.0]), np.array([1.0, np.nan, 0.0]))


@pytest.mark.parametrize("order", [1, 2])
def test_the_truncation_step_of_a_polynomial_charge_is_its_closed_form(order):
    # q(t) = a t^3 + b t^2 + c t: the divided difference of order + 1 over the last points is b (order 1, over
    # t0, t0 - h1, t0 - h1 - h2 the second is b + a (3 t0 - 2 h1 - h2)) and exactly a at order 2.
    a, b, c = 3.0, -2.0, 1.0
    q = lambda t: a * t**3 + b * t**2 + c * t
    t0, steps = 1.0, (0.1, 0.15, 0.2)
    times = np.array([t0, t0 - steps[0], t0 - steps[0] - steps[1], t0 - sum(steps)])
    charges = [np.array([q(t)]) for t in times]
    currents = (np.array([1e-6]), np.array([0.5e-6]))
    reltol, abstol, chgtol, trtol = 1e-3, 1e-12, 1e-14, 7.0
    difference = b + a * (3 * t0 - 2 * steps[0] - steps[1]) if order == 1 else a
    factor = 0.5 if order == 1 else 1 / 12
    tol = max(abstol + reltol * 1e-6, reltol * max(abs(charges[0][0]), abs(charges[1][0]), chgtol) / steps[0])
    expected = trtol * tol / max(abstol, factor * abs(difference))
    expected = np.sqrt(expected) if order == 2 else expected
    found = truncation_step(charges[: order + 2], currents, steps[: order + 1], method="trap", order=order,
                            reltol=reltol, abstol=abstol, chgtol=chgtol, trtol=trtol)  # fmt: skip
    assert found == pytest.approx(expected, rel=1e-10)


def test_the_history_term_and_the_extended_charges_are_their_numpy_definitions():
    from netc.solvers.ntran.dynamics import extend_charges
    from netc.solvers.ntran.formulas import coefficients, history

    rng = np.random.default_rng(6)
    last, before, current = rng.standard_normal((3, 40)) * 1e-12
    for method, order in (("trap", 1), ("trap", 2), ("gear", 2)):
        _, weights = coefficients(method, order, (1e-9, 2e-9))
        expected = weights[0] * last + weights[1] * before + weights[2] * current
        np.testing.assert_array_equal(history(weights, last, before, current), expected)
    charge, capacitance = rng.standard_normal((7, 5)), rng.standard_normal((7, 5, 3))
    v, at = rng.standard_normal((7, 3)), rng.standard_normal((7, 3))
    extended = extend_charges(charge, capacitance, v, at)
    np.testing.assert_allclose(extended, charge + np.einsum("nqk,nk->nq", capacitance, at - v), rtol=1e-14, atol=1e-15)
    assert not np.shares_memory(extended, charge)


def test_limiting_and_evaluating_in_one_call_is_limit_then_evaluate(system):
    # the transient's Newton iteration makes one compiled call per group for both
    rng = np.random.default_rng(7)
    for group in system.groups:
        old = _random_controls(group, rng)
        previous = group.evaluate(old, 1e-12)
        new = old + rng.choice([0.01, 3.0], size=old.shape) * rng.standard_normal(old.shape)  # some steps limited
        v, flags = group.limit(new, old, previous)
        expected = group.evaluate(v, 1e-12)
        fused, fused_flags, evaluation = group.limit_and_evaluate(new, old, previous, 1e-12)
        np.testing.assert_array_equal(fused, v, err_msg=group.kind)
        np.testing.assert_array_equal(fused_flags, flags, err_msg=group.kind)
        for name in ("current", "conductance", "charge", "capacitance", "small_signal"):
            np.testing.assert_array_equal(getattr(evaluation, name), getattr(expected, name), err_msg=group.kind)
        assert dict(evaluation.vectors).keys() == dict(expected.vectors).keys()
        for key, value in expected.vectors.items():
            np.testing.assert_array_equal(evaluation.vectors[key], value, err_msg=f"{group.kind} {key}")


def test_a_charge_on_a_currents_node_roles_is_its_partner(system):
    # a MOSFET's bulk junction charges sit on its junction currents' ends, its gate charges on no current's
    kinds = {group.kind: group.charge_partners.tolist() for group in system.groups}
    assert kinds["mosfet"] == [-1, 3, 4]
    assert kinds["diode"] == [0]
