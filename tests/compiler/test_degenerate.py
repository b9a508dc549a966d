"""A degenerate corpus: loops of capacitors and sources, cutsets of inductors and sources, couplings,
controlled sources, op-amps, contradictory initial conditions and zero-valued elements.

Every case carries its answer derived by hand, in the comments beside it: the
minimal order and states, which elements are eliminated and why, and the
transfer functions (written out as functions of s). Each case is checked three
ways: the compiled model against the hand answer and against a direct solve
of the MNA equations (the descriptor, (C + sF)(sE - A)^-1 B + D) at random
complex s to 1e-9, and against ngspice's AC analysis (1e-6; the op-amp cases
replace the nullor by a gain of 1e9) where ngspice runs. Outputs that need an
input derivative are checked to be refused by name, and their improper
transfer functions against the hand answer.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pytest

import netc
from netc.compiler.compile import reduce_circuit
from tests.compiler.test_properties import (
    assert_responses_close,
    column_scales,
    dense,
    descriptor_response,
    model_response,
    response_scale,
    state_space_response,
)
from tests.support import ngspice

RTOL = 1e-9
needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")


@dataclass(frozen=True)
class Case:
    """A netlist and its hand-derived answer.

    ``H`` maps (input, output) to the transfer function; ``eliminated`` maps an
    element to the words its reason must contain; ``rejected`` are outputs that
    need an input derivative (their H is improper, given in ``H`` too).
    """

    name: str
    netlist: str
    states: tuple[str, ...]
    eliminated: dict[str, tuple[str, ...]]
    H: dict[tuple[str, str], Callable[[complex], complex]]
    scale: float  # |s| around which the circuit lives [rad/s]
    rejected: tuple[str, ...] = ()
    shifted: bool = False
    A: list | None = None  # exact state matrices where the hand derivation gives them
    B: list | None = None
    ngspice: bool = True

    @property
    def inputs(self) -> list[str]:
        return list(dict.fromkeys(source for source, _ in self.H))

    @property
    def outputs(self) -> list[str]:
        seen = dict.fromkeys(out for _, out in self.H)
        return [o for o in seen if o not in self.rejected]


def _par(*z):
    return 1.0 / sum(1.0 / x for x in z)


CASES = [
    Case(
        "capacitor_across_a_source",
        # C1 sits straight across V1: v_C1 = V1 is not a state (loop C1-V1), i(C1) = C1 dV1/dt.
        # The RC section R1-C2 is the one state: v_C2' = (V1 - v_C2)/(R1 C2), A = -1000, B = 1000.
        """cap across source
V1 1 0 AC 1
C1 1 0 2u
R1 1 2 1k
C2 2 0 1u
.end
""",
        states=("v_C2",),
        eliminated={"C1": ("loop", "V1")},
        H={
            ("V1", "v(2)"): lambda s: 1000 / (s + 1000),
            ("V1", "i(R1)"): lambda s: 1e-3 * s / (s + 1000),  # (V1 - v2)/R1
            ("V1", "i(C1)"): lambda s: 2e-6 * s,  # improper: s C1
            ("V1", "i(V1)"): lambda s: -(2e-6 * s + 1e-3 * s / (s + 1000)),  # improper
        },
        rejected=("i(C1)", "i(V1)"),
        A=[[-1000.0]],
        B=[[1000.0]],
        scale=1e3,
    ),
    Case(
        "parallel_capacitors",
        # C1 || C2 behave as one 4 uF capacitor: one state v_C1 (the first), C2 in a loop with C1.
        # v' = (V1 - v)/(R1 (C1 + C2)) = 250 (V1 - v); i(C2) = C2 v' is proper.
        """parallel capacitors
V1 1 0 AC 1
R1 1 2 1k
C1 2 0 1u
C2 2 0 3u
.end
""",
        states=("v_C1",),
        eliminated={"C2": ("loop", "C1")},
        H={
            ("V1", "v(2)"): lambda s: 250 / (s + 250),
            ("V1", "i(C2)"): lambda s: 3e-6 * s * 250 / (s + 250),
            ("V1", "i(C1)"): lambda s: 1e-6 * s * 250 / (s + 250),
        },
        A=[[-250.0]],
        B=[[250.0]],
        scale=250.0,
    ),
    Case(
        "capacitor_triangle",
        # C1 (1-2), C2 (2-0), C3 (1-0) close a loop without a source: C3 (the last) is eliminated.
        # Nodal: [G + s(C1+C3), -s C1; -s C1, G + s(C1+C2)] v = [I, 0], G = 1 mS, C1 = C2 = 1u, C3 = 2u:
        # det = 5e-12 s^2 + 5e-9 s + 1e-6, v1 = I (2e-6 s + 1e-3)/det, v2 = I 1e-6 s / det.
        """capacitor triangle
