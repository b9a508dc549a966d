"""Controllability, observability, hidden modes and the elements that carry them, minimal realizations."""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import netc
from netc import realize_api
from netc.compiler.lti.controllability import controllability, observability
from netc.compiler.lti.kalman import kalman, minimal_model
from netc.compiler.lti.model import StateSpace
from netc.compiler.lti.realization import controllable_form, observable_form
from tests.support.circuits import generate

SAMPLES = Path(__file__).resolve().parents[2] / "samples"

BRIDGE = """balanced Wheatstone bridge with a capacitor across its diagonal
V1 1 0 DC 0 AC 1
R1 1 2 1k
R2 2 0 1k
R3 1 3 1k
R4 3 0 1k
C1 2 3 1u
.end
"""

TANK = """RC low-pass beside an LC tank that no source drives
V1 1 0 AC 1
R1 1 2 1k
C1 2 0 1u
L2 3 0 2
C2 3 0 0.5
.print ac v(2)
.end
"""


def H(model, s):
    A, B, C, D = (np.asarray(M, dtype=float) for M in model.dense())
    n = A.shape[0]
    return C @ np.linalg.solve(s * np.eye(n) - A, B.astype(complex)) + D if n else D.astype(complex)


# --- seed 001, example 1.11 with R1 C = L/R2 (samples/s1_ex1_11_rrlc_cancellation.cir) ------------
#
# A = [[-3, 2], [-1, 0]], B = [1, 1]': AB = [-1, -1]' = -B, so [B AB] has rank 1. The left
# eigenvector w = [1, -1] has w'A = [-3 + 1, 2 - 0] = -2 w' and w'B = 0: the mode -2 is
# uncontrollable, (v_C - i_L)' = -2 (v_C - i_L) whatever V1 does. In energy coordinates
# (sqrt(C) v_C, sqrt(L) i_L) with C = 0.5, L = 1 the covector is w / sqrt(C, L) = [sqrt 2, -1]:
# shares 2/3 (C1) and 1/3 (L1). C = [-0.5, 0], CA = [1.5, -1]: observable.


def test_rrlc_cancellation_has_an_uncontrollable_mode_at_minus_2_on_c1_and_l1():
    circuit = netc.load(SAMPLES / "s1_ex1_11_rrlc_cancellation.cir")
    c = realize_api.controllability(circuit)
    np.testing.assert_allclose(c.matrix, [[1, -1], [1, -1]], atol=1e-12)
    assert c.rank == 1 and not c.complete
    (mode,) = c.modes
    assert mode.value == pytest.approx(-2, abs=1e-12) and mode.uncontrollable and not mode.unobservable
    assert dict(mode.weights) == pytest.approx({"v_C1": 2 / 3, "i_L1": 1 / 3}, rel=1e-9)
    assert mode.elements == ("C1", "L1")


def test_rrlc_cancellation_is_observable_and_its_minimal_model_is_first_order():
    circuit = netc.load(SAMPLES / "s1_ex1_11_rrlc_cancellation.cir")
    o = realize_api.observability(circuit)
    np.testing.assert_allclose(o.matrix, [[-0.5, 0], [1.5, -1]], atol=1e-12)
    assert o.rank == 2 and o.modes == ()
    k = realize_api.kalman(circuit)
    assert k.dimensions == {
        "controllable_observable": 1,
        "controllable_unobservable": 0,
        "uncontrollable_observable": 1,
        "uncontrollable_unobservable": 0,
    }
    # H = 0.5 s/(s + 1): the minimal model's pole is -1 and its direct term 0.5
    assert k.minimal.shape == (1, 1, 1)
    assert k.minimal.A[0, 0] == pytest.approx(-1, abs=1e-12) and k.minimal.D[0, 0] == pytest.approx(0.5)
    for s in (0.3, 2j, -4 + 1j):
        assert H(k.minimal, s)[0, 0] == pytest.approx(0.5 * s / (s + 1), rel=1e-12)


