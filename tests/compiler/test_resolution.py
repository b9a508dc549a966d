"""An exact zero at s = 0 behind capacitor loops, with time constants eight decades apart (the uA741's v(13)):
compile keeps it by choosing which capacitors of the loops are states; eleven decades apart the model is
exact to its rounding floor, and says that its doubles cannot resolve that zero any better.

The amplifier below has three gain stages (DC gain 6e5 to v(o)), loops of capacitors (parallel pairs, and
one through V1) and a node z coupled to it through 5 fF only, with resistors and capacitors to ground:
at DC no current reaches z, so v(z)/V1 is exactly 0 (the MNA equations give 0). Its natural frequencies
span 24 rad/s to 4e10 rad/s (``WIDER``: 0.24 rad/s). In 50-digit arithmetic the model's own DC gain, -C A^-1 B + D, is within
the floor eps (|C A^-1| |A| |A^-1 B| + |C A^-1| |B| + |C| |A^-1 B| + |D|), and moving every entry of A by
one rounding changes that gain as much: the floor is the representation's, not the reduction's.
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest

import netc
from netc.compiler.compile import _reduce
from netc.compiler.mna.assemble import assemble_mna
from netc.compiler.states.candidates import find_candidates
from netc.compiler.states.normal_tree import topological_states
from netc.compiler.states.resolution import dc_floor

AMPLIFIER = """three-stage amplifier; node z reaches it through a capacitor only
V1 in 0 AC 1
Rpi1 in e1 200k
Cpi1 in e1 2p
Cmu1 in c1 0.1p
G1 c1 e1 in e1 5m
Re1 e1 0 2k
Ce1 e1 0 1p
Rc1 c1 0 1MEG
Cc1a c1 0 0.2p
Cc1b c1 0 0.3p
Rpi2 c1 0 50k
Cpi2 c1 0 10p
G2 c2 0 c1 0 100m
Rc2 c2 0 1MEG
Ccomp c2 c1 30p
Rpi3 c2 o 20k
Cpi3 c2 o 0.5p
G3 0 o c2 o 20m
Ro o 0 1k
Co1 o 0 0.05p
Co2 o 0 0.05p
Cz c2 z 5f
Rz z 0 1k
Cz1 z 0 0.6p
Cz2 z 0 0.6p
.end
"""


def _exact_dc(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray) -> float:
    """-C A^-1 B + D of the model's doubles, in 50-digit arithmetic (first input, first output)."""
    with mpmath.workdps(50):
        x = mpmath.lu_solve(mpmath.matrix(A.tolist()), mpmath.matrix((-B[:, 0]).tolist()))
        return float((mpmath.matrix(C[:1].tolist()) * x)[0] + D[0, 0])


def _response(model, f: float) -> np.ndarray:
    """C (sI - A)^-1 B + D at ``f`` [Hz], first input."""
    s = 2j * np.pi * f
    return (model.C @ np.linalg.solve(s * np.eye(len(model.A)) - model.A, model.B) + model.D)[:, 0]


def _mna_response(descriptor, f: float) -> np.ndarray:
    """The MNA equations' response at ``f`` [Hz], first input."""
    E, G, b, c = (m.toarray() for m in (descriptor.E, descriptor.A, descriptor.B, descriptor.C))
    return (c @ np.linalg.solve(2j * np.pi * f * E - G, b))[:, 0]


def test_compile_chooses_the_states_that_hold_an_exact_dc_zero_behind_capacitor_loops():
    # issue 16 item 9: the uA741's v(13) came out -1.4e-11 at DC (the MNA equations: 0), 9 % off below 1 Hz.
    # The tree in netlist order keeps Ccomp, from c2 (6e5 V per volt of input) to c1 (at 1e-1 V), a state and
    # reaches c1 as the difference of v_Ccomp and v_Cmu1: v(z) is 1e-5 of its size off at DC
    circuit = netc.parse(AMPLIFIER)
    descriptor, index = assemble_mna(circuit, ["v(z)", "v(o)"])
    candidates = find_candidates(index, descriptor.E)
    usual = _reduce(circuit, descriptor, index, candidates, topological_states(candidates, index), method="auto",
                    dense_limit=2000)  # fmt: skip
    assert usual.states == ("v_Cpi1", "v_Cmu1", "v_Ccomp", "v_Cpi3", "v_Cz")
    assert usual.resolved.worst > 1e-6 and [d for d in usual.diagnostics if "cannot resolve the DC gain of v(z)" in
                                            d.message]  # fmt: skip
    model = netc.compile(circuit, outputs=["v(z)", "v(o)"])
    assert model.states == ("v_Cpi1", "v_Cc1a", "v_Cpi3", "v_Co1", "v_Cz1")  # the smallest DC voltages' tree
    assert not [d for d in model.diagnostics if "DC gain" in d.message]
    (note,) = [n for n in model.notes if "are states instead of" in n]
    assert note.startswith("v_Cc1a, v_Co1, v_Cz1 are states instead of v_Cmu1, v_Ccomp, v_Cz")
    assert "the DC gain of v(z) from V1 to 1e-05 of its size, these to 1e-07" in note
    for f in (0.1, 1.0, 10.0):
        exact = _mna_response(descriptor, f)
        assert np.all(np.abs(_response(model, f) - exact) <= 1e-6 * np.abs(exact)), f
    assert abs(_response(usual.shifted, 0.1)[0] / _mna_response(descriptor, 0.1)[0] - 1) > 1e-5  # what it saves
    assert abs(_exact_dc(model.A, model.B, model.C, model.D)) <= dc_floor(model.A, model.B, model.C, model.D)[1][0, 0]