I1 0 1 AC 1
R1 1 0 1k
C1 1 2 1u
C2 2 0 1u
C3 1 0 2u
R2 2 0 1k
.end
""",
        states=("v_C1", "v_C2"),
        eliminated={"C3": ("loop", "C1", "C2")},
        H={
            ("I1", "v(1)"): lambda s: (2e-6 * s + 1e-3) / (5e-12 * s**2 + 5e-9 * s + 1e-6),
            ("I1", "v(2)"): lambda s: 1e-6 * s / (5e-12 * s**2 + 5e-9 * s + 1e-6),
        },
        scale=500.0,
    ),
    Case(
        "series_inductors",
        # L1 + L2 in series (node 2 has no other element): one state i_L1, L2 in a cutset with L1.
        # i' = (V1 - R i)/(L1 + L2): A = -2.5e5, B = 250; v(2) = V1 - L1 i' = 0.75 V1 + 250 i (proper).
        """series inductors
V1 1 0 AC 1
L1 1 2 1m
L2 2 3 3m
R1 3 0 1k
.end
""",
        states=("i_L1",),
        eliminated={"L2": ("cutset", "L1")},
        H={
            ("V1", "v(3)"): lambda s: 2.5e5 / (s + 2.5e5),
            ("V1", "v(2)"): lambda s: (1e3 + 3e-3 * s) / (1e3 + 4e-3 * s),
            ("V1", "i(L2)"): lambda s: 1 / (1e3 + 4e-3 * s),
        },
        A=[[-2.5e5]],
        B=[[250.0]],
        scale=2.5e5,
    ),
    Case(
        "current_source_in_series_with_an_inductor",
        # i_L1 = I1 (cutset I1-L1): L1 is not a state; the RC node is: v' = (I1 - v/R)/C, A = -1000, B = 1e6.
        # v(1) = v(2) + L1 dI1/dt needs the derivative: v(1)/I1 = R/(1 + sRC) + s L1, improper.
        """current source in series with an inductor
I1 0 1 AC 1
L1 1 2 1m
R1 2 0 1k
C1 2 0 1u
.end
""",
        states=("v_C1",),
        eliminated={"L1": ("cutset", "I1")},
        H={
            ("I1", "v(2)"): lambda s: 1e6 / (s + 1000),
            ("I1", "i(L1)"): lambda s: 1.0 + 0 * s,
            ("I1", "v(1)"): lambda s: 1e6 / (s + 1000) + 1e-3 * s,
        },
        rejected=("v(1)",),
        A=[[-1000.0]],
        B=[[1e6]],
        scale=1e3,
    ),
    Case(
        "inductor_star",
        # L1 (2-4), L2 (3-4), L3 (4-0) meet at node 4 and nothing else does: the cutset {L1, L2, L3}
        # removes the last, L3 (i_L3 = i_L1 + i_L2). Nodal in s over (v2, v3, v4), Y_k = 1/(s L_k):
        # [1/R1 + Y1, 0, -Y1; 0, 1/R2 + Y2, -Y2; -Y1, -Y2, Y1 + Y2 + Y3] v = [V1/R1, 0, 0].
        """inductor star
V1 1 0 AC 1
R1 1 2 1k
L1 2 4 1m
L2 3 4 2m
L3 4 0 3m
R2 3 0 1k
.end
""",
        states=("i_L1", "i_L2"),
        eliminated={"L3": ("cutset", "L1", "L2")},
        H={("V1", f"v({n})"): (lambda k: lambda s: _star(s)[k])(k) for k, n in enumerate(("2", "3", "4"))},  # noqa: B023
        scale=3e5,
    ),
    Case(
        "capacitive_divider_with_a_resistor",
        # V1 - C1 - node 2 - C2 - ground closes a loop with V1: one state v_C1, C2 eliminated.
        # Physical state z = v_C1: (C1 + C2) z' = C2 V1' + (V1 - z)/R -> z' = -250 z + 250 V1 + 0.75 V1';
        # x~ = z - 0.75 V1 gives A = -250, B = 250 - 250 * 0.75 = 62.5, input_shift = 0.75.
        # v(2) = V1 - z: v(2)/V1 = 0.25 s/(s + 250).
        """capacitive divider
