"""Units do not decide anything: scaled circuits give the models the scaling predicts, over twelve decades of k.

Impedance scaling by k (R, L and H by k; C and G by 1/k; E, F, K and the sources as they are)
multiplies every voltage by k for a given current and leaves every ratio of like quantities alone:

    H_k(s) = k^([output is a voltage] - [input is a voltage source]) H(s),

so a transfer function from a voltage source to a node voltage is unchanged, from a current source
to a node voltage (an impedance) is k times larger, from a voltage source to a current 1/k times.
The poles do not move.

Time scaling by k (L and C by k; everything else as it is) stretches time: every d/dt picks up a
1/k, so  H_k(s) = H(k s),  the poles move to p / k, the DC gains stay, and a u^(j) coefficient of an
improper output is k^j times larger.

Both must hold for the compiled models to 1e-9 of the response's scale (as in ``test_properties``),
and every decision (which candidates are states, which outputs need input derivatives) must be the
same, for k from 1e-6 to 1e6 on random circuits with physical values (ohms to megohms, pF to uF, nH to H),
capacitor loops, inductor cutsets and controlled sources. k is drawn off the powers of two, whose
scalings are exact in floating point and would hide the rounding of a scaled value.
"""

from __future__ import annotations

import dataclasses
from collections import Counter

import numpy as np
import scipy.linalg as la
from hypothesis import example, given
from hypothesis import strategies as st

import netc
from netc.compiler.compile import reduce_circuit
from tests.compiler.test_properties import (
    POINTS,
    RTOL,
    assert_responses_close,
    column_scales,
    dense,
    descriptor_response,
    model_response,
    sample_points,
    unit_response,
)
from tests.support import dense_mna
from tests.support.circuits import DEGENERATE, KINDS, Part, RandomCircuit, circuits, topological_order

#: how each kind's value scales with the impedance (power of k) and with time (power of k)
IMPEDANCE = {"R": 1, "L": 1, "H": 1, "C": -1, "G": -1}
TIME = {"L": 1, "C": 1}

#: random circuits with everything: controlled sources, couplings, capacitor loops, inductor cutsets
EVERYTHING = circuits(min_nodes=2, max_nodes=4, kinds=KINDS, degenerate=DEGENERATE, extreme=True)

#: k = 10^e for e in [-6, 6], never a power of two
SCALES = st.floats(-6.0, 6.0).map(lambda e: 10.0**e).filter(lambda k: abs(np.log2(k) - round(np.log2(k))) > 1e-3)


def _from_cards(cards: str) -> RandomCircuit:
    """The RandomCircuit of a generated netlist's cards (the generator's own card formats)."""
    parts = []
    for f in (line.split() for line in cards.strip().splitlines()):
        name, kind = f[0], f[0][0]
        if kind == "K":
            parts.append(Part(name, kind, (), float(f[3]), (f[1], f[2])))
        elif kind in "VI":
            parts.append(Part(name, kind, (f[1], f[2]), float(f[4]), (), float(f[6]) if "AC" in f else 0.0))
        else:
            control = {"E": 2, "G": 2, "F": 1, "H": 1}.get(kind, 0)
            parts.append(Part(name, kind, (f[1], f[2]), float(f[-1]), tuple(f[3 : 3 + control])))
    count = Counter(p.kind for p in parts)
    return RandomCircuit(
        text="\n".join(["random linear circuit for netc tests", *(p.card for p in parts), ".end", ""]),
        parts=tuple(parts),
        nodes=tuple(dict.fromkeys(n for p in parts for n in p.nodes if n != "0")),
        input=next(p.name for p in parts if p.ac),
        n_capacitors=count["C"],
        n_inductors=count["L"],
        expected_order=topological_order(parts),
        poles=dense_mna.poles(parts),
    )


