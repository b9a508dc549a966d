"""Transfer and impedance functions on hand-derived cases: improper and pure-gain functions,
monic and minimal (coprime) forms, what the course asks next (DC gain, stability), and circuits that
put pF next to MOhm. Every expected value is derived in the comment beside it; responses are also
checked against a direct solve of the MNA equations at random complex s (1e-9).
"""

from __future__ import annotations

import numpy as np
import pytest

import netc
from netc.compiler import admittance, transfer_impedance
from tests.compiler.test_properties import (
    assert_responses_close,
    dense,
    descriptor_response,
    response_scale,
)

RTOL = 1e-9


def _points(scale: float, count: int = 5) -> list[complex]:
    rng = np.random.default_rng(4)
    return [complex(scale * np.exp(rng.uniform(-2, 2)) * np.exp(1j * rng.uniform(-1.3, 1.3))) for _ in range(count)]


def assert_function(h, expected, scale, *, rtol=RTOL):
    """h(s) equals the hand function at random s, relative to its own size."""
    for s in _points(scale):
        want = expected(s)
        assert abs(h(s) - want) <= rtol * abs(want), (h, s, h(s), want)


def assert_polynomials(h, num, den, *, rtol=RTOL):
    """Coefficients in descending powers, den monic, compared at the scale of the roots."""
    assert h.den[0] == 1.0
    np.testing.assert_allclose(h.den, den, rtol=rtol, atol=rtol * np.abs(den).max())
    np.testing.assert_allclose(h.num, num, rtol=rtol, atol=rtol * np.abs(num).max())


def assert_matches_mna(ckt, source, outputs, scale, *, rtol=RTOL):
    """Every transfer function from ``source`` equals the descriptor solve at random s."""
    functions = netc.transfer_functions(ckt, inputs=[source], outputs=outputs)
    descriptor = netc.descriptor(ckt, outputs=outputs)
    j = descriptor.inputs.index(source)
    for s in _points(scale):
        reference, magnitude = descriptor_response(descriptor, s)
        got = np.array([h(s) for h in functions])
        scale_ = response_scale(reference[:, j], magnitude[:, j], list(outputs))
        assert_responses_close(got, reference[:, j], scale_, list(outputs), rtol=rtol, what=f"H at s={s:.4g}")


# ============================================================================ improper functions


def test_series_rlc_impedance_is_the_improper_s2_plus_3s_plus_2_over_s():
    # Z = R + sL + 1/(sC) = (LC s^2 + RC s + 1)/(sC); R = 3, L = 1, C = 0.5: (s^2 + 3 s + 2)/s,
    # zeros -1 and -2, a pole at 0, gain 1.
    ckt = netc.parse("series rlc\nR1 1 2 3\nL1 2 3 1\nC1 3 0 0.5\n.end\n")
    z = netc.impedance(ckt, "1")
    assert_polynomials(z, [1.0, 3.0, 2.0], [1.0, 0.0])
    np.testing.assert_allclose(np.sort(z.zeros.real), [-2.0, -1.0], rtol=1e-12)
    assert z.poles.tolist() == [0.0] and z.gain == pytest.approx(1.0, rel=1e-12)
    assert not z.is_proper and z.relative_degree == -1
    assert z.stability()["bibo"] is False  # improper => not BIBO stable
    assert z.dc_gain is None  # a pole at s = 0
    assert_function(z, lambda s: (s**2 + 3 * s + 2) / s, 1.0)


def test_series_rl_impedance_is_a_polynomial():
    # Z = R + sL = 1e-3 s + 10: no poles, one zero at -1e4.
    z = netc.impedance(netc.parse("rl\nR1 1 2 10\nL1 2 0 1m\n.end\n"), "1")
    assert_polynomials(z, [1e-3, 10.0], [1.0])
    assert z.poles.size == 0 and z.zeros.tolist() == [pytest.approx(-1e4, rel=1e-12)]