V1 1 0 AC 1
C1 1 2 1u
C2 2 0 3u
R1 2 0 1k
.end
""",
        states=("v_C1",),
        eliminated={"C2": ("loop", "C1", "V1")},
        H={
            ("V1", "v(2)"): lambda s: 0.25 * s / (s + 250),
            ("V1", "v(1,2)"): lambda s: (0.75 * s + 250) / (s + 250),
        },
        shifted=True,
        A=[[-250.0]],
        B=[[62.5]],
        scale=250.0,
    ),
    Case(
        "floating_middle_node",
        # Node 2 is joined only by capacitors: charge conservation. z = v_C1, z' = 0.75 V1' exactly,
        # so x~ = z - 0.75 V1 is constant: A = 0, B = 0 (the charge mode at s = 0, which V1 cannot
        # reach), v(2) = 0.25 V1 - x~: v(2)/V1 = 0.25, a pure gain.
        """floating middle node
V1 1 0 AC 1
C1 1 2 1u
C2 2 0 3u
R1 1 0 1k
.end
""",
        states=("v_C1",),
        eliminated={"C2": ("loop", "C1", "V1")},
        H={("V1", "v(2)"): lambda s: 0.25 + 0 * s},
        shifted=True,
        A=[[0.0]],
        B=[[0.0]],
        scale=1e3,
        ngspice=False,  # node 2 has no DC path to ground: ngspice refuses it
    ),
    Case(
        "coupled_inductors",
        # M = k sqrt(L1 L2) = 0.5 * 4 mH = 2 mH. i2 = -s M i1/(s L2 + R2); v(3) = -R2 i2:
        # v(3)/V1 = s M R2 / ((R1 + s L1)(R2 + s L2) - s^2 M^2)
        #         = 0.1 s / (12e-6 s^2 + (20 * 8m + 50 * 2m) s + 1000).
        """coupled inductors
V1 1 0 AC 1
R1 1 2 20
L1 2 0 2m
L2 3 0 8m
K1 L1 L2 0.5
R2 3 0 50
.end
""",
        states=("i_L1", "i_L2"),
        eliminated={},
        H={("V1", "v(3)"): lambda s: 0.1 * s / (12e-6 * s**2 + 0.26 * s + 1000)},
        scale=5e4,
    ),
    Case(
        "perfectly_coupled_inductors",
        # k = 1: L1 L2 - M^2 = 0 and the order drops to one: v(3)/V1 = s M R2/(s (L1 R2 + L2 R1) + R1 R2)
        # = 0.2 s/(0.26 s + 1000) with M = 4 mH. The coupling is an ideal transformer, v3 = (M/L1) v2,
        # so i_L2 = -(M/(L1 R2)) (V1 - R1 i_L1) follows V1 itself and i_L1' contains V1':
        # (L1 + L2 R1/R2) i_L1' = V1 - R1 i_L1 + (L2/R2) V1', input_shift = 1.6e-4/5.2e-3 = 0.0307692.
        """perfectly coupled inductors
V1 1 0 AC 1
R1 1 2 20
L1 2 0 2m
L2 3 0 8m
K1 L1 L2 1
R2 3 0 50
.end
""",
        states=("i_L1",),
        eliminated={"L2": ("coupled", "K1")},
        H={("V1", "v(3)"): lambda s: 0.2 * s / (0.26 * s + 1000)},
        shifted=True,
        A=[[-20 / 5.2e-3]],  # -R1/(L1 + L2 R1/R2)
        B=[[(1 - 20 * 1.6e-4 / 5.2e-3) / 5.2e-3]],  # (1 + A * input_shift * 5.2e-3)/5.2e-3
        scale=4e3,
    ),
    Case(
        "controlled_source_mix",
        # v2 = V1/(1 + s R1 C1) (E1 draws no current); v3 = 2 v2 (E1);
        # i(VS) = s C2 v3/(1 + s R2 C2) into C2; v6 = R3 * 0.5 i(VS) (F1 pushes its current into 6);
        # v7 = R4 * 1m * v6 = v6 (G1 into 7); v8 = 100 i(VS) (H1). Two states, v_C1 and v_C2.
        """E F G H