#: the random profile's circuit (seed 3745501000) whose i(VS1) had a u' term of 1.4e-41 (exactly zero:
#: i(VS1) = -(v_C5 + u_VS1) / R9) in some units and none in others: the sparse reduction judged it only
#: against its own bound, which a block inverse's cancellation made as tiny as the noise
SENSE_THROUGH_A_CAPACITOR = _from_cards("""
R1 0 1 3.02
R2 0 2 133000.0
R3 3 0 14400.0
R4 0 4 8.66
V1 1 0 DC 0.0 AC 1.0
C1 1 0 2.57e-08
C2 1 0 2.51e-06
C3 0 4 1.11e-11
C4 4 1 3.38e-12
L1 3 n1 0.623
L2 n1 4 9.48e-07
L3 n2 1 0.00135
L4 n2 4 1.84e-06
R5 3 n3 5.37
L5 n2 n3 4.97e-06
I1 1 n4 DC -0.000244
L6 n4 3 1.67e-07
F1 0 2 V1 -0.102
E1 n5 2 4 0 -0.205
R6 1 n5 1050000.0
L7 3 2 2.03e-07
R7 1 n6 14200.0
L8 n6 0 4.96e-06
R8 2 n7 3.67
V2 n7 4 DC -0.344
C5 2 3 9.76e-09
I2 0 1 DC -0.000121
VS1 3 n8 DC 0.0
R9 n8 2 16100.0
H1 n9 3 VS1 1320.0
R10 0 n9 2320000.0
G1 2 4 0 1 0.000129
R11 4 0 47000.0
K1 L7 L4 -0.577
K2 L5 L8 -0.887
K3 L6 L3 0.62
""")
_AT_DC = [(0.0, 0.0)] * 3

#: the random profile's circuit (seed 2307215606) whose i(V2) had a V1' term of about 1e-16 k (exactly zero:
#: nodes 1, 3 and 4 carry a floating network of C2, C3 and C4, 1.74 uF beside 4 pF, which holds no net
#: charge) at k = 10 and none at k = 1: the rounding of C2 + C4 breaks that identity, and the solve's
#: condition carries it above the threshold of the output's scale in some units and not in others
FLOATING_CAPACITOR_NETWORK = _from_cards("""
R1 1 0 2020.0
R2 1 3 1850000.0
R3 4 0 6.39
R4 3 2 221.0
V1 2 0 DC 0.0 AC 1.0
C1 2 0 8.89e-06
C2 3 4 4.31e-12
C3 4 1 3.52e-12
C4 1 3 1.74e-06
L1 4 n1 1.65e-09
L2 n1 2 2.01e-08
L3 n2 0 6.68e-05
R5 4 n3 3120.0
L4 n2 n3 8.88e-08
R6 4 n4 421.0
L5 n2 n4 0.271
I1 2 n5 DC 0.000267
L6 n5 4 3.31e-06
V2 1 2 DC -0.499
R7 1 n6 17200.0
L7 n6 0 3.43e-09
VS1 1 n7 DC 0.0
R8 n7 0 139.0
H1 n8 1 VS1 2190.0
R9 3 n8 2500.0
L8 1 3 1.57e-06
R10 2 n9 5.48
C5 n9 4 1.96e-08
F1 1 4 V1 0.732
G1 0 4 4 0 -2.59e-05
R11 3 2 1620.0
E1 n10 0 4 2 0.834
R12 4 n10 1840000.0
I2 2 1 DC 0.000155
K1 L8 L2 0.612
K2 L6 L5 0.676
K3 L4 L3 -0.419
""")


def scaled(circuit, k: float, powers: dict[str, int]) -> str:
    """The circuit's netlist with each element's value times k to the power its kind has in ``powers``."""
    parts = [
        dataclasses.replace(p, value=p.value * k ** powers[p.kind]) if p.kind in powers else p for p in circuit.parts
    ]
    return "\n".join([circuit.text.splitlines()[0], *(p.card for p in parts), ".end", ""])


def _response(reduced, s: complex) -> tuple[np.ndarray, np.ndarray]:
    """The model's C (sI - A)^-1 B + sum_k D_k s^k, and the rounding floor of that representation:
    eps (|C R| |A| |R B| + |C R| |B| + |C| |R B| + sum_k |D_k| |s|^k), R = (sI - A)^-1, what rounding
    each entry of (A, B, C, D) once can change. A model whose states are shifted by an input
    (x~ = z - B1 u) can have a large B = B0 + A B1 whose terms cancel in the response: then even the
    exact model rounded to doubles is that far off, and no reduction can do better."""
    model = reduced.shifted
    value = model_response(model.A, model.B, model.C, model.D[0], s, model.D[1:])
    A, B, C = dense(model.A), dense(model.B), dense(model.C)
    floor = sum(np.abs(dense(Dk)) * abs(s) ** k for k, Dk in enumerate(model.D))
    if A.shape[0]:
        R = la.inv(s * np.eye(A.shape[0]) - A)
        CR, RB = np.abs(C @ R), np.abs(R @ B)
        floor = floor + CR @ np.abs(A) @ RB + CR @ np.abs(B) + np.abs(C) @ RB
    return value, np.finfo(float).eps * floor


