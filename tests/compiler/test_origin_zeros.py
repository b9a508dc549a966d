"""Zeros at the origin survive: a k-fold zero at s = 0 is not split by rounding into a ring around it.

The circuits are ngspice's pz2 shape: stages of R || L, each driven by a
transconductance from the stage before, so v(k)/I has k zeros at s = 0 and
the poles -R_j/L_j (closed form: v_k = -Z_k v_(k-1), Z = R sL / (R + sL)).
Rounding of A by e moves a k-fold zero by e^(1/k) of A's size: with stages
of 1e6 the third output read zeros at 6 and -3 +- 5.2j and H(0) = 218 for 0.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import netc
from netc.compiler.mna.origin import origin_zero_counts
from tests.compiler.test_properties import TRANSFER_DRIFT, descriptor_response


def _chain(resistances: list[float], inductances: list[float]) -> str:
    cards = ["gm chain", "I1 1 0 AC 1", f"R1 1 0 {resistances[0]:.6g}", f"L1 1 0 {inductances[0]:.6g}"]
    for k in range(2, len(resistances) + 1):
        cards += [
            f"G{k} {k} 0 {k - 1} 0 1",
            f"R{k} {k} 0 {resistances[k - 1]:.6g}",
            f"L{k} {k} 0 {inductances[k - 1]:.6g}",
        ]
    return "\n".join([*cards, ".end", ""])


def _closed_form(resistances: list[float], inductances: list[float], k: int, s: complex) -> complex:
    value = 1.0 + 0j
    for r, inductance in zip(resistances[:k], inductances[:k]):
        value *= -r * s * inductance / (r + s * inductance)
    return value


def test_ngspice_pz2_chain_keeps_every_zero_at_the_origin_and_every_pole():
    """Four stages of 1e6 || 1 H (ngspice's tests/polezero/pz2.cir): v(k)/I1 = (-1)^k 1e6^k s^k / (s + 1e6)^k."""
    functions = netc.transfer_functions(
        netc.parse(_chain([1e6] * 4, [1.0] * 4)), outputs=[f"v({k})" for k in range(1, 5)]
    )
    for k, h in enumerate(functions, start=1):
        assert h.zeros.tolist() == [0] * k, (k, h.zeros)
        assert np.allclose(h.poles, -1e6, rtol=1e-12, atol=0), (k, h.poles)
        assert h.dc_gain == 0
        for s in (1j, 1e3j, 1e6j, 1e9j):
            want = _closed_form([1e6] * 4, [1.0] * 4, k, s)
            assert abs(h(s) - want) <= 1e-9 * abs(want), (k, s, h(s), want)


#: (resistances, inductances) the random profile found, each once wrong: a zero or a pole lost or moved
FOUND = [
    ([1, 1, 1e5, 1], [1, 1, 1, 1]),  # a fifth zero at -2.4e8 beside the four at 0
    ([1, 1, 1], [1, 1e-7, 1]),  # -1 twice, one copy dropped as hidden; two zeros at |s| = 1
    ([1, 1], [1, 1e-9]),  # the mode at -1 dropped as hidden: H at s = j is 7e-10, its bound was 2e4
    ([1e4, 1e2, 10, 1], [1, 1, 1, 1]),  # the fourth Taylor coefficient's rounding taken for a value
    ([1, 1, 1], [1, 1e-3, 1e-9]),  # the mode at -1 dropped: H there is 7e-13 of the feedthrough
]


def _check(resistances: list[float], inductances: list[float]) -> None:
    """v(n)/I1 has n zeros at 0, the poles -R/L, and answers as its closed form from far below them to above;
    the model of v(n) is minimal (n states)."""
    n = len(resistances)
    circuit = netc.parse(_chain(resistances, inductances))
    (h,) = netc.transfer_functions(circuit, outputs=[f"v({n})"])
    assert netc.compile(circuit, outputs=[f"v({n})"]).minimal().shape[0] == n
    poles = sorted(-r / inductance for r, inductance in zip(resistances, inductances))
    assert h.zeros.tolist() == [0] * n
    assert np.allclose(sorted(h.poles.real), poles, rtol=1e-9, atol=0) and not np.any(h.poles.imag)
    for s in (1e-3j * abs(poles[-1]), 1j * abs(poles[-1]), 1e3j * abs(poles[0])):
        want = _closed_form(resistances, inductances, n, s)
        assert abs(h(s) - want) <= 1e-7 * abs(want), (s, h(s), want)


@pytest.mark.parametrize("resistances, inductances", FOUND)
def test_the_chains_the_random_profile_found_keep_their_zeros_and_poles(resistances, inductances):
    _check(resistances, inductances)


@given(
    stages=st.lists(st.tuples(st.integers(0, 6), st.integers(0, 3)), min_size=2, max_size=5),
    tau=st.integers(-9, 0),
    mantissa=st.sampled_from([1.0, 2.2, 4.7]),
)
def test_a_chain_of_any_magnitudes_keeps_its_zeros_at_the_origin(stages, tau, mantissa):
    """Ohms to megohms and time constants from 1 ns to 1 s, spread over three decades in one chain.

    Wider spreads are where the state space itself stops holding the answer: four stages whose
    poles span 1e9 have |H(j)| = 7e-15 of the feedthrough it is the difference from, and netc
    warns that the model cannot resolve that output's DC gain.
    """
    resistances = [mantissa * 10.0**e for e, _ in stages]
    inductances = [r * 10.0 ** (tau + offset) for r, (_, offset) in zip(resistances, stages)]
    _check(resistances, inductances)


#: (netlist, output, tolerance) an independent review's random circuits found, each once wrong in `netc tf`
REVIEWED = {
    # an inductor loop (V1, L1, L2): a pole at the origin, so no zero is counted there (they all were)
    "inductor loop": (
        "t\nV1 1 0 AC 1\nL1 1 2 2.2n\nL2 2 0 10u\nR1 2 3 2.2k\nR2 3 0 1\nR3 3 4 220k\nC1 4 0 470n\n.end\n",
        "v(3)",
        2e-5,
    ),  # fmt: skip  (a zero and a pole 1.5e-5 apart at -9.67)
    # 2.2 nH beside 10 uF: the hidden-mode check's bound was 1e10 |H|, and a real mode went as hidden
    "graded gm chain": (
        "t\nI1 1 0 AC 1\nR1 1 0 100k\nL1 1 0 2.2n\nG2 2 0 1 0 1\nR2 2 0 47k\nC2 2 0 10u\n"
        "G3 3 0 2 0 1m\nR3 3 0 1\nL3 3 0 0.22\n.end\n",
        "v(2)",
        1e-9,
    ),  # fmt: skip
    # 22 ohm || 10 nH driving 4.7 Mohm || 1 uH: the model's A lost the double zero (+1457 for 0)
    "model loses its zero": (
        "t\nI1 1 0 AC 1\nR1 1 0 22\nL1 1 0 1e-08\nG2 2 0 1 0 1\nR2 2 0 4.7e+06\nL2 2 0 1e-06\n"
        "G3 3 0 2 0 1\nR3 3 0 1e+06\nC3 3 0 0.0022\n.end\n",
        "v(2)",
        1e-9,
    ),  # fmt: skip
    # an L-C ladder from 22 ohm to 470 kohm: six zeros at 0 where there are two
    "ladder": (
        "t\nV1 1 0 AC 1\nRs1 1 2 1\nRp1 2 0 22\nLs2 2 3 4.7\nLp2 3 0 4.7\nLs3 3 4 2.2\nLp3 4 0 4.7e-05\n"
        "Ls4 4 5 0.047\nCp4 5 0 2.2e-07\nLs5 5 6 0.0047\nCp5 6 0 1e-08\nRend 6 0 470000\n.end\n",
        "v(3)",
        1e-9,
    ),  # fmt: skip
}


@pytest.mark.filterwarnings("ignore::scipy.linalg.LinAlgWarning")
@pytest.mark.parametrize("name", sorted(REVIEWED))
def test_reviewed_circuits_answer_as_their_mna_equations(name):
    """H(jw) of the ZPK result against the dense MNA solve from 1e-3 to 1e15 rad/s, relative at each point."""
    text, output, tolerance = REVIEWED[name]
    circuit = netc.parse(text)
    (h,) = netc.transfer_functions(circuit, outputs=[output])
    descriptor = netc.descriptor(circuit, outputs=[output])
    for w in np.logspace(-3, 15, 10):
        want = descriptor_response(descriptor, 1j * w, refined=True)[0][0, 0]
        assert abs(h(1j * w) - want) <= tolerance * abs(want), (w, h(1j * w), want)


def test_a_coefficient_the_solves_leave_at_rounding_is_a_zero_at_the_origin():
    # BUGS.md #12: i(VS1) is C2's current and L1 shorts C2's ends at DC, so H has a double zero at 0 (a 40-digit
    # solve of the descriptor: H(s) = 4.2343e-15 s^2 near 0); the LU solve left h_1 at 3.1e-28, a single term
    # as large as itself, and one zero at the origin was counted, the second read off the model at -0.0205
    model = netc.compile(netc.parse(TRANSFER_DRIFT), outputs=["i(VS1)"])
    j = model.inputs.index("V1")
    assert origin_zero_counts(model.descriptor, limit=6, inputs=[j])[0, j] == 2
    (h,) = netc.transfer_functions(model, inputs=["V1"])
    assert np.sum(h.zeros == 0) == 2