V1 1 0 AC 1
R1 1 2 1k
C1 2 0 1u
E1 3 0 2 0 2
R2 3 4 1k
VS 4 5 0
C2 5 0 1u
F1 0 6 VS 0.5
R3 6 0 1k
G1 0 7 6 0 1m
R4 7 0 1k
H1 8 0 VS 100
R5 8 0 1k
.end
""",
        states=("v_C1", "v_C2"),
        eliminated={},
        H={
            ("V1", "v(3)"): lambda s: 2000 / (s + 1000),
            ("V1", "i(VS)"): lambda s: 1e-6 * s * 1000 / (s + 1000) * 2000 / (s + 1000),
            ("V1", "v(6)"): lambda s: 500 * 1e-6 * s * 1000 / (s + 1000) * 2000 / (s + 1000),
            ("V1", "v(7)"): lambda s: 500 * 1e-6 * s * 1000 / (s + 1000) * 2000 / (s + 1000),
            ("V1", "v(8)"): lambda s: 100 * 1e-6 * s * 1000 / (s + 1000) * 2000 / (s + 1000),
            ("V1", "i(E1)"): lambda s: -1e-6 * s * 1000 / (s + 1000) * 2000 / (s + 1000),  # out of E1's + into R2
        },
        scale=1e3,
    ),
    Case(
        "ideal_opamp_integrator",
        # v(2) = 0 (virtual ground), C1's current is V1/R1: v_C1 = v2 - v3, v_C1' = V1/(R1 C1).
        # A = 0, B = 1000, v(3) = -v_C1: v(3)/V1 = -1000/s.
        """integrator
V1 1 0 AC 1
R1 1 2 10k
C1 2 3 100n
E1 3 0 opamp 0 2
.end
""",
        states=("v_C1",),
        eliminated={},
        H={("V1", "v(3)"): lambda s: -1000 / s, ("V1", "i(C1)"): lambda s: 1e-4 + 0 * s},
        A=[[0.0]],
        B=[[1000.0]],
        scale=1e3,
    ),
    Case(
        "ideal_opamp_summer",
        # Inverting summer: v4 = -(Rf/R1) V1 - (Rf/R2) V2 = -V1 - 0.5 V2; no states.
        """summer
V1 1 0 AC 1
V2 2 0 AC 1
R1 1 3 10k
R2 2 3 20k
Rf 3 4 10k
E1 4 0 opamp 0 3
.end
""",
        states=(),
        eliminated={},
        H={("V1", "v(4)"): lambda s: -1.0 + 0 * s, ("V2", "v(4)"): lambda s: -0.5 + 0 * s},
        scale=1e3,
    ),
    Case(
        "ideal_opamp_differentiator",
        # C1 is in a loop with V1 and the op-amp's input (v(2) = 0): it is not a state, v_C1 = V1.
        # v(3) = -R1 C1 dV1/dt needs the derivative: v(3)/V1 = -1e-3 s (improper).
        """differentiator
V1 1 0 AC 1
C1 1 2 1u
R1 2 3 1k
E1 3 0 opamp 0 2
.end
""",
        states=(),
        eliminated={"C1": ("loop", "V1", "E1")},
        H={("V1", "v(3)"): lambda s: -1e-3 * s, ("V1", "v(2)"): lambda s: 0 * s},
        rejected=("v(3)",),
        scale=1e3,
    ),
    Case(
        "practical_differentiator",
        # With 100 Ohm in series with C1 the loop is broken: v(3)/V1 = -s R1 C1/(1 + s Rin C1)
        # = -1e-3 s/(1 + 1e-4 s); one state v_C1.
        """practical differentiator
V1 1 0 AC 1
Rin 1 1a 100
C1 1a 2 1u
R1 2 3 1k
E1 3 0 opamp 0 2
.end
""",
        states=("v_C1",),
        eliminated={},
        H={("V1", "v(3)"): lambda s: -1e-3 * s / (1 + 1e-4 * s)},
        A=[[-1e4]],
        B=[[1e4]],
        scale=1e4,
    ),
    Case(
        "capacitor_across_an_ideal_opamp_output",
        # A follower (in- = out) makes v(2) = V1: C1 at the output is in a loop with the op-amp's
        # input and V1, so it is not a state; i(C1) = C1 dV1/dt is improper.
        """cap at a follower's output
V1 1 0 AC 1
E1 2 0 opamp 1 2
C1 2 0 1u
R1 2 0 1k
.end
""",
        states=(),
        eliminated={"C1": ("loop", "V1", "E1")},
        H={("V1", "v(2)"): lambda s: 1.0 + 0 * s, ("V1", "i(C1)"): lambda s: 1e-6 * s},
        rejected=("i(C1)",),
        scale=1e3,
    ),
    Case(
        "capacitor_at_an_inverting_amplifier_output",
        # No loop of capacitors and voltage-defined branches holds C1 (the op-amp output is a norator),
        # but v(3) = -(R2/R1) V1 = -2 V1 is fixed algebraically: C1 is not a state, a parameter-level
        # elimination; i(C1) = -2 C1 dV1/dt is improper. No states at all.
        """cap at an inverting amplifier's output