def _decisions(reduced) -> tuple:
    """What the reduction decided: the states, and the outputs that need which input derivatives."""
    return reduced.states, reduced.shifted.derivative_outputs()


def _check_scaled(circuit, k: float, draws, *, factors: np.ndarray, s_scale: float) -> None:
    """The scaled circuit's model at s / s_scale, divided by ``factors`` (outputs x inputs), equals the
    original's model and the original's MNA solve at s."""
    signals = circuit.signals
    original = reduce_circuit(netc.parse(circuit.text), signals)
    powers = IMPEDANCE if s_scale == 1.0 else TIME
    other = reduce_circuit(netc.parse(scaled(circuit, k, powers)), signals)
    assert _decisions(other) == _decisions(original), f"k = {k:.6g}"
    descriptor = original.descriptor
    for s in sample_points(circuit.poles, draws):
        reference, magnitude = descriptor_response(descriptor, s, refined=True)
        scales = column_scales(
            reference, magnitude, descriptor.outputs, descriptor.inputs, unit_response(descriptor, s)
        )
        ours, our_floor = _response(original, s)
        theirs, their_floor = (m / factors for m in _response(other, s / s_scale))
        for j, source in enumerate(descriptor.inputs):
            what = f"k = {k:.6g}, s = {s:.4g}, input {source}"
            for name, got, floor in (("original", ours, our_floor), ("scaled", theirs, their_floor)):
                # judged on RTOL of the response's scale, widened by the model's own rounding floor
                scale = scales[:, j] + floor[:, j] / RTOL
                assert_responses_close(got[:, j], reference[:, j], scale, signals, what=f"{name}, {what}")


@given(circuit=EVERYTHING, k=SCALES, draws=POINTS)
@example(circuit=SENSE_THROUGH_A_CAPACITOR, k=10.0, draws=_AT_DC)
def test_impedance_scaling_scales_each_transfer_function_as_predicted(circuit, k, draws):
    outputs = np.array([signal.startswith("v") for signal in circuit.signals], dtype=float)
    inputs = np.array([p.kind == "V" for p in circuit.parts if p.kind in "VI"], dtype=float)
    factors = k ** (outputs[:, None] - inputs[None, :])
    _check_scaled(circuit, k, draws, factors=factors, s_scale=1.0)


@given(circuit=EVERYTHING, k=SCALES, draws=POINTS)
@example(circuit=SENSE_THROUGH_A_CAPACITOR, k=float(np.sqrt(10.0)), draws=_AT_DC)
@example(circuit=FLOATING_CAPACITOR_NETWORK, k=10.0, draws=_AT_DC)
def test_time_scaling_evaluates_each_transfer_function_at_k_s(circuit, k, draws):
    count = sum(1 for p in circuit.parts if p.kind in "VI")
    _check_scaled(circuit, k, draws, factors=np.ones((len(circuit.signals), count)), s_scale=k)


def graded_eigvals(A: np.ndarray) -> np.ndarray:
    """The eigenvalues of A after a diagonal balance of its off-diagonal part (EISPACK's ``balanc``).

    LAPACK's balance counts the diagonal in each row's and column's norm, so a diagonal entry of 2e15
    declares its row balanced and leaves off-diagonal entries of 1e11 beside others of 1e-2; the QR
    algorithm then moves a pole of 360 by 2e3 (1e-12 of the largest, not the 1e-15 of a backward-stable
    eigensolver on a balanced matrix). The diagonal is invariant under a diagonal similarity and has no
    business in the balance."""
    _, (scaling, order) = la.matrix_balance(A - np.diag(np.diag(A)), permute=True, separate=True)
    permuted = A[np.ix_(order, order)]
    return la.eigvals(permuted / scaling[:, None] * scaling[None, :])