def test_the_tolerance_and_the_margin_are_reported():
    c = controllability(netc.compile(netc.load(SAMPLES / "s1_ex1_11_rrlc_cancellation.cir")), rtol=1e-9)
    assert c.rtol == 1e-9 and 0 < c.tolerance < 1e-8
    kept, dropped = c.margin
    # the decision was clear by 14 orders of magnitude (each value is in the balanced model's units, whose
    # overall scale the balance chooses; their ratio is the model's)
    assert dropped < 1e-14 * kept


# --- a balanced bridge: its capacitor is uncontrollable; unobservable from the source current ---
#
# R1 = R2 = R3 = R4: v(2) = v(3) = V1/2 whatever V1 is, so v_C1 = v(2) - v(3) obeys C v' = -v/R with
# R = R1 || R2 + R3 || R4 = 1k: the mode -1/(RC) = -1000 is uncontrollable. A current i leaving
# C1 into node 2 and returning from node 3 splits equally through R1 and R3 into node 1, so
# i(V1) does not see it: from i(V1) the mode is also unobservable; v(2) sees it.


def test_balanced_bridge_capacitor_is_uncontrollable_and_seen_only_by_the_bridge_voltages():
    circuit = netc.parse(BRIDGE)
    seen = realize_api.kalman(circuit, outputs=["v(2)"])
    (mode,) = seen.hidden
    assert mode.value == pytest.approx(-1000) and mode.kind == "uncontrollable" and mode.elements == ("C1",)
    (mode,) = realize_api.kalman(circuit, outputs=["i(V1)"]).hidden
    assert mode.kind == "uncontrollable and unobservable" and mode.elements == ("C1",)
    assert realize_api.kalman(circuit, outputs=["i(V1)"]).minimal.shape == (0, 1, 1)


# --- an LC tank that shares only ground with the driven part -----------------------------------
#
# L2 = 2, C2 = 0.5: w0 = 1/sqrt(L C) = 1 rad/s, modes ±j, neither excited by V1 nor seen in v(2).
# In energy coordinates a lossless tank rotates, so the energy is shared equally: 50% C2, 50% L2
# (in plain coordinates v_C2 = 2 i_L2 in amplitude, which would read 80% / 20%).


def test_isolated_tank_modes_are_hidden_both_ways_and_carried_by_its_l_and_c():
    k = realize_api.kalman(netc.parse(TANK))
    (mode,) = k.hidden
    assert mode.value == pytest.approx(1j, abs=1e-12) and mode.multiplicity == 1
    assert mode.kind == "uncontrollable and unobservable"
    assert set(mode.elements) == {"C2", "L2"}
    assert dict(mode.weights) == pytest.approx({"v_C2": 0.5, "i_L2": 0.5}, rel=1e-9)
    assert k.dimensions["uncontrollable_unobservable"] == 2 and k.minimal.shape == (1, 1, 1)


def test_plain_coordinates_weigh_the_states_as_they_are():
    model = netc.compile(netc.parse(TANK))
    # the theory reads no circuit: given the model's energy scales (as netc.kalman passes them), energy coordinates
    (mode,) = kalman(model, scales=model.energy_scales).hidden
    assert dict(mode.weights) == pytest.approx({"v_C2": 0.5, "i_L2": 0.5}, rel=1e-9)
    for plain in (kalman(model), kalman(model, scales=np.ones(3))):
        (mode,) = plain.hidden
        assert dict(mode.weights) == pytest.approx({"v_C2": 0.8, "i_L2": 0.2}, rel=1e-9)


# --- seed 001, example 1.13: the companion form of p(p + 1)/(p + 1)^2 --------------------------
#
# c = [-1, -1], A = [[0, 1], [-1, -2]]: cA = [1, 1] = -c, so [c; cA] has rank 1 and the mode -1
# is unobservable (right null vector of [A + I; c]: v = [1, -1]); the dual is controllable no more.


