"""The minimal realization does not depend on units: scaling the states, the inputs and the outputs by
powers of ten across 30 decades keeps its order, and its transfer function stays the circuit's (the
direct solve of the MNA equations, scaled as the inputs and outputs were)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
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


# the chain's MNA matrix is graded (a factor 1e6 a stage): its condition number is huge, yet the
# solve is accurate entry by entry, which is what the comparison uses
@pytest.mark.filterwarnings("ignore::scipy.linalg.LinAlgWarning")
@pytest.mark.parametrize("name", sorted(CASES))
@given(data=st.data(), inputs=DECADES, outputs=DECADES)
def test_the_minimal_order_and_response_do_not_depend_on_units(name, data, inputs, outputs):
    model, descriptor, order = _compiled(name)
    A, B, C, D = (dense(M).astype(float) for M in model.dense())
    n = A.shape[0]
    states = np.array(data.draw(st.lists(DECADES, min_size=n, max_size=n)), dtype=float)
    t = 10.0**states  # x = T x', T = diag(t): A' = T^-1 A T, B' = T^-1 B, C' = C T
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
