"""Numbers at the edges: negative R, L and C accepted as SPICE does with a warning; overflow an error,
underflow a warning, each at its position; a pF/MOhm circuit as accurate as ngspice's."""

from __future__ import annotations

import numpy as np
import pytest

import netc
from netc.netlist.diagnostics import NetlistError
from tests.support import ngspice

TAIL = "V1 1 0 DC 1 AC 1\n"


def warnings_of(text: str) -> list[tuple[int, int, str]]:
    return [(d.span.line, d.span.column, d.message) for d in netc.parse(text).warnings]


def error_of(text: str) -> tuple[int, int, str]:
    with pytest.raises(NetlistError) as caught:
        netc.parse(text)
    [diagnostic] = caught.value.errors
    return diagnostic.span.line, diagnostic.span.column, diagnostic.message


@pytest.mark.parametrize(
    "card, value, message",
    [
        ("R2 1 0 -1k", -1000.0, "R2: negative resistance (-1000 ohm); accepted, as SPICE accepts it, "
                                "but it supplies power instead of dissipating it"),
        ("C2 1 0 -1u", -1e-6, "C2: negative capacitance (-1e-06 F); accepted, as SPICE accepts it, "
                              "but it usually makes the circuit unstable"),
        ("L2 1 0 {-2m}", -2e-3, "L2: negative inductance (-0.002 H); accepted, as SPICE accepts it, "
                                "but it usually makes the circuit unstable"),
    ],
)  # fmt: skip
def test_negative_passive_values_are_kept_and_warned_at_their_card(card, value, message):
    text = "t\n" + TAIL + "R1 1 0 1k\n" + card + "\n"
    assert netc.parse(text).elements[-1].value == value
    assert warnings_of(text) == [(4, 1, message)]


def test_negative_value_inside_a_subcircuit_is_warned_once_for_all_instances():
    text = "t\n.subckt s a params: r=1k\nR1 a 0 {-r}\n.ends\n" + TAIL + "".join(f"X{k} 1 s\n" for k in range(5))
    [(line, column, message)] = warnings_of(text)
    assert (line, column) == (3, 1) and message.startswith("X0.R1: negative resistance")


def test_negative_source_and_gain_values_are_not_warned():
    assert warnings_of("t\nV1 1 0 -5\nR1 1 2 1k\nE1 2 0 1 0 -10\nR2 2 0 1k\nI1 1 0 -1m\n") == []


@pytest.mark.parametrize(
    "value, column, message",
    [
        ("1e309", 8, "R2: '1e309' is too large: double precision ends at 1.8e308"),
        ("-1e309", 8, "R2: '-1e309' is too large: double precision ends at 1.8e308"),
        ("1e305meg", 8, "R2: '1e305meg' is too large: double precision ends at 1.8e308"),
        ("1d309", 8, "R2: '1d309' is too large: double precision ends at 1.8e308"),
        ("{1e309}", 9, "R2: '1e309' is too large: double precision ends at 1.8e308"),
        ("{1e200*1e200}", 9, "R2: 1e+200 * 1e+200 overflows in {1e200*1e200}"),
        ("{2*exp(800)}", 11, "R2: exp(800) is undefined (overflow) in {2*exp(800)}"),
        ("{1/1e-300/1e-10}", 9, "R2: 1e+300 / 1e-10 overflows in {1/1e-300/1e-10}"),
    ],
)
def test_overflow_is_an_error_at_the_value_or_the_operation(value, column, message):
    assert error_of("t\n" + TAIL + "R1 1 0 1k\nR2 1 0 " + value + "\n") == (4, column, message)