V1 1 0 AC 1
R1 1 2 1k
R2 2 3 2k
E1 3 0 opamp 0 2
C1 3 0 1u
R3 3 0 10k
.end
""",
        states=(),
        eliminated={"C1": ("V1",)},
        H={
            ("V1", "v(3)"): lambda s: -2.0 + 0 * s,
            ("V1", "i(C1)"): lambda s: -2e-6 * s,
            ("V1", "i(R2)"): lambda s: 1e-3 + 0 * s,
        },
        rejected=("i(C1)",),
        scale=1e3,
    ),
    Case(
        "capacitor_between_two_sources",
        # v_C1 = V1 - V2 (loop C1, V1, V2): not a state; the R-C2 section is: v_C2/V2 = 1/(1 + s R C2).
        # i(C1) = C1 (dV1/dt - dV2/dt) is improper in both inputs.
        """cap between two sources
V1 1 0 AC 1
V2 2 0 AC 1
C1 1 2 1u
R1 2 3 1k
C2 3 0 1u
.end
""",
        states=("v_C2",),
        eliminated={"C1": ("loop", "V1", "V2")},
        H={
            ("V2", "v(3)"): lambda s: 1000 / (s + 1000),
            ("V1", "i(C1)"): lambda s: 1e-6 * s,
            ("V2", "i(C1)"): lambda s: -1e-6 * s,
        },
        rejected=("i(C1)",),
        A=[[-1000.0]],
        B=[[0.0, 1000.0]],
        scale=1e3,
    ),
    Case(
        "ideal_transformer_from_e_and_f_with_a_capacitive_load",
        # 1:2 ideal transformer as textbooks build it: E1 sets v(s2) = 2 v(p), F1 draws 2 i(Vs) from p.
        # C1 closes a loop with E1 and Vs (both voltage-defined branches), yet E1 follows the moving
        # node p, so v_C1 is the one state. From the secondary: 2 V1 behind n^2 R1 = 4k, so
        # v(s)/V1 = 2/(1 + s 4k 1u) = 500/(s + 250); v(p) = v(s)/2; i(R1) = (V1 - v(p))/R1.
        """ideal transformer with a capacitive load
V1 in 0 AC 1
R1 in p 1k
F1 p 0 Vs 2
E1 s2 0 p 0 2
Vs s2 s 0
C1 s 0 1u
.end
""",
        states=("v_C1",),
        eliminated={},
        H={
            ("V1", "v(s)"): lambda s: 500 / (s + 250),
            ("V1", "v(p)"): lambda s: 250 / (s + 250),
            ("V1", "i(R1)"): lambda s: 1e-3 * s / (s + 250),
        },
        A=[[-250.0]],
        B=[[500.0, -250.0]],
        scale=250.0,
    ),
    Case(
        "zero_valued_capacitor_and_inductor",
        # C2 = 0 is an open, L1 = 0 a short (R2 straight at node 2): v(2)/V1 =
        # (R2/(R1 + R2)) / (1 + s C1 R1 R2/(R1 + R2)) = 1000/(s + 2000).
        """zero-valued C and L