def test_capacitor_current_driven_by_a_voltage_source_is_sC():
    # i(C1) = C1 dV1/dt: H = 2e-6 s, a zero at the origin, no poles.
    ckt = netc.parse("cap on a source\nV1 1 0 AC 1\nC1 1 0 2u\nR1 1 0 1k\n.end\n")
    (h,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=["i(C1)"])
    assert_polynomials(h, [2e-6, 0.0], [1.0])
    assert h.zeros.tolist() == [0.0] and h.poles.size == 0
    (i_v,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=["i(V1)"])
    # i(V1) flows from + through V1 to -: -(s C1 + 1/R1) = -(2e-6 s + 1e-3)
    assert_polynomials(i_v, [-2e-6, -1e-3], [1.0])


def test_inductor_voltage_driven_by_a_current_source_is_sL():
    # v(1) = L dI/dt + R I = (1e-3 s + 1k) I: improper, zero at -1e6.
    ckt = netc.parse("rl on a current source\nI1 0 1 AC 1\nL1 1 2 1m\nR1 2 0 1k\n.end\n")
    (h,) = netc.transfer_functions(ckt, inputs=["I1"], outputs=["v(1)"])
    assert_polynomials(h, [1e-3, 1e3], [1.0])
    (hl,) = netc.transfer_functions(ckt, inputs=["I1"], outputs=["v(1,2)"])
    assert_polynomials(hl, [1e-3, 0.0], [1.0])


def test_improper_output_with_dynamics_keeps_its_polynomial_part():
    # The capacitor across V1 with an RC section behind it: i(V1) = -(s C1 + s C2/(1 + s R1 C2))
    # = -(2e-6 s^2 + 3e-3 s)/(s + 1000), zeros 0 and -1500.
    ckt = netc.parse("cap across source\nV1 1 0 AC 1\nC1 1 0 2u\nR1 1 2 1k\nC2 2 0 1u\n.end\n")
    (h,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=["i(V1)"])
    assert_polynomials(h, [-2e-6, -3e-3, 0.0], [1.0, 1000.0])
    np.testing.assert_allclose(np.sort(h.zeros.real), [-1500.0, 0.0], atol=1e-9)


# ============================================================================ pure gains


def test_resistive_divider_is_a_pure_gain():
    # v(2)/V1 = R2/(R1 + R2) = 0.25: num [0.25], den [1], no roots.
    ckt = netc.parse("divider\nV1 1 0 AC 1\nR1 1 2 3k\nR2 2 0 1k\n.end\n")
    (h,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=["v(2)"])
    assert_polynomials(h, [0.25], [1.0])
    assert h.zeros.size == 0 and h.poles.size == 0 and h.dc_gain == pytest.approx(0.25, rel=1e-12)
    assert h.stability()["bibo"] is True


def test_ideal_opamp_amplifier_is_a_pure_gain():
    # Non-inverting: v(3)/V1 = 1 + R2/R1 = 11.
    ckt = netc.parse("noninverting\nV1 1 0 AC 1\nE1 3 0 opamp 1 2\nR1 2 0 1k\nR2 3 2 10k\n.end\n")
    (h,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=["v(3)"])
    assert_polynomials(h, [11.0], [1.0])


def test_capacitive_divider_is_a_pure_gain_with_a_hidden_charge_mode():
    # Node 2 sees only C1 and C2: v(2) = C1/(C1 + C2) V1 = 0.25 V1 at every s. The model keeps the
    # charge mode (A = 0) that V1 cannot reach; H cancels it: no poles. Asymptotically that mode is
    # on the imaginary axis (simple): marginally stable; H itself is BIBO stable.
    ckt = netc.parse("capacitive divider\nV1 1 0 AC 1\nC1 1 2 1u\nC2 2 0 3u\nR1 1 0 1k\n.end\n")
    (h,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=["v(2)"])
    assert_polynomials(h, [0.25], [1.0])
    assert h.poles.size == 0
    stability = h.stability()
    assert stability["asymptotic"] == "marginally stable" and stability["bibo"] is True