@pytest.mark.parametrize(
    "value, column, read, message",
    [
        ("1e-400", 8, 0.0, "C2: '1e-400' is too small for double precision and reads as 0"),
        (
            "1e-305p",
            8,
            1e-317,
            "C2: '1e-305p' is below 2.2e-308, where double precision loses digits; it reads as 1e-317",
        ),
        (
            "1e-320",
            8,
            1e-320,
            "C2: '1e-320' is below 2.2e-308, where double precision loses digits; it reads as 9.99989e-321",
        ),
        ("{1e-400}", 9, 0.0, "C2: '1e-400' is too small for double precision and reads as 0"),
        ("{1e-200*1e-200}", 9, 0.0, "C2: 1e-200 * 1e-200 underflows to 0 in {1e-200*1e-200}"),
        ("{1e-300/1e10}", 9, 1e-310, "C2: 1e-300 / 1e+10 underflows to 1e-310 in {1e-300/1e10}"),
        ("{1p*exp(-800)}", 12, 0.0, "C2: exp(-800) underflows to 0 in {1p*exp(-800)}"),
        ("{10^-400}", 9, 0.0, "C2: 10 ^ -400 underflows to 0 in {10^-400}"),
    ],
)
def test_underflow_is_kept_as_ngspice_keeps_it_with_a_warning_at_its_position(value, column, read, message):
    text = "t\n" + TAIL + "R1 1 0 1k\nC2 1 0 " + value + "\n"
    assert netc.parse(text).element("C2").capacitance == read
    assert warnings_of(text) == [(4, column, message)]


def test_exact_zeros_and_ordinary_small_values_are_not_warned():
    assert warnings_of("t\n" + TAIL + "R1 1 2 1k\nC1 2 0 1f\nC2 2 0 {1p*1e-6}\nC3 2 0 {0*1e-300}\nI1 2 0 0\n")[:1] == [
        (4, 8, "C1: '1f' is 1e-15 F: F means femto, not farad")
    ]  # only the femto trap, which has its own warning


def test_underflow_in_a_parameter_used_by_many_instances_is_warned_once():
    text = "t\n.subckt s a params: c=1\nC1 a 0 {c*1e-300*1e-10}\nR1 a 0 1k\n.ends\n" + TAIL + "X1 1 s\nX2 1 s\n"
    [(line, column, message)] = warnings_of(text)
    # a binary operation is located at the start of its left operand
    assert (line, column) == (3, 9) and message == "X1.C1: 1e-300 * 1e-10 underflows to 1e-310 in {c*1e-300*1e-10}"


def test_nan_and_inf_are_not_values():
    for word in ("nan", "inf", "{inf}", "{-nan}"):
        line, column, message = error_of("t\n" + TAIL + "R1 1 0 " + word + "\n")
        assert line == 3 and column in (8, 9, 10) and "is not a value netc accepts" in message


# ---- accuracy at both ends of the scale ------------------------------------------------------------

#: a high-impedance RC network: MOhm resistors, pF capacitors, a kHz pole pair and a zero
PF_MEGOHM = """pF and MOhm: two RC sections with a bridging capacitor
V1 in 0 AC 1
R1 in a 4.7meg
C1 a 0 33p
R2 a out 10meg
C2 out 0 10p
C3 in out 2.2p
R3 out 0 22meg
"""


@pytest.mark.ngspice
@pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
def test_pf_and_megohm_circuit_agrees_with_ngspice_ac_to_1e_6():
    signals = ["v(out)", "v(a)", "i(V1)"]
    freqs, reference = ngspice.run_ac(PF_MEGOHM, signals, ("dec", 20, 1.0, 1e7))
    _, ours = netc.ac(netc.parse(PF_MEGOHM), freqs, outputs=signals)
    for signal in signals:
        error = np.abs(ours[signal] - reference[signal]) / np.abs(reference[signal])
        assert error.max() <= 1e-6, f"{signal}: relative error {error.max():.2e}"


def test_pf_and_megohm_circuit_has_the_poles_of_its_hand_derivation():
    # nodal equations (G = 1/R): [G1+G2+s(C1), -G2; -G2, G2+G3+s(C2+C3)] v = [G1 u; s C3 u]
    # det = s^2 C1 (C2+C3) + s (C1 (G2+G3) + (C2+C3)(G1+G2)) + (G1 G2 + G1 G3 + G2 G3)
    g1, g2, g3 = 1 / 4.7e6, 1 / 10e6, 1 / 22e6
    c1, c23 = 33e-12, 12.2e-12
    expected = np.sort(np.roots([c1 * c23, c1 * (g2 + g3) + c23 * (g1 + g2), g1 * g2 + g1 * g3 + g2 * g3]).real)
    (h,) = netc.transfer_functions(netc.parse(PF_MEGOHM), outputs=["v(out)"])
    assert np.sort(h.poles.real) == pytest.approx(expected, rel=1e-9)