V1 1 0 AC 1
R1 1 2 1k
C1 2 0 1u
C2 2 0 0
L1 2 3 0
R2 3 0 1k
.end
""",
        states=("v_C1",),
        eliminated={"C2": ("zero",), "L1": ("zero",)},
        H={("V1", "v(2)"): lambda s: 1000 / (s + 2000), ("V1", "v(3)"): lambda s: 1000 / (s + 2000)},
        A=[[-2000.0]],
        B=[[1000.0]],
        scale=2e3,
        ngspice=False,  # ngspice rejects a zero inductance
    ),
]


def _star(s):
    R1, R2, L1, L2, L3 = 1e3, 1e3, 1e-3, 2e-3, 3e-3
    Y1, Y2, Y3 = 1 / (s * L1), 1 / (s * L2), 1 / (s * L3)
    G = np.array([[1 / R1 + Y1, 0, -Y1], [0, 1 / R2 + Y2, -Y2], [-Y1, -Y2, Y1 + Y2 + Y3]])
    return np.linalg.solve(G, np.array([1 / R1, 0, 0], dtype=complex))


def _points(scale: float) -> list[complex]:
    rng = np.random.default_rng(20261214)
    return [complex(scale * np.exp(rng.uniform(-1.5, 1.5)) * np.exp(1j * rng.uniform(-1.3, 1.3))) for _ in range(4)]


def _ids(cases):
    return [c.name for c in cases]


# ============================================================================ order, states and eliminations


@pytest.mark.parametrize("case", CASES, ids=_ids(CASES))
def test_minimal_order_states_and_eliminations(case):
    model = netc.compile(netc.parse(case.netlist), outputs=case.outputs)
    assert model.states == case.states
    assert [e.element for e in model.eliminated] == list(case.eliminated)
    for e in model.eliminated:
        for word in case.eliminated[e.element]:
            assert word.lower() in e.reason.lower(), (e.element, e.reason, word)
    assert (model.input_shift is not None) == case.shifted
    if case.A is not None:
        np.testing.assert_allclose(dense(model.A), case.A, rtol=RTOL, atol=1e-12)
        np.testing.assert_allclose(dense(model.B), case.B, rtol=RTOL, atol=1e-12)


# ============================================================================ responses


@pytest.mark.parametrize("case", CASES, ids=_ids(CASES))
def test_model_matches_the_hand_answer_and_the_mna_solve(case):
    ckt = netc.parse(case.netlist)
    model = netc.compile(ckt, outputs=case.outputs)
    for s in _points(case.scale):
        got = state_space_response(model, s)
        reference, magnitude = descriptor_response(model.descriptor, s)
        scales = column_scales(reference, magnitude, model.outputs, model.inputs)
        for j, source in enumerate(model.inputs):
            scale = scales[:, j]
            assert_responses_close(
                got[:, j], reference[:, j], scale, model.outputs, what=f"model vs MNA, {source}, s={s:.4g}"
            )
            if source not in case.inputs:
                continue  # a 0 V sense source: an input of the model, not of the hand answer
            hand = np.array([case.H.get((source, out), lambda s: 0.0)(s) for out in model.outputs])
            assert_responses_close(
                got[:, j], hand, scale, model.outputs, what=f"model vs hand answer, {source}, s={s:.4g}"
            )


@pytest.mark.parametrize("case", CASES, ids=_ids(CASES))
def test_transfer_functions_match_the_hand_answer_including_improper_ones(case):
    ckt = netc.parse(case.netlist)
    for (source, output), hand in case.H.items():
        (h,) = netc.transfer_functions(ckt, inputs=[source], outputs=[output])
        assert h.den[0] == 1.0
        for s in _points(case.scale):
            expected = hand(s)
            assert abs(h(s) - expected) <= RTOL * max(abs(expected), 1e-12), (source, output, s, h(s), expected)


@pytest.mark.parametrize("case", [c for c in CASES if c.rejected], ids=_ids([c for c in CASES if c.rejected]))
def test_outputs_needing_an_input_derivative_are_refused_by_name(case):
    ckt = netc.parse(case.netlist)
    for output in case.rejected:
        with pytest.raises(netc.NetcError) as excinfo:
            netc.compile(ckt, outputs=[*case.outputs, output])
        message = str(excinfo.value)
        assert output in message and "/dt" in message
        assert "tf" in message  # it offers what works


@needs_ngspice
@pytest.mark.ngspice
@pytest.mark.parametrize("case", [c for c in CASES if c.ngspice], ids=_ids([c for c in CASES if c.ngspice]))
def test_model_matches_ngspice_ac(case):
    ckt = netc.parse(case.netlist)
    model = netc.compile(ckt, outputs=case.outputs)
    freqs = case.scale / (2 * np.pi) * np.array([0.1, 1.0, 10.0])
    for source in case.inputs:
        j = model.inputs.index(source)
        # one source at a time carries AC 1
        lines = []
        for line in case.netlist.splitlines():
            words = line.split()
            upper = [w.upper() for w in words]
            if "AC" in upper and words[0] != source:  # another source: drop its AC 1
                line = " ".join(words[: upper.index("AC")])
            lines.append(line)
        nodes = [f"v({n})" for n in ckt.nodes]
        freqs_ng, ref = ngspice.run_ac("\n".join(lines), list(dict.fromkeys([*model.outputs, *nodes])), freqs)
        for k, f in enumerate(freqs_ng):
            s = 2j * np.pi * f
            got = state_space_response(model, s)[:, j]
            expected = np.array([ref[o][k] for o in model.outputs])
            reference, magnitude = descriptor_response(model.descriptor, s)
            scale = column_scales(reference, magnitude, model.outputs, model.inputs)[:, j]
            if "opamp" in case.netlist:  # ngspice's gain of 1e9 leaves 1e-9 of the output at a virtual ground
                scale = np.maximum(scale, 1e-2 * max(abs(ref[n][k]) for n in nodes))
            assert_responses_close(
                got, expected, scale, model.outputs, rtol=1e-6, what=f"model vs ngspice, {source} at {f:.4g} Hz"
            )


# ============================================================================ initial conditions


def test_contradictory_ic_on_parallel_capacitors_is_projected_by_charge_conservation():
    # C1 || C2 share one voltage; IC= 1 V and 2 V cannot both hold. Charge conservation:
    # v(0) = (C1 * 1 + C2 * 2)/(C1 + C2) = (1 + 6)/4 = 1.75 V, with a warning naming both.
    ckt = netc.parse("""ic contradiction
