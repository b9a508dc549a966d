"""Conductances twelve decades apart: the compiled model keeps every one of them, against direct MNA solves.

A junction's gmin (1e-12 S) beside a 1-ohm collector resistance is a real
conductance, not rounding: the reduction may set an entry to zero only where
exact arithmetic makes it zero. Random circuits of ``tests.support.circuits``
get conductances multiplied by 1e12 or by 1e-12 (some resistors, the others
as they are; or every admittance of the circuit, a change of units), and the
model's C (sI - A)^-1 B + D must equal the independent dense MNA's response
at random s, each output judged on its own Skeel magnitude (what a 1e-9
relative perturbation of every MNA entry could change), never below 1e-12
of the largest response of its kind: an output that hears the source only
through a 1e-12 S conductance is judged at its own size, not the circuit's.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.linalg as la
import scipy.sparse as sp
from hypothesis import example, given
from hypothesis import strategies as st
from scipy.sparse.csgraph import maximum_bipartite_matching

import netc
from tests.compiler.test_properties import (
    POINTS,
    RTOL,
    _refined_solve,
    assert_responses_close,
    dense,
    descriptor_response,
    model_response,
    response_scale,
    sample_points,
)
from tests.compiler.test_unit_invariance import _AT_DC, _from_cards
from tests.support import dense_mna
from tests.support.circuits import RandomCircuit, circuits

#: every output judged on at least this fraction of the largest response of its kind
FLOOR = 1e-12
#: how far apart the conductances are moved
SPREAD = 1e12

RLC = circuits(min_nodes=2, max_nodes=4, kinds=("R", "C", "L", "V", "I", "G", "E"))


def with_conductances(circuit: RandomCircuit, factors) -> RandomCircuit:
    """The circuit with the conductance of its k-th resistor times ``factors[k]`` (its resistance divided)."""
    factors = iter(factors)
    parts = [dataclasses.replace(p, value=p.value / next(factors)) if p.kind == "R" else p for p in circuit.parts]
    return _rebuilt(circuit, parts)


def with_every_admittance(circuit: RandomCircuit, k: float) -> RandomCircuit:
    """The circuit with every admittance times k: conductances (1/R, VCCS gains) and capacitances times k,
    inductances divided by k (a change of units: the poles and the voltage transfer stay)."""
    scale = {"R": 1 / k, "G": k, "C": k, "L": 1 / k}
    parts = [dataclasses.replace(p, value=p.value * scale[p.kind]) if p.kind in scale else p for p in circuit.parts]
    return _rebuilt(circuit, parts)


def _rebuilt(circuit: RandomCircuit, parts) -> RandomCircuit:
    text = "\n".join([circuit.text.splitlines()[0], *(p.card for p in parts), ".end", ""])
    return dataclasses.replace(circuit, text=text, parts=tuple(parts), poles=dense_mna.poles(parts))


def mna_solve(descriptor, s: complex) -> tuple[np.ndarray, np.ndarray]:
    """(C + sF)(sE - A)^-1 B + D of the MNA descriptor, solved directly and refined in extended precision
    (a plain solve leaves 1e-17 where a response is exactly zero, which the fine floor would see), and
    each entry's Skeel magnitude."""
    E, A, B, C, F, D = (dense(getattr(descriptor, k)) for k in "EABCFD")
    M = s * E - A
    X = np.where(structurally_reached(M, B), _refined_solve(M, B.astype(complex)), 0.0)
    return (C + s * F) @ X + D, descriptor_response(descriptor, s)[1]


def structurally_reached(M: np.ndarray, B: np.ndarray) -> np.ndarray:
    """Where M^-1 B can be nonzero: x_j moves with input k only when the equation that fixes x_j (its row
    in a perfect matching of M's pattern) holds input k or an unknown that moves with it. Elsewhere the
    solution is exactly zero for every value of the entries (a block of the block triangular form
    that the input does not feed), though a pivoted solve mixes the blocks and leaves rounding there."""
    matched = maximum_bipartite_matching(sp.csr_array(M != 0), perm_type="row")  # matched[j]: the row fixing x_j
    reached = B[matched] != 0
    while True:
        grown = reached | ((M[matched] != 0).astype(int) @ reached.astype(int) > 0)
        if np.array_equal(grown, reached):
            return reached
        reached = grown