def test_zero_response_has_zero_gain():
    # Two identical RC sections from V1: v(2) - v(3) is 0 at every s.
    ckt = netc.parse("twins\nV1 1 0 AC 1\nR1 1 2 1k\nC1 2 0 1u\nR2 1 3 1k\nC2 3 0 1u\n.end\n")
    (h,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=["v(2,3)"])
    assert h.gain == 0.0 and h.zeros.size == 0 and h.poles.size == 0
    assert h.num.tolist() == [0.0] and h.den.tolist() == [1.0]


# ============================================================================ monic and minimal


def test_an_unobservable_twin_section_adds_no_pole():
    # v(2) of the twins is 1/(1 + s R C) = 1000/(s + 1000): one pole, though A has the double
    # eigenvalue -1000 (the second section is invisible from v(2)).
    ckt = netc.parse("twins\nV1 1 0 AC 1\nR1 1 2 1k\nC1 2 0 1u\nR2 1 3 1k\nC2 3 0 1u\n.end\n")
    (h,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=["v(2)"])
    assert_polynomials(h, [1000.0], [1.0, 1000.0])
    assert h.zeros.size == 0


def test_balanced_bridge_cancels_its_common_pole_and_zero():
    # A bridge of two identical RC dividers, output across the middle resistor R5 (no current flows:
    # v(2) = v(3)) plus a series L-R branch from V1: i(V1) = -(2/(R + 1/(sC)) + 1/(R6 + s L1)).
    # With R = 1k, C = 1u: 2 s C/(1 + s R C) = 2e-6 s/(1 + 1e-3 s); R6 = 100, L1 = 10m.
    # Together: -(2e-3 s/(s + 1000) + 100/(s + 1e4)) = -(2e-3 s^2 + 120 s + 1e5)/((s + 1000)(s + 1e4)):
    # A has the eigenvalue -1000 twice (C1 and C2), H only once.
    ckt = netc.parse(
        "bridge\nV1 1 0 AC 1\nR1 1 2 1k\nC1 2 0 1u\nR2 1 3 1k\nC2 3 0 1u\nR5 2 3 5k\nR6 1 4 100\nL1 4 0 10m\n.end\n"
    )
    (h,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=["i(V1)"])
    den = np.poly([-1000.0, -1e4])
    assert_polynomials(h, [-2e-3, -120.0, -1e5], den)
    (bridge,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=["i(R5)"])
    assert bridge.gain == 0.0


def test_second_order_facts_of_a_series_rlc():
    # v(3)/V1 = 1/(LC s^2 + RC s + 1), R = 100, L = 10m, C = 1u: wn = 1e4, zeta = R/2 sqrt(C/L) = 0.5.
    ckt = netc.parse("rlc\nV1 1 0 AC 1\nR1 1 2 100\nL1 2 3 10m\nC1 3 0 1u\n.end\n")
    (h,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=["v(3)"])
    assert_polynomials(h, [1e8], [1.0, 1e4, 1e8])
    facts = h.second_order()
    assert facts["natural_frequency"] == pytest.approx(1e4, rel=1e-12)
    assert facts["damping_ratio"] == pytest.approx(0.5, rel=1e-12)
    assert h.dc_gain == pytest.approx(1.0, rel=1e-12)
    assert h.stability() == {"asymptotic": "stable", "bibo": True, "imaginary_axis": []}


def test_integrator_is_marginally_stable_and_not_bibo():
    # v(3)/V1 = -1/(s R C) = -1000/s: a simple pole at 0.
    ckt = netc.parse("integrator\nV1 1 0 AC 1\nR1 1 2 10k\nC1 2 3 100n\nE1 3 0 opamp 0 2\n.end\n")
    (h,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=["v(3)"])
    assert_polynomials(h, [-1000.0], [1.0, 0.0])
    assert h.dc_gain is None
    assert h.stability()["asymptotic"] == "marginally stable" and h.stability()["bibo"] is False


# ============================================================================ impedances