#: found by the random profile: poles from 360 to 1.9e15 rad/s, two pairs of coupled coils, an inductor
#: cutset. The model's A is right (its eigenvalues in 60 digits are the MNA pencil's to 1e-9); LAPACK's
#: eigenvalues of it put a pole at +3.9e3 where it is -360 (see ``graded_eigvals``)
POLES_THIRTEEN_DECADES_APART = _from_cards(
    """
R1 1 0 504.0
R2 2 1 1100.0
V1 1 0 DC 0.0 AC 1.0
C1 1 0 3.62e-09
C2 1 0 3.7e-08
C3 0 2 4.14e-08
C4 2 1 8.97e-11
R3 1 n1 4.7
L1 n1 n2 5.87e-06
L2 n2 0 3.62e-07
L3 n3 2 0.221
L4 n3 0 0.0134
R4 2 n4 101.0
L5 n3 n4 6.93e-08
I1 2 n5 DC -0.000293
L6 n5 0 0.00639
R5 1 n6 4540.0
V2 n6 0 DC -0.304
R6 2 n7 196.0
C5 n7 1 8.77e-12
G1 1 0 1 2 -5.82e-05
I2 2 1 DC -0.000202
R7 1 2 574.0
R8 0 n8 3430000.0
L7 n8 2 2.81e-09
VS1 0 n9 DC 0.0
R9 n9 1 212.0
F1 0 2 VS1 -0.456
VS2 2 n10 DC 0.0
R10 n10 1 8160000.0
H1 n11 1 VS2 -487.0
R11 0 n11 35300.0
R12 1 n12 3900000.0
L8 n12 2 0.28
E1 n13 1 2 1 0.728
R13 0 n13 242000.0
K1 L4 L1 0.638
K2 L7 L3 -0.607
"""
)


@given(circuit=circuits(min_nodes=2, max_nodes=4, kinds=KINDS, degenerate=DEGENERATE, extreme=True), k=SCALES)
@example(circuit=POLES_THIRTEEN_DECADES_APART, k=10.0**1.5)
def test_time_scaling_divides_the_poles_by_k_and_keeps_the_dc_gains(circuit, k):
    signals = [f"v({n})" for n in circuit.nodes]
    original = reduce_circuit(netc.parse(circuit.text), signals)
    other = reduce_circuit(netc.parse(scaled(circuit, k, TIME)), signals)
    A, Ak = dense(original.shifted.A), dense(other.shifted.A)
    if A.shape[0] == 0:
        assert Ak.shape[0] == 0
        return
    poles, moved = graded_eigvals(A), graded_eigvals(Ak) * k
    size = np.abs(poles).max()
    for pole in poles:  # each pole has its image; rounding moves a pole by ~1e-13 of the largest
        assert np.min(np.abs(moved - pole)) <= 1e-7 * abs(pole) + 1e-12 * size, (pole, moved)
    (gain, floor), (gain_k, floor_k) = _response(original, 0.0), _response(other, 0.0)
    # a DC gain is judged on the size of the terms it is made of (|C A^-1| |B| + |D|), as 1e-9 of each and
    # never on less than 1e-2 of the largest of its input's column, nor 1e-4 of the largest for a source
    # of its kind (a column that is zero by structure: as ``column_scales`` does), widened by the rounding
    # floors of the two models (an exact zero behind capacitors is only as exact as A's entries let it be)
    B, C, D = (dense(m) for m in (original.shifted.B, original.shifted.C, original.shifted.D[0]))
    size = np.abs(C) @ np.abs(la.solve(A, B)) + np.abs(D)
    columns = size.max(axis=0, initial=0)
    kind = np.array([name[0].upper() for name in original.descriptor.inputs])
    for letter in set(kind):
        columns[kind == letter] = np.maximum(columns[kind == letter], 1e-2 * columns[kind == letter].max())
    # and never finer than the rounding of the model's largest gain: a column that is zero by structure
    # came out 6e-33 once time was scaled (random profile, seed 3621782634)
    tolerance = RTOL * np.maximum(size, 1e-2 * columns[None, :]) + floor + floor_k + 1e-15 * size.max(initial=0)
    assert np.all(np.abs(gain_k - gain) <= tolerance), (gain, gain_k)