def check_model(circuit: RandomCircuit, draws) -> None:
    """The model equals the direct solve of the circuit's MNA descriptor (each output on its own scale;
    ``test_properties`` holds the descriptor against the independent dense MNA of ``tests.support``,
    whose plain solve would lose digits here)."""
    signals = [f"v({node})" for node in circuit.nodes]
    model = netc.compile(netc.parse(circuit.text), outputs=signals)
    j = model.inputs.index(circuit.input)
    for s in sample_points(circuit.poles, draws):
        got = model_response(model.A, model.B, model.C, model.D, s)[:, j]
        direct, magnitude = (m[:, j] for m in mna_solve(model.descriptor, s))
        scale = response_scale(direct, magnitude, signals, floor=FLOOR) + rounding_floor(model, s)[:, j] / RTOL
        assert_responses_close(got, direct, scale, signals, what=f"model vs direct MNA at s={s:.4g}")


def rounding_floor(model, s: complex) -> np.ndarray:
    """What rounding each entry of the model's (A, B, C, D) once can change in its response at s,
    eps (|C R| |A| |R B| + |C R| |B| + |C| |R B| + |D|) with R = (sI - A)^-1: an output that is the small
    difference of a state's term and the input's (1 - v(n1) behind a 1e16-ohm resistor) is resolved
    only that far by any state-space model in doubles."""
    A, B, C, D = (dense(m) for m in (model.A, model.B, model.C, model.D))
    floor = np.abs(D)
    if A.shape[0]:
        R = la.inv(s * np.eye(A.shape[0]) - A)
        CR, RB = np.abs(C @ R), np.abs(R @ B)
        floor = floor + CR @ np.abs(A) @ RB + CR @ np.abs(B) + np.abs(C) @ RB
    return np.finfo(float).eps * floor


#: the small-signal circuit of `tests.linearized.test_vs_ngspice`'s reverse-biased transistor (its linearization,
#: values rounded): n3 hears n1 only through the junctions' gmin conductances (1e-12 S) and capacitances, and the
#: internal collector c sits 1 ohm from n3; n1 is held by a forward-biased diode (3.1 S)
GMIN_BESIDE_ONE_OHM = """a reverse-biased transistor's small-signal circuit
V0 s0 0 AC 1
RS0 s0 n1 100
RG0 n1 0 1k
GD n1 0 n1 0 3.1
RC n3 c 1
GPI n1 n3 n1 n3 1e-12
GMU n1 n3 n1 c 1e-12
GCS c 0 c 0 1e-12
GO c n3 n1 c -1e-12
CBE n1 n3 0.77p
CBC n1 c 0.39p
CX2 n3 0 100p
RG2 n3 0 4.7k
.end
"""

#: random circuits that every admittance times 1e-12 (a change of units) broke: the sparse reduction refused
#: them, the dense one then gave a model 8e-5 off (v(3) exactly 1), judged the equations dependent, or said
#: v(3) needs dI1/dt; largest-entry equilibration had left the conductances at 1e-16 beside the sources' +-1
UNITS_AT_TWELVE_DECADES = [
    _from_cards(cards)
    for cards in (
        """
R1 0 3 11500.0
R2 3 4 261.0
R3 2 4 18900.0
R4 1 3 214.0
V1 1 0 DC 0.0 AC 1.0
G1 0 3 4 3 3.02e-05
R5 2 1 3720.0
C1 2 0 1.23e-07
E1 n1 0 2 3 0.844
R6 3 n1 14700.0
V2 3 4 DC 0.516
I1 2 0 DC 0.000233
L1 1 4 0.000146
""",
        """
R1 1 0 70100.0
R2 2 0 1860.0
R3 0 3 1690.0
V1 3 0 DC 0.0 AC 1.0
V2 3 1 DC -0.373
R4 0 2 252.0
I1 1 3 DC -0.000106
R5 3 n1 2850.0
C1 n1 0 8.75e-07
G1 0 2 3 2 -9.3e-05
E1 n2 2 3 0 0.513
R6 0 n2 21400.0
R7 1 n3 56500.0
L1 n3 3 1.31e-05
""",
        """
R1 0 3 112.0
R2 1 0 54700.0
R3 2 1 15400.0
V1 2 0 DC 0.0 AC 1.0
L1 1 0 3.36e-05
R4 2 n1 4210.0
C1 n1 0 7.93e-09
V2 3 1 DC -0.212
E1 n2 2 1 2 0.592
R5 0 n2 87600.0
R6 2 1 8940.0
I1 2 3 DC -7.02e-05
G1 1 2 1 3 6.01e-05
""",
    )
]