def test_parallel_rc_impedance_and_admittance():
    # Z = R/(1 + s R C) = 1e6/(s + 1000) for R = 1k, C = 1u; Y = 1/Z = 1e-6 s + 1e-3.
    ckt = netc.parse("parallel rc\nV1 1 0 AC 1\nR1 1 0 1k\nC1 1 0 1u\n.end\n")
    z = netc.impedance(ckt, "1")  # V1 is shorted: the impedance between 1 and 0 is then 0
    assert z.gain == 0.0
    ckt = netc.parse("parallel rc\nI1 0 1 AC 1\nR1 1 0 1k\nC1 1 0 1u\n.end\n")
    z = netc.impedance(ckt, "1")  # I1 is opened
    assert_polynomials(z, [1e6], [1.0, 1000.0])
    y = admittance(ckt, "1")
    assert_polynomials(y, [1e-6, 1e-3], [1.0])


def test_transfer_impedance_of_a_t_network():
    # T network: R1 from 1 to 2, R2 from 2 to 3, R3 from 2 to 0; port 1 = (1, 0), port 2 = (3, 0).
    # C1 loads port 2. v(2) = I (R3 || (R2 + 1/(sC))), v(3) = v(2)/(1 + s R2 C):
    # Z21 = R3/(1 + s (R2 + R3) C) = 3e3/(1 + 5e-3 s) = 6e5/(s + 200).
    ckt = netc.parse("tee\nR1 1 2 1k\nR2 2 3 2k\nR3 2 0 3k\nC1 3 0 1u\n.end\n")
    z21 = transfer_impedance(ckt, ("1", "0"), ("3", "0"))
    assert_polynomials(z21, [6e5], [1.0, 200.0])


# ============================================================================ pF next to MOhm


def test_compensated_probe_with_pf_and_megaohm_values():
    # V1 - (R1 || C1) - node 2 - (R2 || C2) - ground; C1, C2 and V1 close a loop (input shift).
    # H = Z2/(Z1 + Z2), Zk = Rk/(1 + s Rk Ck): R1 = 9 MEG, C1 = 10 pF, R2 = 1 MEG, C2 = 100 pF:
    # H = R2 (1 + s R1 C1)/(R2 (1 + s R1 C1) + R1 (1 + s R2 C2)) = (1e6 + 90 s)/(1e7 + 990 s)
    #   = (1/11) (s + 11111.1)/(s + 10101.0).
    ckt = netc.parse("probe\nV1 1 0 AC 1\nR1 1 2 9meg\nC1 1 2 10p\nR2 2 0 1meg\nC2 2 0 100p\n.end\n")
    (h,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=["v(2)"])
    assert_polynomials(h, [90 / 990, 1e6 / 990], [1.0, 1e7 / 990])
    assert_function(h, lambda s: (1e6 + 90 * s) / (1e7 + 990 * s), 1e4)
    assert_matches_mna(ckt, "V1", ["v(2)", "i(C1)", "i(R2)"], 1e4)


def test_pf_and_megaohm_ladder_keeps_1e9_agreement_with_the_mna_solve():
    # A three-section ladder with 10 MEG / 1 pF next to 1 k / 10 nF (time constants 10 us each, but
    # impedance levels 1e4 apart) must agree with the MNA solve to 1e-9.
    ckt = netc.parse(
        "mixed ladder\nV1 1 0 AC 1\nR1 1 2 10meg\nC1 2 0 1p\nR2 2 3 1k\nC2 3 0 10n\nR3 3 4 10meg\nC3 4 0 1p\n.end\n"
    )
    assert_matches_mna(ckt, "V1", ["v(2)", "v(3)", "v(4)", "i(R2)", "i(C3)"], 1e5)


def test_pf_and_megaohm_side_by_side_keep_1e9_agreement():
    # Three independent sections from V1: 1 MEG with 1 pF (pole -1e6), 10 MEG with 1 uF (pole -0.1),
    # and 1 Ohm with 1 uH (pole -1e6): each v(k)/V1 is a first-order low-pass.
    ckt = netc.parse(
        "side by side\nV1 1 0 AC 1\nR1 1 2 1meg\nC1 2 0 1p\nR2 1 3 10meg\nC2 3 0 1u\nR3 1 4 1\nL1 4 0 1u\n.end\n"
    )
    model = netc.compile(ckt, outputs=["v(2)", "v(3)", "v(4)"])
    assert model.states == ("v_C1", "v_C2", "i_L1")
    expected = {"v(2)": lambda s: 1e6 / (s + 1e6), "v(3)": lambda s: 0.1 / (s + 0.1), "v(4)": lambda s: s / (s + 1e6)}
    for output, hand in expected.items():
        (h,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=[output])
        assert_function(h, hand, 1e3)


