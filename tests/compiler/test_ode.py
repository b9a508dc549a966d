"""The input-output differential equation: the course's series-RLC and RRLC exercises, cancellations,
improper and shifted outputs, and the free response the initial values imply."""

from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as la
from hypothesis import example, given
from hypothesis import strategies as st

import netc
from netc import realize_api
from netc.compiler.lti.ode import differential_equation
from netc.compiler.report import ode_text
from tests.compiler.test_kalman import kalman_form

SAMPLES = Path(__file__).resolve().parents[2] / "samples"


def load(name: str, *, replace: tuple[str, str] | None = None):
    text = (SAMPLES / name).read_text()
    if replace:
        assert replace[0] in text
        text = text.replace(*replace)
    return netc.parse(text, filename=name)


def close(values, expected, atol=1e-9):
    np.testing.assert_allclose(np.asarray(values, dtype=float), np.asarray(expected, dtype=float), atol=atol, rtol=0)


# --- the series RLC circuit with v_C(0) = 2 (samples/course_series_rlc_ic_*.cir) -------------------
#
# R = 3, L = 1, C = 0.5, V1 = x. KVL: x = R i + L i' + v_C and i = C v_C'.
# Capacitor voltage: LC v'' + RC v' + v = x, i.e. v'' + (R/L) v' + v/(LC) = x/(LC):
#   (D^2 + 3 D + 2) v = 2 x;  v(0-) = 2, v'(0-) = i(0-)/C = 0.
# Loop current: differentiate KVL, v_C' = i/C: L i'' + R i' + i/C = x', i.e. (D^2 + 3 D + 2) i = D x;
#   i(0-) = 0 and, x being 0 before 0, i'(0-) = (x - R i - v_C)/L = (0 - 0 - 2)/1 = -2.
# Check: zero-input v_C = 4 e^-t - 2 e^-2t has v(0) = 2, v'(0) = -4 + 4 = 0; i = C v' = -2 e^-t + 2 e^-2t
# has i(0) = 0, i'(0) = 2 - 4 = -2.


def test_series_rlc_capacitor_voltage_equation_and_initial_values():
    e = realize_api.ode(netc.load(SAMPLES / "course_series_rlc_ic_vc.cir"))
    close(e.q, [1, 3, 2])
    close(e.p, [2])
    close(e.y0, [2, 0])
    assert (e.input, e.output, e.degree, e.cancelled) == ("V1", "v(3)", 2, ())


def test_series_rlc_loop_current_equation_and_initial_values():
    e = realize_api.ode(netc.load(SAMPLES / "course_series_rlc_ic_current.cir"))
    close(e.q, [1, 3, 2])
    close(e.p, [1, 0])
    close(e.y0, [0, -2])
    assert e.output == "i(L1)" and e.x0 == {"i_L1": 0.0, "v_C1": 2.0}


def test_the_same_circuit_gives_both_equations_by_choosing_the_output():
    circuit = netc.load(SAMPLES / "course_series_rlc_ic_vc.cir")
    e = realize_api.ode(circuit, input="V1", output="i(L1)")
    close(e.p, [1, 0])
    close(e.y0, [0, -2])


def test_the_free_response_solves_the_equation_from_its_initial_values():
    e = realize_api.ode(netc.load(SAMPLES / "course_series_rlc_ic_vc.cir"))
    for t in (0.0, 0.4, 1.3, 3.0):
        assert free_response(e, t) == pytest.approx(4 * np.exp(-t) - 2 * np.exp(-2 * t), abs=1e-12)


def test_text_is_written_as_the_notes_write_it():
    text = ode_text(realize_api.ode(netc.load(SAMPLES / "course_series_rlc_ic_current.cir")))
    assert "(D^2 + 3 D + 2) y = D x" in text
    assert "y'' + 3 y' + 2 y = x'" in text
    assert "y(0-) = 0, y'(0-) = -2" in text


# --- seed 001, example 1.11: the RRLC circuit, and its cancellation ---------------------------------
#
# D(p) y = N(p) x with D = p^2 + (1/(R1 C) + 1/(R2 C)) p + 1/(LC) and N = (1/R2) p (p + 1/(R1 C)).
# R1 = 1, R2 = 2, C = 0.25, L = 1: (D^2 + 6 D + 4) y = (0.5 D^2 + 2 D) x.
# With C = 0.5 (R1 C = L/R2 = 0.5): D = p^2 + 3p + 2 = (p + 1)(p + 2), N = 0.5 p (p + 2):
# (D + 1) y = 0.5 D x after cancelling (D + 2), the mode that V1 cannot excite (left eigenvector
# [1, -1] of A = [[-3, 2], [-1, 0]]; see tests/compiler/test_kalman.py).