#: found by the random profile (seed 3471264012), R4 moved to 1.08e-9 ohm: nodes 1 and 2 (R2, R5, L1, G1) meet the
#: rest of the circuit only through the current source I1, so the AC input leaves v(1) and v(2) exactly zero, where
#: the pivoted reference solve, mixing the blocks, left 1e-17 (2.5e-6 of the outputs' floor)
ISLAND_BEHIND_A_CURRENT_SOURCE = _from_cards(
    """
R1 3 0 156.0
R2 0 1 293.0
R3 4 3 8060.0
R4 2 1 1080.0
V1 4 0 DC 0.0 AC 1.0
R5 0 2 3920.0
E1 n1 0 1 4 -0.888
R6 4 n1 5200.0
L1 2 0 0.000288
R7 4 n2 15300.0
C1 n2 0 7.47e-09
G1 1 2 1 0 -6.07e-05
I1 2 4 DC -0.000215
V2 4 3 DC 0.56
"""
)


@given(circuit=RLC, sign=st.sampled_from([-1, 1]), moved=st.lists(st.booleans(), min_size=40, max_size=40),
       draws=POINTS)  # fmt: skip
@example(circuit=ISLAND_BEHIND_A_CURRENT_SOURCE, sign=1, moved=[False] * 3 + [True] + [False] * 36,
         draws=[(0.0, 0.0), (0.0, 0.0), (1.0, 0.0)])  # fmt: skip
def test_resistors_twelve_decades_from_the_others_keep_their_effect(circuit, sign, moved, draws):
    check_model(with_conductances(circuit, [SPREAD ** (sign * m) for m in moved]), draws)


@given(circuit=RLC, sign=st.sampled_from([-1, 1]), draws=POINTS)
@example(circuit=UNITS_AT_TWELVE_DECADES[0], sign=-1, draws=_AT_DC)
@example(circuit=UNITS_AT_TWELVE_DECADES[1], sign=-1, draws=_AT_DC)
@example(circuit=UNITS_AT_TWELVE_DECADES[2], sign=-1, draws=_AT_DC)
def test_every_admittance_scaled_by_1e12_or_1e_12_gives_the_mna_solve(circuit, sign, draws):
    check_model(with_every_admittance(circuit, SPREAD**sign), draws)


def test_a_gmin_beside_a_one_ohm_resistance_is_kept():
    # regression: entries below 1e-12 of their bound were cleaned as rounding; v(n3) at 1 Hz came out 13 % off
    model = netc.compile(netc.parse(GMIN_BESIDE_ONE_OHM), outputs=["v(n1)", "v(n3)", "v(c)"])
    for f in (1.0, 1e3, 1e6):
        s = 2j * np.pi * f
        reference, magnitude = mna_solve(model.descriptor, s)
        got = model_response(model.A, model.B, model.C, model.D, s)
        scale = np.maximum(np.abs(reference[:, 0]), magnitude[:, 0]) + rounding_floor(model, s)[:, 0] / RTOL
        assert_responses_close(got[:, 0], reference[:, 0], scale, model.outputs, what=f"f = {f:g} Hz")


#: found by the random profile: R3 and R4 moved to 1e15 ohms leave L1's node 3 held only by them (a supernode
#: with n2 through E1): every current source and G1 meet L1's cutset, and only 1e-15 S stop it being one
PETAOHM_CUTSET = _from_cards(
    """
R1 1 0 87100.0
R2 2 0 91800.0
R3 4 1 1090000000000000.0
R4 1 3 684000000000000.0
V1 1 0 DC 0.0 AC 1.0
R5 2 0 130.0
L1 2 3 0.00206
R6 0 n1 8910.0
C1 n1 1 3.49e-08
I1 3 1 DC -0.000132
V2 1 2 DC -0.188
G1 1 4 2 0 0.000157
E1 n2 3 0 2 -0.269
R7 4 n2 330.0
"""
)