V1 1 0 DC 0
R1 1 2 1k
C1 2 0 1u IC=1
C2 2 0 3u IC=2
.end
""")
    model = netc.compile(ckt, outputs=["v(2)"])
    assert model.states == ("v_C1",)
    np.testing.assert_allclose(model.x0, [1.75], rtol=1e-12)
    warnings = [d for d in model.diagnostics if "C1" in d.message and "C2" in d.message]
    assert warnings and all(d.severity == "warning" for d in warnings)


def test_contradictory_ic_on_series_inductors_is_projected_by_flux_conservation():
    # L1, L2 in series carry one current; IC= 1 A and 3 A: flux conservation gives
    # i(0) = (L1 * 1 + L2 * 3)/(L1 + L2) = (1 + 9)/4 = 2.5 A.
    ckt = netc.parse("""ic contradiction, inductors
V1 1 0 DC 0
L1 1 2 1m IC=1
L2 2 3 3m IC=3
R1 3 0 1k
.end
""")
    model = netc.compile(ckt, outputs=["v(3)"])
    assert model.states == ("i_L1",)
    np.testing.assert_allclose(model.x0, [2.5], rtol=1e-12)
    assert any("L1" in d.message and "L2" in d.message for d in model.diagnostics)


def test_consistent_ic_in_a_capacitor_loop_gives_no_warning():
    ckt = netc.parse("""ic consistent
V1 1 0 DC 0
R1 1 2 1k
C1 2 0 1u IC=2
C2 2 0 3u IC=2
.end
""")
    model = netc.compile(ckt, outputs=["v(2)"])
    np.testing.assert_allclose(model.x0, [2.0])
    assert not [d for d in model.diagnostics if "contradict" in d.message]


# ============================================================================ cases that exposed bugs (fixed; kept as regressions)


def test_inductor_in_series_with_a_current_source_next_to_series_inductors():
    # Order 5 - 2 cutsets (L1, L3 in series at n1; I1, L4 at n2) = 3: states i_L1, i_L5, v_C1.
    # L4 dI1/dt only sets v(n2): no derivative reaches the state equations.
    ckt = netc.parse("""second derivatives falsely claimed
V1 3 0 AC 1
R3 2 3 10k
L1 n1 3 10u
L3 n1 2 1m
I1 2 n2 AC 1
L4 n2 0 100m
R4 0 n3 100
L5 n3 2 100u
C1 2 1 100n
R6 1 0 100k
.end
""")
    model = netc.compile(ckt, outputs=["v(2)", "v(1)"])
    assert model.states == ("i_L1", "i_L5", "v_C1")
    assert [e.element for e in model.eliminated] == ["L3", "L4"]
    for s in _points(1e5):
        got, (reference, magnitude) = state_space_response(model, s), descriptor_response(model.descriptor, s)
        for j in range(len(model.inputs)):
            scale = response_scale(reference[:, j], magnitude[:, j], model.outputs)
            assert_responses_close(got[:, j], reference[:, j], scale, model.outputs, what=f"s={s:.4g}")


def test_node_voltages_beside_an_inductor_fed_by_a_current_source_are_proper():
    # n2 and n4 carry only L4, L5 and R4: i(R4) = i(L4) and v(n4) = -1000 i_L4 (no derivative);
    # only v(n5) = L6 dI1/dt needs one. States v_C5, i_L4.
    ckt = netc.parse("""proper node voltages refused as needing dI1/dt
