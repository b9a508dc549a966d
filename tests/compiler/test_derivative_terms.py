"""Input-derivative terms of the state equations: each state's kept at its own size (BUGS.md #16).

The reference is a 40-digit solve of the MNA descriptor (mpmath), ``(C + s F)(s E - A)^-1 B + D``.
"""

from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest

import netc

#: perfectly coupled L1 and L2 beside a capacitor across V1: the slow state's u' terms (2.3e-8, 1.8e-9) were judged
#: by the fastest row (B0 1.7e9 over the rate 4.5e7) and zeroed, and v(n5) was 2.0e-5 of its scale off
#: (generate(1992662284, n_nodes=4, degenerate=["cap_across_source"], perfect_coupling=True, extreme=True))
SLOW_DERIVATIVE = """slow state's derivative term
R1 4 0 87500.0
R2 4 1 63.3
R3 1 2 554000.0
R4 2 3 1570000.0
V1 1 0 DC 0.0 AC 1.0
C1 1 0 4.42e-10
R5 4 3 37000.0
E1 n1 4 0 3 0.385
R6 2 n1 39.2
VS1 0 n2 DC 0.0
R7 n2 2 6820000.0
H1 n3 3 VS1 1890.0
R8 2 n3 945000.0
VS2 4 n4 DC 0.0
C2 n4 2 5.95e-10
F1 1 0 VS2 -0.843
G1 2 4 2 4 0.000108
V2 3 4 DC 0.809
R9 1 n5 863.0
L1 n5 0 0.0421
I1 2 1 DC -0.000102
R10 0 n6 1390.0
C3 n6 1 2.3e-06
L2 3 1 3.42e-08
K1 L2 L1 1.0
.end
"""

#: perfectly coupled L2 and L3 beside C1 across V1: a state follows V1'' (its term 6.5e-20, which the response needs:
#: without it the realization is 3e-9 off at 2.8e5 rad/s, with it 1e-15), and both that term and a slow state's u'
#: were zeroed, giving a model 9.9e-5 off i(R8) instead of the refusal (generate(1732275998, n_nodes=6, ...))
SECOND_DERIVATIVE = """second derivative
R1 4 0 1.12
R2 1 0 939.0
R3 3 4 26.7
R4 5 4 1560.0
R5 2 0 1790.0
R6 6 1 9470000.0
V1 4 0 DC 0.0 AC 1.0
C1 4 0 1.83e-11
G1 2 5 1 2 -2.22e-05
V2 2 4 DC 0.883
L1 3 2 1.23e-08
R7 0 1 4900.0
C2 0 6 2.63e-12
R8 4 n1 1600.0
L2 n1 3 0.562
F1 3 1 V1 0.559
I1 6 2 DC 0.000175
E1 n2 1 1 5 -0.161
R9 0 n2 3.81
VS1 5 n3 DC 0.0
L3 n3 4 5.32e-09
H1 n4 2 VS1 977.0
R10 4 n4 11.9
K1 L2 L3 1.0
.end
"""


def _descriptor_in_40_digits(circuit, outputs, s: complex) -> np.ndarray:
    d = netc.descriptor(circuit, outputs=outputs)
    E, A, B, C, F, D = (m.toarray() for m in (d.E, d.A, d.B, d.C, d.F, d.D))
    mp.mp.dps = 40
    X = mp.inverse(mp.matrix((s * E - A).tolist())) * mp.matrix(B.tolist())
    return np.array((mp.matrix((C + s * F).tolist()) * X).tolist(), dtype=complex) + D


def test_a_slow_states_input_derivative_term_is_kept_beside_fast_states():
    circuit = netc.parse(SLOW_DERIVATIVE)
    outputs = ["v(n5)", "v(2)", "v(3)", "i(L1)", "i(VS2)"]
    A, B, C, D = netc.compile(circuit, outputs=outputs).dense()
    points = 1j / 3.197e-3 * np.array([0.1, 1.0, 10.0])
    exact = np.array([_descriptor_in_40_digits(circuit, outputs, s) for s in points])
    model = np.array([C @ np.linalg.solve(s * np.eye(A.shape[0]) - A, B) + D for s in points])
    scale = np.abs(exact).max(axis=(0, 2))
    assert np.all(np.abs(model - exact).max(axis=(0, 2)) <= 1e-10 * scale)


def test_a_second_input_derivative_the_states_need_is_refused():
    with pytest.raises(netc.CircuitError, match="second input derivatives"):
        netc.compile(netc.parse(SECOND_DERIVATIVE), outputs=["i(R8)"])