def test_example_1_13_controllable_form_hides_minus_1_from_the_output():
    m = controllable_form([1, 1, 0], [1, 2, 1])
    o = observability(m)
    np.testing.assert_allclose(o.matrix, [[-1, -1], [1, 1]], atol=0)
    assert o.rank == 1 and [md.value for md in o.modes] == [pytest.approx(-1)]
    assert dict(o.modes[0].weights) == pytest.approx({"q1": 0.5, "q2": 0.5})
    assert controllability(m).complete
    c = controllability(m.dual())
    assert c.rank == 1 and c.modes[0].value == pytest.approx(-1)


def test_a_shared_eigenvalue_hidden_in_two_ways_is_split_in_two_modes():
    # states a (controllable, observable, -1), b (controllable, unobservable, -2), c (uncontrollable, observable, -2)
    m = StateSpace(np.diag([-1.0, -2, -2]), [[1], [1], [0]], [[1, 0, 1]], [[0]], states="abc", inputs="u", outputs="y")
    k = kalman(m)
    kinds = sorted((md.kind, md.states) for md in k.hidden)
    assert kinds == [("uncontrollable", ("c",)), ("unobservable", ("b",))]
    assert k.dimensions == {
        "controllable_observable": 1,
        "controllable_unobservable": 1,
        "uncontrollable_observable": 1,
        "uncontrollable_unobservable": 0,
    }


def test_a_minimal_model_comes_back_unchanged():
    model = netc.compile(netc.load(SAMPLES / "course_series_rlc_ic_vc.cir"))
    assert model.minimal() is model
    assert kalman(model).hidden == ()


def test_minimal_model_states_are_named_combinations_of_the_physical_ones():
    m = netc.compile(netc.load(SAMPLES / "s1_ex1_11_rrlc_cancellation.cir")).minimal()
    (definition,) = m.definitions
    assert definition.startswith("q1 = ") and "v_C1" in definition and "i_L1" in definition
    assert "1 of 2 states" in m.notes[0]


def test_models_without_inputs_are_uncontrollable_everywhere():
    model = netc.compile(netc.load(SAMPLES / "s1_ex1_6_lightning_surge_unit.cir"))
    c = controllability(model)
    assert c.rank == 0 and sum(md.multiplicity for md in c.modes) + sum(md.value.imag > 0 for md in c.modes) == 3


# --- properties ---------------------------------------------------------------------------------


def kalman_form(seed: int, sizes: tuple[int, int, int, int], m: int = 1, p: int = 1) -> StateSpace:
    """A random model built in Kalman's form with parts of the given sizes, then hidden by a random T.

    Order (co, c-no, nc-o, nc-no); the zero blocks make the 2nd and 4th parts unobservable
    and the 3rd and 4th uncontrollable.
    """
    rng = np.random.default_rng(seed)
    a, b, c, d = sizes
    n = a + b + c + d
    A = rng.normal(size=(n, n)) * 0.5
    ia, ib, ic, id_ = (np.arange(sum(sizes[:k]), sum(sizes[: k + 1])) for k in range(4))
    for rows, cols in ((ia, ib), (ia, id_), (ic, ia), (ic, ib), (ic, id_), (id_, ia), (id_, ib)):
        A[np.ix_(rows, cols)] = 0.0
    for block in (ia, ib, ic, id_):
        if block.size:
            sub = A[np.ix_(block, block)]
            A[np.ix_(block, block)] = sub - (np.max(np.abs(np.linalg.eigvals(sub))) + 0.3 + rng.uniform(0, 1)) * np.eye(
                block.size
            )
    B = rng.normal(size=(n, m))
    B[np.concatenate([ic, id_]).astype(int)] = 0.0
    C = rng.normal(size=(p, n))
    C[:, np.concatenate([ib, id_]).astype(int)] = 0.0
    T = np.eye(n) + 0.3 * rng.normal(size=(n, n))
    Ti = np.linalg.inv(T)
    return StateSpace(
        Ti @ A @ T,
        Ti @ B,
        C @ T,
        rng.normal(size=(p, m)),
        states=[f"x{k}" for k in range(n)],
        inputs=[f"u{k}" for k in range(m)],
        outputs=[f"y{k}" for k in range(p)],
    )