def test_trees_that_hold_the_dc_gains_keep_the_netlist_order():
    # the other tree is tried only where the netlist-order one loses digits: with z coupled through 5 pF, not 5 fF,
    # v(z)'s response is a thousand times larger beside the same rounding, held to 1.5e-8 of itself
    model = netc.compile(netc.parse(AMPLIFIER.replace("Cz c2 z 5f", "Cz c2 z 5p")), outputs=["v(z)", "v(o)"])
    assert not [n for n in model.notes if "are states instead of" in n]


#: AMPLIFIER with its Miller pole a hundred times lower: natural frequencies eleven decades apart
WIDER = AMPLIFIER.replace("Ccomp c2 c1 30p", "Ccomp c2 c1 3n")


def test_an_exact_zero_at_dc_is_as_exact_as_the_doubles_of_the_model_allow_and_reported():
    model = netc.compile(netc.parse(WIDER, filename="amp.cir"), outputs=["v(z)", "v(o)"])
    modes = np.abs(np.linalg.eigvals(model.A))
    assert modes.max() / modes.min() > 1e10  # eleven decades
    assert model.states == ("v_Cpi1", "v_Cmu1", "v_Ccomp", "v_Cpi3", "v_Cz")  # no tree holds it: netlist order
    gain, floor = dc_floor(model.A, model.B, model.C, model.D)
    assert abs(_exact_dc(model.A, model.B, model.C, model.D)) <= floor[0, 0]
    rng = np.random.default_rng(16)
    moved = [
        _exact_dc(
            model.A * (1 + np.finfo(float).eps * rng.choice([-1.0, 1.0], size=model.A.shape)), model.B, model.C, model.D
        )
        for _ in range(4)
    ]
    assert max(abs(m) for m in moved) >= floor[0, 0] / 30  # one rounding of A moves it as far
    (warning,) = [d for d in model.diagnostics if "cannot resolve" in d.message]
    assert warning.severity == "warning"
    assert "the DC gain of v(z) from V1 (" in warning.message and "the MNA equations' 0;" in warning.message
    assert "v(o)" not in warning.message  # its DC gain, 6e5, is resolved
    assert "`netc ac`" in warning.hint


#: WIDER with z also tied to c2 by 10 Tohm: v(z)/V1 is 6.4e-5 at DC, held by the model to 6e-10 (9e-6 of it)
FAINT_WIDER = WIDER.replace("Rz z 0 1k", "Rz z 0 1k\nRzc c2 z 10T")


def test_a_dc_gain_resolved_to_fewer_than_six_digits_is_reported_with_its_bound():
    # the uA741's v(3): 6.1e-6 +- 4.6e-11 from its input, off by 1.8e-6 of itself in the model, unreported
    model = netc.compile(netc.parse(FAINT_WIDER), outputs=["v(z)", "v(o)"])
    gain, floor = dc_floor(model.A, model.B, model.C, model.D)
    assert 100 * floor[0, 0] < abs(gain[0, 0]) < 1e6 * floor[0, 0]  # resolved, to fewer than six digits
    descriptor = model.descriptor
    circuit = (descriptor.C @ np.linalg.solve(descriptor.A.toarray(), -descriptor.B.toarray()))[0, 0]
    assert abs(_exact_dc(model.A, model.B, model.C, model.D) - circuit) <= floor[0, 0]  # within what it prints
    (warning,) = [d for d in model.diagnostics if "DC gain" in d.message]
    assert warning.severity == "warning"
    assert "holds the DC gain of v(z) from V1 (the model's 6.4e-05 +- 6e-10, the MNA equations' 6.4e-05)" in (
        warning.message
    )
    assert "fewer than six digits" in warning.message and "v(o)" not in warning.message
    closer = netc.compile(netc.parse(FAINT_WIDER.replace("10T", "100G")), outputs=["v(z)", "v(o)"])
    assert not [d for d in closer.diagnostics if "DC gain" in d.message]  # 6.4e-3 +- 6e-10: seven digits


def test_the_model_is_within_its_floor_of_the_circuit_at_low_frequencies():
    # the model's doubles evaluated exactly (an evaluation in doubles adds an error of the same size)
    model = netc.compile(netc.parse(AMPLIFIER), outputs=["v(z)"])
    descriptor = model.descriptor
    E, G, b, c = (m.toarray() for m in (descriptor.E, descriptor.A, descriptor.B, descriptor.C))
    n, eps = model.A.shape[0], np.finfo(float).eps
    for f in (1.0, 30.0, 1e3):
        s = 2j * np.pi * f
        exact = (c @ np.linalg.solve(s * E - G, b))[0, 0]  # sparse structure: v(z) exact to rounding
        with mpmath.workdps(40):
            x = mpmath.lu_solve(mpmath.matrix((s * np.eye(n) - model.A).tolist()), mpmath.matrix(model.B.tolist()))
            got = complex((mpmath.matrix(model.C.tolist()) * x)[0] + model.D[0, 0])
        R = np.linalg.inv(s * np.eye(n) - model.A)
        CR, RB = np.abs(model.C @ R), np.abs(R @ model.B)
        floor = eps * (CR @ np.abs(model.A) @ RB + CR @ np.abs(model.B) + np.abs(model.C) @ RB)[0, 0]
        assert abs(got - exact) <= floor, f


@pytest.mark.parametrize(
    "text",
    [
        "ac coupling\nV1 in 0 AC 1\nC1 in out 1u\nR1 out 0 1k\nC2 out 0 1n\n",  # an exact zero, 3 decades
        "rc\nV1 1 0 AC 1\nR1 1 2 1k\nC1 2 0 1u\nC2 2 0 2u\n",  # a loop, no zero
    ],
)
def test_no_warning_where_the_doubles_resolve_the_dc_gain(text):
    model = netc.compile(netc.parse(text))
    assert not [d for d in model.diagnostics if "cannot resolve" in d.message]
