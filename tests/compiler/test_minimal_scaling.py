"""The minimal realization does not depend on units: scaling the states, the inputs and the outputs by
powers of ten across 30 decades keeps its order, and its transfer function stays the circuit's (the
direct solve of the MNA equations, scaled as the inputs and outputs were)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as la
from hypothesis import given
from hypothesis import strategies as st

import netc
from netc.compiler.lti.model import StateSpace
from tests.compiler.test_properties import dense, descriptor_response

SAMPLES = Path(__file__).resolve().parents[2] / "samples"

# A chain of transconductance stages, each R || L driven by the stage before (ngspice's pz2 shape):
# v_k = R_k s L / (s L + R_k) * v_(k-1), so v(4)/I1 = R1 R2 R3 R4 s^4 / prod(s + R_k / L), four poles.
# A fifth stage driven by v(4) is not seen at v(4): five states, minimal order 4.
CHAIN = "\n".join(
    ["gm chain", "I1 1 0 AC 1", "R1 1 0 1e6", "L1 1 0 1"]
    + [card for k in range(2, 6) for card in (f"G{k} {k} 0 {k - 1} 0 1", f"R{k} {k} 0 1e6", f"L{k} {k} 0 1")]
    + [""]
)

#: (netlist text, output, order of the minimal realization: derived beside each)
CASES = {
    "gm-chain": (CHAIN, "v(4)", 4),
    # seed 001, example 1.11 with R1 C = L/R2: H = 0.5 s/(s + 1), the mode at -2 uncontrollable
    "rrlc-cancellation": ((SAMPLES / "s1_ex1_11_rrlc_cancellation.cir").read_text(), "i(R2)", 1),
}

DECADES = st.integers(-15, 15)


def _compiled(name: str):
    text, output, order = CASES[name]
    circuit = netc.parse(text)
    model = netc.compile(circuit, outputs=[output])
    return model, netc.descriptor(circuit, outputs=[output]), order


def _check(name: str, states: list[int], inputs: int, outputs: int) -> None:
    """The minimal realization of the model with states, inputs and outputs scaled by these powers of ten."""
    model, descriptor, order = _compiled(name)
    A, B, C, D = (dense(M).astype(float) for M in model.dense())
    t = 10.0 ** np.array(states, dtype=float)  # x = T x', T = diag(t): A' = T^-1 A T, B' = T^-1 B, C' = C T
    scaled = StateSpace(
        A * t[None, :] / t[:, None],
        B * 10.0**inputs / t[:, None],
        C * t[None, :] * 10.0**outputs,
        D * 10.0 ** (inputs + outputs),
        states=model.states,
        inputs=model.inputs,
        outputs=model.outputs,
    )
    minimal = scaled.minimal()
    assert minimal.shape[0] == order
    Am, Bm, Cm, Dm = (dense(M).astype(float) for M in minimal.dense())
    poles = np.abs(np.linalg.eigvals(A))
    for w in (0.37, 1.3, 4.1):
        s = complex(w * poles.max(), 0.6 * w * poles.min())
        want, size = descriptor_response(descriptor, s)
        got = Cm @ np.linalg.solve(s * np.eye(order) - Am, Bm.astype(complex)) + Dm
        factor = 10.0 ** (inputs + outputs)
        assert abs(got[0, 0] - factor * want[0, 0]) <= 1e-8 * factor * max(abs(want[0, 0]), 1e-12 * size[0, 0])


# the chain's MNA matrix is graded (a factor 1e6 a stage): its condition number is huge, yet the
# solve is accurate entry by entry, which is what the comparison uses
@pytest.mark.filterwarnings("ignore::scipy.linalg.LinAlgWarning")
@pytest.mark.parametrize("name", sorted(CASES))
@given(data=st.data(), inputs=DECADES, outputs=DECADES)
def test_the_minimal_order_and_response_do_not_depend_on_units(name, data, inputs, outputs):
    n = _compiled(name)[0].shape[0]
    _check(name, data.draw(st.lists(DECADES, min_size=n, max_size=n)), inputs, outputs)


# Found by the random profile: inputs by 1e-13 and outputs by 1e-12 made B ~1e11 and C ~1e-6
# beside A ~1e6, and balancing [[A, B], [C, 0]] as it was then left the last two stages of the
# chain coupled by 0.03 (against 1e6 elsewhere): the staircase kept them with a weak block and
# the response lost six digits (3e-7). B's columns and C's rows now enter the balance at ||A||.
@pytest.mark.filterwarnings("ignore::scipy.linalg.LinAlgWarning")
def test_the_gm_chain_with_inputs_and_outputs_in_tiny_units_keeps_its_digits():
    _check("gm-chain", [-15, -2, -15, 12, 15], inputs=-13, outputs=-12)


#: a random circuit (found by an independent verification): poles from -2.6e3 to -1.2e10, and a state (C3's)
#: that nothing reads, driven through a rounding-size entry of B, which the balancing scales to 1e20
SPREAD = """random linear circuit seed 16
Rt1 n1 0 384.118189
Rt2 n2 n1 3.66811508
Rt3 n3 n1 5358.63567
Rt4 n4 n1 1.34874553
Rt5 n5 n1 133136.516
Rt6 n6 n5 1.84427337
G1 n1 n3 n4 n1 -0.00207241
R1 n1 n5 234.133676
C1 n1 n4 6.25274015e-11
G2 n5 n6 n2 n6 -8.38895e-05
E1 x1 0 n1 n5 -2.28365
Re1 x1 n4 2.87828023
C2 n3 n1 1.10625773e-08
L1 n2 x2 0.589511235
Rl1 x2 n5 2955.38585
C3 0 n6 5.9111296e-07
Vin1 x3 0 DC 0 AC 1.05677 -159.132
Rin1 x3 n4 3111.48062
Vin2 x4 0 DC 0 AC 1.44739 53.6533
Rin2 x4 n1 53507.5458
Iin1 n5 0 DC 0 AC 0.000605378 176.113
"""


def test_slow_poles_beside_a_fast_one_are_kept_whatever_the_balance_makes_of_a_state_nothing_reads():
    """The poles of v(n4)/Iin1 were -1.2e10 and 0 (x3): a pole counted as zero below 1e-14 of the balanced A's
    norm, which the unread state had made 4e20. Now H is the descriptor's and its poles are the pencil's."""
    circuit = netc.parse(SPREAD)
    [tf] = netc.transfer_functions(circuit, inputs=["Iin1"], outputs=["v(n4)"])
    descriptor = netc.compile(circuit, inputs=["Iin1"], outputs=["v(n4)"]).descriptor
    pencil = la.eigvals(dense(descriptor.A), dense(descriptor.E))
    finite = pencil[np.isfinite(pencil)]
    assert len(tf.poles) >= 3
    for pole in tf.poles:
        assert np.min(np.abs(finite - pole)) <= 1e-8 * abs(pole), pole
    for w in (1e2, 3e3, 1e5, 1e8, 1e11):
        expected = descriptor_response(descriptor, 1j * w)[0][0, descriptor.inputs.index("Iin1")]
        assert abs(tf(1j * w) - expected) <= 1e-8 * abs(expected), w