def test_rrlc_equation_is_the_notes_one():
    e = realize_api.ode(netc.load(SAMPLES / "s1_ex1_11_rrlc.cir"))
    close(e.q, [1, 6, 4])
    close(e.p, [0.5, 2, 0])


def test_rrlc_cancellation_reduces_the_order_and_says_what_cancelled():
    e = realize_api.ode(netc.load(SAMPLES / "s1_ex1_11_rrlc_cancellation.cir"))
    close(e.q, [1, 1])
    close(e.p, [0.5, 0])
    close(e.full_q, [1, 3, 2])
    close(e.full_p, [0.5, 1, 0])
    (mode,) = e.cancelled
    assert mode.value == pytest.approx(-2) and mode.kind == "uncontrollable" and mode.elements == ("C1", "L1")
    assert "order 1 < 2 states: cancelled -2 (uncontrollable" in ode_text(e)


def test_an_initial_state_that_excites_the_hidden_mode_keeps_it_in_the_equation():
    # x0 = (v_C, i_L) = (1, 0): v_C - i_L = 1 excites the mode -2, which y = -0.5 v_C + 0.5 x shows.
    # y(0-) = -0.5; y'(0-) = C A x0 = [-0.5, 0] [[-3, 2], [-1, 0]] [1, 0]' = [-0.5, 0] [-3, -1]' = 1.5.
    circuit = load("s1_ex1_11_rrlc_cancellation.cir", replace=("C1 2 0 0.5", "C1 2 0 0.5 IC=1"))
    e = realize_api.ode(circuit)
    close(e.q, [1, 3, 2])
    close(e.p, [0.5, 1, 0])
    close(e.y0, [-0.5, 1.5])
    assert [r for r, _ in e.shared] == [pytest.approx(-2)] and e.cancelled == ()
    assert "kept: (D + 2) divides both P and Q" in ode_text(e)
    model = netc.compile(circuit)
    for t in (0.0, 0.5, 2.0):
        assert free_response(e, t) == pytest.approx(model.C[0] @ la.expm(model.A * t) @ model.x0, abs=1e-12)


def test_an_initial_state_on_the_minimal_part_still_cancels():
    # x0 = (1, 1): v_C - i_L = 0, so the mode -2 stays unexcited and the order is 1; y(0-) = -0.5.
    e = realize_api.ode(
        load("s1_ex1_11_rrlc_cancellation.cir", replace=("C1 2 0 0.5\nL1 1 2 1", "C1 2 0 0.5 IC=1\nL1 1 2 1 IC=1"))
    )
    close(e.q, [1, 1])
    close(e.y0, [-0.5])


# --- improper outputs, shifted states, no input ------------------------------------------------------


def test_an_improper_output_has_a_numerator_of_higher_degree():
    # C1 = 2 uF straight across V1: i(C1) = C1 dV1/dt, so y = 2e-6 D x; the RC branch's mode -1000
    # (v_C2) does not reach i(C1): it is unobservable, and cancels.
    e = realize_api.ode(netc.load(SAMPLES / "degenerate_cap_across_source.cir"), output="i(C1)")
    close(e.q, [1])
    close(e.p, [2e-6, 0], atol=1e-18)
    assert e.improper and e.y0.size == 0
    (mode,) = e.cancelled
    assert mode.value == pytest.approx(-1000) and mode.kind == "unobservable" and mode.elements == ("C2",)
    assert "improper" in ode_text(e)


def test_a_shifted_state_starts_from_the_physical_initial_state():
    # V1 - C1 (1 uF) - node 2 - C2 (3 uF) || R1 (1k): v(2)/V1 = 0.25 s/(s + 250). The model state is
    # x~ = v_C1 - 0.75 V1, equal to v_C1 at 0- where V1 = 0. With v_C1(0-) = 2: v(2) = v(1) - v_C1 = -2,
    # and C1, C2 discharge in parallel through R1: v(2)' = -v(2)/(R (C1 + C2)) = 250 * 2 = 500.
    e = realize_api.ode(load("degenerate_capacitive_divider.cir", replace=("C1 1 2 1u", "C1 1 2 1u IC=2")))
    close(e.q, [1, 250])
    close(e.p, [0.25, 0])
    close(e.y0, [-2])
    e2 = realize_api.ode(netc.load(SAMPLES / "degenerate_capacitive_divider.cir"))
    close(e2.y0, [0])


def test_a_circuit_without_sources_has_the_homogeneous_equation_of_the_notes():
    # Seed 001, example 1.6 with every parameter 1:
    # p^3 + (R1/L + 1/(R2 C2)) p^2 + (1/(L C1) + (1 + R1/R2)/(L C2)) p + 1/(L C1 R2 C2) = p^3 + 2p^2 + 3p + 1.
    # v2(0) = 1 (C2 charged): y = v1, y' = v3 = 0 (i_L), y'' = v3' = -v1 + v2 - v3 = 1.
    e = realize_api.ode(netc.load(SAMPLES / "s1_ex1_6_lightning_surge_unit.cir"))
    close(e.q, [1, 2, 3, 1])
    close(e.y0, [0, 0, 1])
    assert e.input == "" and "= 0" in ode_text(e)