def test_an_inductor_held_only_by_petaohm_resistors_stays_a_state():
    # regression: the sparse reduction refused the block of nodes 3, 4, n2 (its condition 5e12 after
    # equilibration, the 1/330 S entries cancelling exactly in the supernode's KCL) and the dense one took
    # L1 for a cutset: "v(4) depends on dV1/dt, dI1/dt, dV2/dt"
    check_model(PETAOHM_CUTSET, [(0.0, 0.0), (0.5, 1.0), (1.0, -1.2)])
    model = netc.compile(netc.parse(PETAOHM_CUTSET.text), outputs=["v(4)"])
    assert sorted(model.states) == ["i_L1", "v_C1"]
    # closed form: with the sources off, node 3 (and n2 = v(3) through E1) sees R4 || (R7 + R3) to ground,
    # so L1's pole is -R/L; C1's is -1/(R6 C1). The MNA stamps node 4's diagonal as 1/330 + 1/R3 in doubles,
    # which keeps 1/R3 only to eps (1/330) / (1/R3): L1's pole is defined to that share of 1/R
    r = 1 / (1 / 684e12 + 1 / (1090e12 + 330.0))
    stamped = np.finfo(float).eps * (1 / 330.0) / (1 / 1090e12) * (r / 1090e12)
    poles = np.sort(np.linalg.eigvals(dense(model.A)).real)
    assert poles[0] == pytest.approx(-r / 0.00206, rel=2 * stamped)
    assert poles[1] == pytest.approx(-1 / (8910.0 * 3.49e-8), rel=1e-12)


#: found by the random profile (test_resistors_twelve_decades_from_the_others_keep_their_effect): one resistor at
#: 1e-10 ohm beside ohms to kilohms sends each circuit to the dense reduction, whose decisions are taken against
#: norms that such a conductance dominates
DENSE_AT_TWELVE_DECADES = {
    # R4 (1.2e-10 ohm) across C1: a pole near -1.4e17 beside -1.4e5; "v(1) depends on dV1/dt, dV2/dt, dI1/dt"
    "derivatives": "R1 0 4 101.0\nR2 4 3 57800.0\nR3 2 0 61700.0\nR4 1 3 1.2e-10\nV1 4 0 DC 0.0 AC 1.0\n"
    "L1 3 0 8.29e-05\nG1 3 2 1 3 2.16e-05\nC1 3 1 5.79e-08\nV2 2 3 DC -0.828\nI1 2 0 DC -0.000262\n"
    "E1 n1 4 3 2 -0.232\nR5 0 n1 22900.0\nR6 2 3 463.0",
    # R6 (4.63e-10 ohm) across V2: C1's row of T in the zeta coordinates is 1.4e-9 of its equilibrated P row,
    # below select_states' 1e-8, though T is well conditioned once its rows are scaled: "2 modes but 1 state"
    "states": "R1 0 4 101.0\nR2 4 3 57800.0\nR3 2 0 61700.0\nR4 1 3 120.0\nV1 4 0 DC 0.0 AC 1.0\n"
    "L1 3 0 8.29e-05\nG1 3 2 1 3 2.16e-05\nC1 3 1 5.79e-08\nV2 2 3 DC -0.828\nI1 2 0 DC -0.000262\n"
    "E1 n1 4 3 2 -0.232\nR5 0 n1 22900.0\nR6 2 3 4.63e-10",
    # R6 (1.52e-10 ohm) from node 3 to E1's output: the algebraic rows' smallest singular value is 3e-11 of the
    # largest (the supernode's KCL, where the 6.6e9 S entries cancel exactly): "the algebraic equations are dependent"
    "algebraic": "R1 4 0 17100.0\nR2 4 2 1990.0\nR3 2 1 24400.0\nR4 3 1 3200.0\nV1 4 0 DC 0.0 AC 1.0\n"
    "L1 1 4 0.000914\nI1 4 3 DC 0.000132\nR5 4 3 163.0\nE1 n1 1 1 0 -0.367\nR6 3 n1 1.52e-10\n"
    "G1 3 2 4 3 3.57e-05\nC1 1 3 1.89e-08\nV2 4 2 DC -0.801\nI2 0 4 DC -0.000285",
}


@pytest.mark.parametrize("which", sorted(DENSE_AT_TWELVE_DECADES))
def test_one_resistor_twelve_decades_below_the_others_in_the_dense_reduction(which):
    # regression: an SVD compressed E's zero rows and ranked the algebraic rows against norms the 1e10 S
    # conductance dominates; the exact elimination (``states.pencil``) keeps every mode
    check_model(_from_cards(DENSE_AT_TWELVE_DECADES[which]), [(0.0, 0.0), (0.5, 1.0), (1.0, -1.2)])