V1 1 0 AC 1
C4 1 0 100n
R6 1 n6 100
C5 n6 2 100n
I1 2 n5 AC 1
L6 n5 0 1m
R3 2 n3 100k
L4 n2 n3 100u
L5 n2 n4 10u
R4 0 n4 1k
R7 1 2 10k
.end
""")
    model = netc.compile(ckt, outputs=["v(n4)", "v(n3)", "v(n2)"])
    assert model.states == ("v_C5", "i_L4")
    np.testing.assert_allclose(dense(model.C)[0], [0.0, -1000.0], atol=1e-9)
    np.testing.assert_allclose(dense(model.D)[0], 0.0, atol=1e-12)
    with pytest.raises(netc.NetcError, match=r"v\(n5\)"):
        netc.compile(ckt, outputs=["v(n5)"])


def test_a_source_that_reaches_no_state_has_an_exactly_zero_transfer_function():
    # V1 only sets C1's voltage (C1 between V1 and V2): v(3) does not depend on V1 at all.
    ckt = netc.parse(next(c.netlist for c in CASES if c.name == "capacitor_between_two_sources"))
    (h,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=["v(3)"])
    assert h.gain == 0.0 and h.poles.size == 0, h
    model = netc.compile(ckt, outputs=["v(3)"])
    assert dense(model.B)[0, 0] == 0.0


def test_reduce_circuit_keeps_the_derivative_feedthrough_of_refused_outputs():
    # The cap across V1: i(C1) = C1 dV1/dt exactly, D = (0, 2e-6) in reduce_circuit's (D0, D1).
    reduced = reduce_circuit(netc.parse(CASES[0].netlist), ["i(C1)", "v(2)"])
    D = reduced.shifted.D
    assert len(D) == 2
    np.testing.assert_allclose(D[1], [[2e-6], [0.0]], rtol=1e-12, atol=1e-20)
    for s in _points(1e3):
        got = model_response(reduced.shifted.A, reduced.shifted.B, reduced.shifted.C, D[0], s, D[1:])
        np.testing.assert_allclose(got[:, 0], [2e-6 * s, 1000 / (s + 1000)], rtol=RTOL)


# ============================================================================ cases that expose open bugs


def test_inductor_in_a_cutset_with_a_current_controlled_current_source():
    # Node 2 and n7 meet the rest only through F1 and L4: i(L4) = 0.1 i(VS1) (F1 pushes
    # 0.1 i(VS1) from 1 into 2), so L4 is not a state (cutset F1, L4): order 1, state v_C2.
    # Node 1: C2 v1' + i(VS1) + 0.1 i(VS1) = I1 with i(VS1) = v1/R10:
    # v(1)/I1 = 1/(C2 s + 1.1/R10) = 1e7/(s + 1100); i(L4)/I1 = 1e-5 v(1)/I1 = 100/(s + 1100).
    ckt = netc.parse("""cccs beside an RL branch
I1 0 1 AC 1
C2 0 1 100n
R8 2 n7 10k
L4 n7 0 10u
VS1 1 n8 0
R10 n8 0 10k
F1 2 1 VS1 -0.1
.end
""")
    model = netc.compile(ckt, outputs=["v(1)", "i(L4)"])
    assert model.states == ("v_C2",)
    assert [(e.element, "F1" in e.reason) for e in model.eliminated] == [("L4", True)]
    for s in _points(1100.0):
        np.testing.assert_allclose(
            state_space_response(model, s)[:, 0], [1e7 / (s + 1100), 100 / (s + 1100)], rtol=RTOL
        )


def test_perfectly_coupled_coils_with_a_capacitor_across_one_are_refused_with_a_reason_and_tf_answers():
    # L1 (0-2) and L2 (2-1) with k = 1 are an ideal transformer: v(2) - v(1) = -(M/L1) v(2), so
    # C2 (2-1) and C1 (n4 = V1 to 1) are tied through it: i_L2 = i_L1 - C2 v_C2' - ... follows V1',
    # and with i_L1 as a state its equation needs V1''. compile refuses, saying so; the transfer
    # functions are the MNA solve's.
    ckt = netc.parse("""k = 1 with a capacitor across a coil
V1 3 0 DC 0.0 AC 1.0
L1 0 2 0.001
L2 2 1 0.0001
R7 2 n3 10000
V2 n3 1 DC 0.369
VS1 3 n4 DC 0.0
C1 n4 1 1e-07
C2 2 1 1e-08
K1 L2 L1 1.0
.end
""")
    with pytest.raises(netc.NetcError, match="second input derivatives"):
        netc.compile(ckt, outputs=["v(1)"])
    outputs = ["v(1)", "v(2)"]
    functions = netc.transfer_functions(ckt, inputs=["V1"], outputs=outputs)
    descriptor = netc.descriptor(ckt, outputs=outputs)
    j = descriptor.inputs.index("V1")
    for s in _points(1e4):
        reference, magnitude = descriptor_response(descriptor, s)
        scale = response_scale(reference[:, j], magnitude[:, j], outputs)
        assert_responses_close(np.array([h(s) for h in functions]), reference[:, j], scale, outputs, what=f"s={s:.4g}")