# ============================================================================ cases that exposed bugs (fixed; kept as regressions)


def test_compiler_keeps_both_states_of_a_fast_rc_and_a_slow_rl_section():
    # Two first-order sections from V1: R1 C1 = 100 ps, L1/R2 = 1 ms.
    # v(2)/V1 = 1/(1 + s R1 C1) = 1e10/(s + 1e10); v(3)/V1 = s L1/(R2 + s L1) = s/(s + 1000).
    ckt = netc.parse(
        "fast RC and slow RL from one source\nV1 1 0 AC 1\nR1 1 2 1\nC1 2 0 100p\nR2 1 3 1k\nL1 3 0 1\n.end\n"
    )
    model = netc.compile(ckt, outputs=["v(2)", "v(3)"])
    assert model.states == ("v_C1", "i_L1") and model.eliminated == ()
    np.testing.assert_allclose(dense(model.A), [[-1e10, 0.0], [0.0, -1e3]], rtol=RTOL)
    (h2,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=["v(2)"])
    assert_polynomials(h2, [1e10], [1.0, 1e10])


def test_dense_reduction_keeps_the_entries_the_sparse_one_finds():
    # Hand derivation (BUGS.md #2): 0.9 C1 v_C1' = -(v_C1 + v_C2 - V1)/R2 - i_L1 + 0.1 i_L2,
    # v_C2' = 0.1 v_C1' + i_L2/C2, i_L1' = v3/L1, i_L2' = -v_C2/L2.
    ckt = netc.parse(
        "dense reduction drops A entries\nV1 2 0 AC 1\nR2 1 2 1\nR3 1 3 1meg\nC1 1 4 10n\nVS1 4 n4 0\n"
        "C2 n4 0 100n\nF1 3 0 VS1 -0.1\nL1 3 0 10u\nL2 0 4 1n\n.end\n"
    )
    model = netc.compile(ckt, outputs=["v(1)"])
    assert model.states == ("v_C1", "v_C2", "i_L1", "i_L2")
    a = 1 / 0.9e-8
    A = dense(model.A)
    np.testing.assert_allclose(A[0], [-a, -a, -a, 0.1 * a], rtol=RTOL)
    np.testing.assert_allclose(A[1], [-0.1 * a, -0.1 * a, -0.1 * a, 0.01 * a + 1e7], rtol=RTOL)
    np.testing.assert_allclose(A[3], [0.0, -1e9, 0.0, 0.0], rtol=RTOL, atol=1e-3)


def test_current_through_a_sense_source_has_one_zero():
    # i(VS2) = v(1)/R8 with v3 = v1 (V2 has no AC), Y = 1/(s L1) + 1/(s L2 + R7):
    # H = (1/R8) Y/(s C1 + 1/R8 + Y) = (2e7 s + 1e12)/(s^3 + 1.1e5 s^2 + 2.001e12 s + 1e17).
    ckt = netc.parse(
        "transfer function with a spurious zero\nV1 4 0 DC 0.0 AC 1.0\nV2 3 1 DC -0.473\nC1 1 0 1e-09\n"
        "VS1 3 n2 DC 0.0\nL1 n2 4 0.001\nR7 3 n3 100\nL2 n3 4 0.001\nVS2 1 n4 DC 0.0\nR8 n4 0 100000\n.end\n"
    )
    (h,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=["i(VS2)"])
    assert_polynomials(h, [2e7, 1e12], [1.0, 1.1e5, 2.001e12, 1e17])
    assert_function(h, lambda s: (2e7 * s + 1e12) / (s**3 + 1.1e5 * s**2 + 2.001e12 * s + 1e17), 1e5)


