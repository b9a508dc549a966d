"""The --symbolic, --ideal-limit and --closed-form options, the API's contract, and a numeric path without SymPy."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

import netc
from tests.cli.running import run

sympy = pytest.importorskip("sympy")

SAMPLES = Path(__file__).parents[2] / "samples"


def test_the_numeric_path_never_imports_sympy():
    code = (
        "import sys, netc\n"
        "ckt = netc.parse('rc\\nV1 1 0 AC 1\\nR1 1 2 1k\\nC1 2 0 1u\\n')\n"
        "netc.compile(ckt); netc.transfer_functions(ckt); netc.impedance(ckt, '2')\n"
        "print('sympy' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_rc_lowpass_is_written_in_time_constant_form(capsys):
    status, out, _ = run(capsys, "tf", SAMPLES / "course_first_order_step_rc.cir", "--symbolic", "--format", "json")
    (h,) = json.loads(out)["transfer_functions"]
    assert status == 0 and h["expression"] == "1/(C1*R1*s + 1)" and h["symbols"] == ["R1", "C1"]
    assert h["factors"][0]["tau"] == "C1*R1"  # tau = R C, the course's first-order answer


def test_parallel_rlc_quality_factor_is_r_sqrt_c_over_l():
    h = netc.symbolic_transfer_functions(netc.load(SAMPLES / "course_parallel_rlc.cir"))[0]
    from netc.compiler.symbolic.factors import denominator_factors

    (factor,) = denominator_factors(h)
    R, L, C = (sympy.Symbol(n, positive=True) for n in ("R1", "L1", "C1"))
    assert sympy.simplify(factor.parameters["Q"] - R * sympy.sqrt(C / L)) == 0
    assert sympy.simplify(factor.parameters["omega_n"] - 1 / sympy.sqrt(L * C)) == 0


def test_only_the_listed_names_stay_symbols(capsys):
    status, out, _ = run(capsys, "tf", SAMPLES / "course_series_rlc_ic_vc.cir", "--symbolic", "R1", "--format", "json")
    (h,) = json.loads(out)["transfer_functions"]
    assert h["symbols"] == ["R1"]
    # L = 1, C = 0.5: H = 1/(0.5 s^2 + 0.5 R s + 1)
    s, R = sympy.symbols("s R1")
    assert sympy.simplify(sympy.parse_expr(h["expression"]) - 1 / (s**2 / 2 + R * s / 2 + 1)) == 0


def test_ideal_limit_gives_the_nullor_answer_of_the_finite_gain_filter(capsys):
    # samples/opamp_mfb_bandpass_finite_gain.cir: as A0 -> infinity, H -> -1e4 s / (s^2 + 2000 s + 2e7)
    path = SAMPLES / "opamp_mfb_bandpass_finite_gain.cir"
    status, out, _ = run(capsys, "tf", path, "--symbolic", "R1", "--ideal-limit", "--format", "json")
    (h,) = json.loads(out)["transfer_functions"]
    s = sympy.Symbol("s")
    expr = sympy.parse_expr(h["expression"]).subs(sympy.Symbol("R1"), 10_000)
    assert sympy.simplify(expr - (-10_000 * s / (s**2 + 2000 * s + 20_000_000))) == 0


def test_a_finite_gain_stays_a_symbol_named_after_the_opamp():
    (h,) = netc.symbolic_transfer_functions(netc.load(SAMPLES / "opamp_mfb_bandpass_finite_gain.cir"), symbols=["E1"])
    assert h.symbols == ("E1",) and "Symbol('E1')" in h.expression  # parse_expr reads a bare E1 as SymPy's E1()
    assert sympy.Symbol("E1") in sympy.parse_expr(h.expression).free_symbols


def test_compile_symbolic_matrices_are_parsable_strings(capsys):
    status, out, _ = run(capsys, "compile", SAMPLES / "course_series_rlc_ic_vc.cir", "--symbolic", "--format", "json")
    data = json.loads(out)
    assert status == 0 and data["states"] == ["v_C1", "i_L1"]
    R, L, C = sympy.symbols("R1 L1 C1")
    A = [[sympy.parse_expr(x) for x in row] for row in data["A"]]
    assert A == [[0, 1 / C], [-1 / L, -R / L]]  # the notes' A for the series RLC


def test_compile_symbolic_text_gives_the_numbers_then_the_letters(capsys):
    status, out, err = run(capsys, "compile", SAMPLES / "course_series_rlc_ic_vc.cir", "--symbolic")
    assert status == 0, err
    numbers, letters = out.split("in letters:")
    assert "v_C1" in numbers and "A = [[0, 1/C1], [-1/L1, -R1/L1]]" in letters  # the notes' A for the series RLC


def test_coupled_inductor_mutual_is_k_sqrt_l1_l2(capsys):
    status, out, _ = run(capsys, "tf", SAMPLES / "degenerate_coupled_inductors.cir", "--symbolic", "--format", "json")
    (h,) = json.loads(out)["transfer_functions"]
    s, R1, R2, L1, L2, K1 = sympy.symbols("s R1 R2 L1 L2 K1", positive=True)
    M = K1 * sympy.sqrt(L1 * L2)
    expected = s * M * R2 / (s**2 * (L1 * L2 - M**2) + s * (L1 * R2 + L2 * R1) + R1 * R2)  # the sample's derivation
    got = sympy.parse_expr(h["expression"], local_dict={n.name: n for n in (s, R1, R2, L1, L2, K1)})
    assert sympy.simplify(got - expected) == 0


def test_tran_closed_form_json(capsys):
    path = SAMPLES / "course_series_rlc_ic_vc.cir"
    status, out, _ = run(capsys, "tran", path, "--closed-form", "--format", "json")
    t = sympy.Symbol("t")
    got = sympy.parse_expr(json.loads(out)["closed_form"]["v(3)"])
    assert status == 0 and sympy.simplify(got - (4 * sympy.exp(-t) - 2 * sympy.exp(-2 * t))) == 0


def test_a_bad_symbol_name_is_a_positioned_error_not_a_traceback(capsys):
    status, out, err = run(capsys, "tf", SAMPLES / "course_first_order_step_rc.cir", "--symbolic", "R9")
    assert status == 1 and out == "" and "error:" in err and "Traceback" not in err
    status, _, err = run(capsys, "tf", SAMPLES / "course_first_order_step_rc.cir", "--symbolic", "V1")
    assert status == 1 and "course_first_order_step_rc.cir:" in err and "input" in err


def test_a_ladder_too_large_to_expand_comes_in_nested_form():
    n = 14
    text = "ladder\nV1 n0 0 AC 1\n" + "".join(f"R{k} n{k - 1} n{k} 1k\nC{k} n{k} 0 1u\n" for k in range(1, n + 1))
    (h,) = netc.symbolic_transfer_functions(netc.parse(text), outputs=[f"v(n{n})"])
    assert h.is_nested and len(h.symbols) == 2 * n
    sympy.parse_expr(h.expression)  # readable back, and checked against the numeric model when built


DIODE = "diode divider\nV1 1 0 DC 1 AC 1\nR1 1 2 1k\nD1 2 0 dmod\n.model dmod d is=1e-14\n.print ac v(2)\n.end\n"


def test_a_circuit_with_a_device_is_answered_on_its_small_signal_circuit(tmp_path, capsys):
    """A diode enters as its small-signal conductance at the operating point (a symbol of its own), as every
    linear command takes it; this was an internal error (a compilation handed to the symbolic path)."""
    deck = tmp_path / "diode.cir"
    deck.write_text(DIODE)
    status, out, _ = run(capsys, "tf", deck, "--symbolic")
    assert status == 0 and "H(s) = 1/(Symbol('D1.g_d_d')*R1 + 1)" in out
    status, out, _ = run(capsys, "impedance", deck, "2", "--symbolic", "--format", "json")
    assert status == 0 and json.loads(out)["expression"] == "R1/(Symbol('D1.g_d_d')*R1 + 1)"
    # the operating point by hand: (1 - v)/R1 = Is (exp(v/Vt) - 1), Vt = k T/q at 27 C; g_d = Is/Vt exp(v/Vt)
    vt, v = 1.380649e-23 * 300.15 / 1.602176634e-19, 0.6
    for _ in range(100):
        f, df = (1 - v) / 1e3 - 1e-14 * (math.exp(v / vt) - 1), -1e-3 - 1e-14 / vt * math.exp(v / vt)
        v -= f / df
    (h,) = netc.symbolic_transfer_functions(netc.load(deck))
    got = h.evaluate({"R1": 1e3, "D1.g_d_d": 1e-14 / vt * math.exp(v / vt)}, [2j])[0]
    assert got == pytest.approx(1 / (1e-14 / vt * math.exp(v / vt) * 1e3 + 1), rel=1e-6)