def test_ambiguous_or_unknown_signals_are_refused_with_the_choices():
    summer = netc.load(SAMPLES / "opamp_summer.cir")
    with pytest.raises(netc.NetcError, match="2 independent sources"):
        realize_api.ode(summer)
    with pytest.raises(netc.NetcError, match="not an independent source"):
        realize_api.ode(netc.load(SAMPLES / "course_series_rlc_ic_vc.cir"), input="V9")


def test_json_has_the_fixed_keys():
    data = realize_api.ode(netc.load(SAMPLES / "course_series_rlc_ic_vc.cir")).to_json()
    assert set(data) >= {"q", "p", "initial"} and set(data["initial"]) >= {"y0"}
    assert data["q"][0] == 1.0 and len(data["initial"]["y0"]) == len(data["q"]) - 1


# --- seed 001, example 1.12: from (A, b, c, d) ---------------------------------------------------------
#
# A = [[0, 1], [-1, -2]], b = [0, 1], c = [0, -2], d = 1: (pI - A)^-1 = [[p + 2, 1], [-1, p]]/(p + 1)^2,
# c (pI - A)^-1 b = -2p/(p + 1)^2, so (p^2 + 2p + 1) y = (p^2 + 1) x.


def test_example_1_12_equation_from_its_state_equations():
    e = differential_equation([[0, 1], [-1, -2]], [0, 1], [0, -2], [1])
    close(e.q, [1, 2, 1])
    close(e.p, [1, 0, 1])


def test_example_1_13_common_factor_cancels():
    # b = [0, 1], c = [-1, -1], d = 1: (p^2 + 2p + 1) y = p (p + 1) x, i.e. (p + 1) y = p x.
    e = differential_equation([[0, 1], [-1, -2]], [0, 1], [-1, -1], [1])
    close(e.q, [1, 1])
    close(e.p, [1, 0])
    close(e.full_q, [1, 2, 1])
    close(e.full_p, [1, 1, 0])
    assert [m.kind for m in e.cancelled] == ["unobservable"]


# --- properties -----------------------------------------------------------------------------------------


def free_response(e, t: float) -> float:
    """y(t) of Q(D) y = 0 from y0: the companion system of q."""
    r = e.degree
    if r == 0:
        return 0.0
    M = np.zeros((r, r))
    M[np.arange(r - 1), np.arange(1, r)] = 1.0
    M[-1] = -e.q[1:][::-1]
    return float((la.expm(M * t) @ e.y0)[0])


@given(
    seed=st.integers(0, 2**32 - 1),
    parts=st.tuples(st.integers(1, 3), st.integers(0, 2), st.integers(0, 2), st.integers(0, 1)),
)
# random profile: a weakly observable mode (|c v| = 1e-4) 0.04 from a pair: the staircase's fourth value
# is 4e-6, it divides that block's rounding, and three exactly hidden modes looked observable (degree 7)
@example(seed=121, parts=(2, 2, 2, 1))
# random profile on an older main: degree 6 for 4 (cond T 7.4, so not the generator); today's minimal
# realization (every rank decision at its own scale) gets 4
@example(seed=842993, parts=(2, 1, 2, 1))
def test_the_equation_reproduces_the_free_and_the_forced_response(seed, parts):
    model = kalman_form(seed, parts)
    A, B, C, D = (np.asarray(M, dtype=float) for M in model.dense())
    x0 = np.random.default_rng(seed + 5).normal(size=A.shape[0])
    e = differential_equation(A, B[:, 0], C[0], [D[0, 0]], x0)
    a, b, c, d = parts
    assert e.degree == a + c  # the input excites a modes, the initial state also the c observable hidden ones
    assert len(e.shared) >= 1 if c else e.shared == ()
    for t in (0.0, 0.3, 1.1):
        assert free_response(e, t) == pytest.approx(
            C[0] @ la.expm(A * t) @ x0, abs=1e-8 * np.linalg.norm(C) * np.linalg.norm(x0)
        )
    for s in (0.5 + 1j, 2.0, -0.2 + 3j):
        h = C[0] @ np.linalg.solve(s * np.eye(A.shape[0]) - A, B[:, 0]) + D[0, 0]
        assert np.polyval(e.p, s) / np.polyval(e.q, s) == pytest.approx(h, rel=1e-8)
    relaxed = differential_equation(A, B[:, 0], C[0], [D[0, 0]])
    assert (
        relaxed.degree == a and sum(m.multiplicity * (2 if m.value.imag else 1) for m in relaxed.cancelled) == b + c + d
    )