def hankel_rank(model: StateSpace) -> int:
    """The numerical rank of the block Hankel matrix of the Markov parameters C A^k B (an independent check)."""
    A, B, C, _ = (np.asarray(M, dtype=float) for M in model.dense())
    n = A.shape[0]
    A = A / max(np.max(np.abs(np.linalg.eigvals(A)), initial=0.0), 1e-300)  # time scaling keeps the rank, bounds A^k
    markov, block = [], B
    for _ in range(2 * n):
        markov.append(C @ block)
        block = A @ block
    hankel = np.block([[markov[i + j] for j in range(n)] for i in range(n)])
    s = np.linalg.svd(hankel, compute_uv=False)
    scale = max(
        s[0] if s.size else 0.0, np.linalg.norm(C) * np.linalg.norm(B)
    )  # noise of exact zeros is ~1e-16 of this
    return int(np.count_nonzero(s > 1e-9 * scale))


sizes = st.tuples(st.integers(0, 3), st.integers(0, 2), st.integers(0, 2), st.integers(0, 2)).filter(
    lambda t: sum(t) > 0
)


@given(seed=st.integers(0, 2**32 - 1), parts=sizes, m=st.integers(1, 2), p=st.integers(1, 2))
def test_minimal_order_is_the_rank_of_the_hankel_matrix(seed, parts, m, p):
    model = kalman_form(seed, parts, m, p)
    minimal = model.minimal()
    assert minimal.shape[0] == hankel_rank(model) == parts[0]
    rng = np.random.default_rng(seed + 3)
    for s in rng.uniform(0.2, 3, 3) * np.exp(1j * rng.uniform(-1.5, 1.5, 3)):
        np.testing.assert_allclose(H(minimal, s), H(model, s), rtol=1e-9, atol=1e-10)


@given(seed=st.integers(0, 2**32 - 1), parts=sizes)
def test_the_four_parts_are_found(seed, parts):
    k = kalman(kalman_form(seed, parts))
    a, b, c, d = parts
    assert k.dimensions == {
        "controllable_observable": a,
        "controllable_unobservable": b,
        "uncontrollable_observable": c,
        "uncontrollable_unobservable": d,
    }
    count = lambda kind: sum(md.multiplicity * (2 if md.value.imag else 1) for md in k.hidden if md.kind == kind)  # noqa: E731
    assert (count("unobservable"), count("uncontrollable"), count("uncontrollable and unobservable")) == (b, c, d)


@given(seed=st.integers(0, 2**32 - 1), nodes=st.integers(1, 4))
def test_minimal_model_of_a_generated_circuit_keeps_its_transfer_matrix(seed, nodes):
    rc = generate(seed, n_nodes=nodes, kinds=("R", "C", "L", "V", "I"))
    model = netc.compile(netc.parse(rc.text))
    minimal = model.minimal()
    assert minimal.shape[0] <= model.shape[0] and minimal.inputs == model.inputs
    scale = float(np.max(np.abs(np.linalg.eigvals(model.A)), initial=1.0))
    A, B, C, D = (np.asarray(M, dtype=float) for M in model.dense())
    for s in scale * np.array([0.7 + 0.4j, 1.9j, 0.3 + 2.2j]):
        full = H(model, s)
        size = np.abs(D) + np.linalg.norm(C, axis=1)[:, None] * np.linalg.norm(B, axis=0)[None, :] / scale
        assert np.all(np.abs(H(minimal, s) - full) <= 1e-9 * np.maximum(np.abs(full), 1e-6 * size))


def test_observable_form_with_a_common_factor_is_uncontrollable():
    o = observable_form([1, 1, 0], [1, 2, 1])
    c = controllability(o)
    assert c.rank == 1 and c.modes[0].value == pytest.approx(-1)
    assert minimal_model(o).shape == (1, 1, 1)


@pytest.mark.parametrize("parts", [(2, 1, 1, 2), (1, 2, 1, 2)])
def test_minimal_order_on_the_random_profiles_seed_119(parts):
    test_minimal_order_is_the_rank_of_the_hankel_matrix.hypothesis.inner_test(seed=119, parts=parts, m=1, p=2)