def test_weakly_coupled_slow_pole_stays_in_the_transfer_function():
    # The R6-C1 branch (pole -1000) reaches v(n3) only through H1 (sensing i(V1)), R7, V2's current
    # and F1: weakly, but the model and the MNA solve both show it (about 1e-5 of H); H must keep it.
    ckt = netc.parse(
        "weak slow pole\nR4 1 0 1000\nV1 3 0 DC 0.0 AC 1.0\nL1 3 1 0.001\nV2 2 0 DC -0.845\nR6 3 n1 10000\n"
        "C1 n1 0 1e-07\nH1 n2 0 V1 -1000\nR7 2 n2 1000\nR8 3 n3 100000\nL2 n3 1 0.0001\nE1 n4 4 0 2 -0.1\n"
        "R9 0 n4 100\nF1 4 1 V2 -0.1\n.end\n"
    )
    assert_matches_mna(ckt, "V1", ["v(n3)"], 1e3)
    (h,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=["v(n3)"])
    assert np.min(np.abs(h.poles + 1000.0)) <= 1e-6 * 1000.0


# Found by hypothesis (test_transfer_functions_are_monic_and_minimal): the mode at s = -1016.9 has a
# zero 1e-9 away (relative) in v(n2)/V1, yet carries 6e-9 of H at DC; a cancellation decided on the
# computed zero's distance lost it. The decision is now taken on the mode's residue.
WEAK_MODE = """random linear circuit for netc tests
R1 2 0 5640.0
R2 1 2 39200.0
V1 2 0 DC 0.0 AC 1.0
E1 n1 2 1 2 0.359
R3 0 n1 295.0
R4 2 0 658.0
H1 n2 1 V1 -1880.0
R5 2 n2 19400.0
I1 0 1 DC 0.000212
L1 0 1 0.000285
R6 0 n3 935.0
L2 n3 1 0.0018
R7 0 n4 690.0
V2 n4 1 DC 0.764
VS1 2 n5 DC 0.0
C1 n5 1 2.6e-09
F1 0 2 VS1 -0.759
G1 2 1 1 0 0.000103
R8 1 n6 1750.0
C2 n6 0 5.62e-07
K1 L1 L2 0.711
.end
"""


# Found by hypothesis: A's time constants span 1e-9 s to 2 ms, and the orthogonal staircase took the
# slow mode (-442, weakly but truly coupled to v(n6)) for rounding noise; H lost a pole and gained a
# right-half-plane zero, 38 % off at 100 rad/s. A removed mode is now checked where it acts.
SLOW_MODE = """random linear circuit for netc tests
R1 2 0 2070.0
R2 0 1 12400.0
V1 1 0 DC 0.0 AC 1.0
VS1 2 n1 DC 0.0
C1 n1 1 4.61e-08
F1 2 0 VS1 0.605
I1 1 0 DC 0.000308
R3 0 n2 21600.0
L1 n2 1 3.84e-05
H1 n3 0 V1 2200.0
R4 1 n3 79900.0
G1 2 1 2 0 8.25e-05
L2 0 2 4.79e-05
R5 0 n4 2050.0
V2 n4 1 DC -0.73
E1 n5 1 2 1 0.744
R6 0 n5 733.0
R7 0 2 398.0
R8 2 n6 22900.0
C2 n6 0 9.88e-08
K1 L1 L2 0.725
.end
"""


@pytest.mark.parametrize(
    "netlist, output, points",
    [(WEAK_MODE, "v(n2)", (0.0, 1016.9j, 1e4j, 1e6j)), (SLOW_MODE, "v(n6)", (100j, 442j, 1e3j, 1e5j))],
    ids=["weak mode next to a zero", "slow mode the staircase misses"],
)
def test_weakly_coupled_modes_stay_poles(netlist, output, points):
    ckt = netc.parse(netlist)
    (h,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=[output])
    descriptor = netc.descriptor(ckt, outputs=[output])
    assert h.poles.size == 4 and np.all(h.zeros.real <= 0)
    for s in points:
        (want,), _ = descriptor_response(descriptor, s)
        assert abs(h(s) - want[0]) <= RTOL * abs(want[0]), (s, h(s), want[0])


