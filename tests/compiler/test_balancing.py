"""The balance of `netc.compiler.lti.balancing` moves with any diagonal scaling of the states at every size.

The Kalman sizes are decided on the balanced model, so a scaling of the states by 10^+-6 must change
none of them; the balance itself must be the same up to the scaling (and its rounding to powers of two).
"""

from __future__ import annotations

import numpy as np
import pytest

import netc
from netc.compiler.lti.balancing import balance_scale
from netc.compiler.lti.kalman import kalman
from netc.compiler.lti.model import StateSpace
from tests.support.circuits import generate


def ladder(sections: int) -> str:
    """An R-L-C ladder of ``2 sections`` states driven by V1 and read at its end (a minimal model)."""
    cards = ["ladder", "V1 n0 0 AC 1"]
    for k in range(1, sections + 1):
        cards += [f"R{k} n{k - 1} m{k} 10", f"L{k} m{k} n{k} 1u", f"C{k} n{k} 0 1n"]
    return "\n".join(cards + [f"RL n{sections} 0 50", ""])


def random_network(seed: int, nodes: int, *, decades: float = 1.0) -> str:
    """A random RLC network: a random tree of R or R+L branches, a capacitor from each node to ground, a few
    extra resistors across it, two sources and three node voltages read; each kind of element over
    ``decades`` decades."""
    rng = np.random.default_rng(seed)
    value = lambda low, high: f"{10.0 ** rng.uniform(low, low + decades):.4g}"  # noqa: E731
    cards = ["random network", "V1 a 0 AC 1", f"RS1 a 1 {value(1, 3)}", f"I2 0 {nodes} AC 1"]
    for k in range(2, nodes + 1):
        parent = int(rng.integers(1, k))
        if rng.random() < 0.5:
            cards += [f"R{k} {parent} m{k} {value(0, 3)}", f"L{k} m{k} {k} {value(-7, -4)}"]
        else:
            cards.append(f"R{k} {parent} {k} {value(1, 4)}")
    for k in range(1, nodes + 1):
        cards.append(f"C{k} {k} 0 {value(-12, -7)}")
    for k in range(nodes // 10):
        i, j = rng.choice(np.arange(1, nodes + 1), 2, replace=False)
        cards.append(f"RX{k} {i} {j} {value(2, 6)}")
    cards.append(f"RG 1 0 {value(3, 6)}")
    cards.append(".print ac " + " ".join(f"v({k})" for k in (1, nodes // 2, nodes)))
    return "\n".join(cards + [""])


def scaled(model: StateSpace, s: np.ndarray) -> StateSpace:
    """The model in the states x' = S^-1 x (S = diag(s)): A' = S^-1 A S, B' = S^-1 B, C' = C S."""
    A, B, C, D = (np.asarray(M, dtype=float) for M in model.dense())
    return StateSpace(
        A * (1 / s)[:, None] * s[None, :],
        B / s[:, None],
        C * s[None, :],
        D,
        states=model.states,
        inputs=model.inputs,
        outputs=model.outputs,
    )


def assert_moves_with(model: StateSpace, s: np.ndarray) -> None:
    """Balancing the scaled model gives S^-1 times the balance: the same balanced model, to one power of two."""
    A, B, C, _ = (np.asarray(M, dtype=float) for M in model.dense())
    As, Bs, Cs, _ = (np.asarray(M, dtype=float) for M in scaled(model, s).dense())
    ratio = np.log2(balance_scale(As, Bs, Cs) * s / balance_scale(A, B, C))
    assert np.ptp(ratio) <= 2.0  # each side rounds to the nearest power of two


# Above 100 states the balance was LAPACK's alone (a dense Newton step per iteration cost too much), which
# stops where its start puts it: the 150- and 300-state ladders scaled by 10^+-6 came back 2^29 to 2^40
# away from the balance of the ladder itself. The second stage was a fixed-point iteration stopped after
# six rounds, on the 100-state ladder still moving by e^2.5 per round, so its end depended on its start.
@pytest.mark.parametrize("sections", [50, 75, 150])
def test_a_ladder_scaled_by_up_to_1e6_keeps_its_balance_and_its_kalman_sizes(sections):
    model = netc.compile(netc.parse(ladder(sections)))
    n = model.shape[0]
    assert n == 2 * sections
    expected = {
        "controllable_observable": 2 * sections,
        "controllable_unobservable": 0,
        "uncontrollable_observable": 0,
        "uncontrollable_unobservable": 0,
    }
    assert kalman(model).dimensions == expected
    rng = np.random.default_rng(sections)
    for _ in range(2):
        s = 10.0 ** rng.uniform(-6, 6, n)
        assert_moves_with(model, s)
        assert kalman(scaled(model, s)).dimensions == expected


@pytest.mark.parametrize("seed", [1, 2])
def test_a_random_network_of_more_than_100_states_scaled_by_up_to_1e6_keeps_its_kalman_sizes(seed):
    # 150 to 170 states, eigenvalues from 2e7 to 2e11 (seed 2: three modes no output sees). With each
    # kind of element over six decades instead of one (eigenvalues from 2e3 to 7e10) up to 27 of 203
    # decisions change with a factor of 2 on some states, which the rounding of the balance to powers
    # of two leaves, so that no scaling of the model can be expected to keep them.
    model = netc.compile(netc.parse(random_network(seed, 110)))
    assert model.shape[0] > 100
    sizes = kalman(model).dimensions
    rng = np.random.default_rng(seed)
    for _ in range(2):
        s = 10.0 ** rng.uniform(-6, 6, model.shape[0])
        assert_moves_with(model, s)
        assert kalman(scaled(model, s)).dimensions == sizes


def test_a_long_ladder_is_not_tilted_end_to_end():
    # The inputs and outputs are a flow each state between them carries: at the size of the whole of A
    # (sqrt(sum |a_ij a_ji|), n times the rms entry) the minimizer puts the ends of a 150-state ladder
    # 2^612 apart, and those of this 300-state one past what a double holds; at the rms entry of A, each
    # coupling pair stays within a few powers of two of balanced.
    model = netc.compile(netc.parse(ladder(150)))
    A, B, C, _ = (np.asarray(M, dtype=float) for M in model.dense())
    scale = balance_scale(A, B, C)
    balanced = A * (1 / scale)[:, None] * scale[None, :]
    assert np.all(np.isfinite(scale))
    # each coupling pair a_ij, a_ji of the balanced ladder within a factor of 4 of its geometric mean
    i, j = np.nonzero(np.triu(A, 1))
    assert np.all(np.abs(np.log2(np.abs(balanced[i, j] / balanced[j, i]))) <= 4.0)


def test_an_input_of_one_state_beside_a_shared_input_keeps_that_state_reached():
    # x1' = -166 x1 + 166 u1, x2' = -6e7 x2 + 4525 (u1 + u2), y1 = x1, y2 = -1.3e4 x2 (a generated circuit):
    # equal shares of the inputs ask u2's column, which only x2 has, for half the flow, and u1's for the
    # other half, which x1 alone can give: the balance then scales b_21 away (2^-30 against b_11) and the
    # staircase drops x2's response to u1. H_21 = 4525 * -1.3e4 / (s + 6e7) is checked at s = 0.
    A = np.diag([-166.403, -5.973e7])
    B = np.array([[166.403, 0.0], [4524.887, 4524.887]])
    C = np.array([[1.0, 0.0], [0.0, -1.32e4]])
    scale = balance_scale(A, B, C)
    Bb = B / scale[:, None]
    assert abs(Bb[1, 0]) >= 1e-3 * abs(Bb[0, 0])
    model = StateSpace(A, B, C, np.zeros((2, 2)), states=["x1", "x2"], inputs=["u1", "u2"], outputs=["y1", "y2"])
    minimal = model.minimal()
    assert minimal.shape[0] == 2
    Am, Bm, Cm, _ = (np.asarray(M, dtype=float) for M in minimal.dense())
    dc = -Cm @ np.linalg.solve(Am, Bm)
    assert dc[1, 0] == pytest.approx(4524.887 * -1.32e4 / 5.973e7, rel=1e-12)


def test_rounding_residues_are_no_couplings_the_second_stage_must_carry_flow_through():
    # the random profile's seed 61406 (4 nodes): x1 reads only output 2 and x2 only input 2, but the reduction
    # leaves residues where exact arithmetic gives zero (C[0, 0] = 2.6e-17 beside 972, B[1, 2] = 1.1e-13 beside
    # 1240, a_12 = -1.7e-10 and a_21 = 7.1e-15 beside 1e4 and 2.6e5). Counted as couplings, the shares of the
    # flow asked input 3 for more than x1 can give, the rest through b_23 = 1.1e-13: x2 was scaled by 2^-42 and
    # the minimal realization kept none of the two states. H(s) = C (sI - A)^-1 B + D at one frequency, directly.
    model = netc.compile(netc.parse(generate(61406, n_nodes=4, kinds=("R", "C", "L", "V", "I")).text))
    A, B, C, D = (np.asarray(M, dtype=float) for M in model.dense())
    assert model.shape[0] == 2
    scale = balance_scale(A, B, C)
    assert np.ptp(np.log2(scale)) <= 12  # the first stage's balance: x2 within 2^12 of x1
    minimal = model.minimal()
    assert minimal.shape[0] == 2
    s = 2e5j
    Am, Bm, Cm, Dm = (np.asarray(M, dtype=float) for M in minimal.dense())
    full = C @ np.linalg.solve(s * np.eye(2) - A, B) + D
    ours = Cm @ np.linalg.solve(s * np.eye(2) - Am, Bm) + Dm
    assert np.allclose(ours, full, rtol=1e-12, atol=1e-12 * np.abs(full).max())


def buffered_cascade(stages: int, *, read: int, undriven: bool) -> str:
    """RC-RL sections each buffered by a VCVS, read after section ``read`` (the sections after it driven and not
    seen); with ``undriven``, one more section without a source, seen through its buffer (seen and not driven)."""
    cards, previous = ["buffered cascade", "V1 in 0 AC 1"], "in"
    for k in range(stages):
        cards += [f"R{k} {previous} a{k} {1000 * (k + 1)}", f"C{k} a{k} 0 {1e-9 * (k + 2)}"]
        cards += [f"L{k} a{k} b{k} {1e-3 * (k + 1)}", f"RB{k} b{k} 0 50", f"E{k} o{k} 0 b{k} 0 {2 + k}"]
        previous = f"o{k}"
    outputs = [f"v(o{read})"]
    if undriven:
        cards += ["RZ z 0 3.3k", "CZ z 0 47n", "LZ z 0 10m", "EZ oz 0 z 0 5"]
        outputs.append("v(oz)")
    return "\n".join(cards + [".print ac " + " ".join(outputs), ""])


@pytest.mark.parametrize("undriven", [False, True])
def test_a_cascade_coupled_one_way_keeps_its_balance_and_its_kalman_sizes(undriven):
    # The sections after the one read are driven and not seen, and with ``undriven`` a section is seen and
    # not driven: couplings on no cycle of f's graph, so f has no minimizer. The balance was LAPACK's alone
    # there, which stops where its start puts it: scaled by 10^+-6, the states came back up to 2^83 away
    # from the balance of the cascade itself, and the staircase found a different number of hidden modes.
    model = netc.compile(netc.parse(buffered_cascade(6, read=2, undriven=undriven)))
    n = model.shape[0]
    assert n == 12 + (2 if undriven else 0)
    expected = {
        "controllable_observable": 6,
        "controllable_unobservable": 6,
        "uncontrollable_observable": 2 if undriven else 0,
        "uncontrollable_unobservable": 0,
    }
    assert kalman(model).dimensions == expected
    rng = np.random.default_rng(12 + undriven)
    for _ in range(3):
        s = 10.0 ** rng.uniform(-6, 6, n)
        assert_moves_with(model, s)
        assert kalman(scaled(model, s)).dimensions == expected