# Regression: with A = 0 (integrators only) the zero deflation took any feedthrough d as negligible (its
# scale was ||A|| = 1e-300), so c b / s + d lost its zero at -c b / d (an abcd entry of coupled inductors
# came out 1000/s instead of 0.4 + 1000/s).
@pytest.mark.parametrize(
    "d, zeros", [([0.4], [-2500.0]), ([1e-9], [-1e12]), ([0.0, 2.0], [-22.360679775j, 22.360679775j])]
)
def test_an_integrator_with_feedthrough_keeps_its_zero(d, zeros):
    from netc.compiler.lti.siso import siso_transfer

    h = siso_transfer(np.zeros((1, 1)), np.array([1000.0]), np.array([1.0]), d)  # 1000/s + d(s)
    np.testing.assert_allclose(np.sort_complex(h.zeros), np.sort_complex(np.array(zeros, complex)), rtol=1e-9)
    s = 3.0j
    assert h(s) == pytest.approx(1000 / s + sum(dk * s**k for k, dk in enumerate(d)), rel=1e-12)


def test_a_response_that_is_zero_by_structure_is_zero_in_every_netlist_order():
    # random profile (seed 3621782634): V2 holds node 2, so the loops L1-R5 and L2-R7 (coupled by K1) hang
    # between a fixed node and ground and v(n2) does not depend on V1: H = 0. In this order the solve left
    # 8e-17 of rounding in an entry that is zero by structure, and H came out with 3 poles and gain 2e4.
    text = (
        "reordered\nR3 2 1 3080.0\nE1 n3 2 3 2 0.44\nV1 3 0 DC 0.0 AC 1.0\nI1 1 2 DC 5.98e-05\nR1 2 0 43700.0\n"
        "G1 3 2 3 2 7.72e-05\nH1 n1 2 V1 -920.0\nK1 L1 L2 -0.613\nV2 2 0 DC 0.797\nR4 3 n1 214.0\nR8 2 3 7030.0\n"
        "L2 n4 2 0.000265\nR5 0 n2 5440.0\nR6 0 n3 361.0\nC1 2 1 1.16e-09\nF1 3 1 V2 0.367\nL1 n2 2 1.85e-05\n"
        "R2 3 2 18100.0\nR7 0 n4 115.0\n.end\n"
    )
    (h,) = netc.transfer_functions(netc.parse(text), inputs=["V1"], outputs=["v(n2)"])
    assert h.gain == 0 and h.poles.size == 0 and h.zeros.size == 0


def test_a_chain_of_transconductance_stages_keeps_its_poles_however_badly_scaled():
    # each stage is R || L driven by a unit transconductance: v_k = g v_(k-1) R_k s L / (s L + R_k), so
    # H = R1 R2 R3 R4 s^4 / prod(s + R_k / L); the model's b and c reach 1e32 while A is 1e7..1e9, and
    # without balancing the rank decisions took H for 7.8e32 s / s (a corpus deck of this shape)
    R = [2.0e9, 5.0e8, 4.0e7, 3.0e6]
    cards = ["I1 1 0 AC 1", f"R1 1 0 {R[0]}", "L1 1 0 1"]
    for k in range(2, 5):
        cards += [f"G{k} {k} 0 {k - 1} 0 1", f"R{k} {k} 0 {R[k - 1]}", f"L{k} {k} 0 1"]
    (h,) = netc.transfer_functions(netc.parse("gm chain\n" + "\n".join(cards) + "\n"), outputs=["v(4)"])
    np.testing.assert_allclose(np.sort(h.poles.real), np.sort([-r for r in R]), rtol=1e-9)
    assert h.zeros.size == 4 and np.all(h.zeros == 0)
    assert h.gain == pytest.approx(np.prod(R), rel=1e-9)
