"""The ode and realize commands: JSON shapes (compile's for models), the notes' numbers, exit codes, streams."""

import json
from pathlib import Path

import numpy as np
import pytest

from netc.cli import main
from tests.cli.running import run

SAMPLES = Path(__file__).resolve().parents[2] / "samples"
RLC_VC = str(SAMPLES / "course_series_rlc_ic_vc.cir")
RLC_I = str(SAMPLES / "course_series_rlc_ic_current.cir")
RRLC = str(SAMPLES / "s1_ex1_11_rrlc.cir")
CANCELLATION = str(SAMPLES / "s1_ex1_11_rrlc_cancellation.cir")


def run_json(capsys, *argv):
    status, out, err = run(capsys, *argv, "--format", "json")
    assert status == 0, err
    return json.loads(out)


def misuse(capsys, *argv) -> str:
    with pytest.raises(SystemExit) as exit_:
        main(list(argv))
    captured = capsys.readouterr()
    assert exit_.value.code == 2 and captured.out == ""
    return captured.err


def assert_model(data, A, B, C, D):
    for key, want in zip("ABCD", (A, B, C, D)):
        np.testing.assert_allclose(
            np.array(data[key], dtype=float), np.array(want, dtype=float), atol=1e-9, rtol=0, err_msg=key
        )


# --- netc ode -------------------------------------------------------------------------------------


def test_ode_json_of_the_capacitor_voltage(capsys):
    data = run_json(capsys, "ode", RLC_VC)
    np.testing.assert_allclose(data["q"], [1, 3, 2], atol=1e-9)
    np.testing.assert_allclose(data["p"], [2], atol=1e-9)
    np.testing.assert_allclose(data["initial"]["y0"], [2, 0], atol=1e-9)
    assert data["input"] == "V1" and data["output"] == "v(3)"


def test_ode_json_of_the_loop_current(capsys):
    data = run_json(capsys, "ode", RLC_I)
    np.testing.assert_allclose(data["p"], [1, 0], atol=1e-9)
    np.testing.assert_allclose(data["initial"]["y0"], [0, -2], atol=1e-9)


def test_ode_text_names_the_cancelled_mode_and_its_elements(capsys):
    status, out, _ = run(capsys, "ode", CANCELLATION, "--input", "V1", "--output", "i(R2)")
    assert status == 0
    assert "(D + 1) y = 0.5 D x" in out
    assert "cancelled -2 (uncontrollable; carried by v_C1 67%, i_L1 33%)" in out


def test_ode_of_an_improper_output(capsys):
    data = run_json(capsys, "ode", str(SAMPLES / "degenerate_cap_across_source.cir"), "--output", "i(C1)")
    assert data["improper"] and data["q"] == [1.0]
    np.testing.assert_allclose(data["p"], [2e-6, 0], atol=1e-15)


def test_ode_with_an_ambiguous_source_is_rejected_with_nothing_on_stdout(capsys):
    status, out, err = run(capsys, "ode", str(SAMPLES / "opamp_summer.cir"))
    assert status == 1 and out == ""
    assert "error: the circuit has 2 independent sources" in err and "Traceback" not in err


def test_ode_of_an_unknown_output_is_rejected(capsys):
    status, out, err = run(capsys, "ode", RLC_VC, "--output", "v(99)")
    assert status == 1 and out == "" and "no node '99'" in err


# --- netc realize --------------------------------------------------------------------------------


def test_observable_form_of_exercise_6_4(capsys):
    data = run_json(capsys, "realize", "--tf", "1 0 -2", "1 2 1", "--form", "observable")
    assert_model(data, [[0, -1], [1, -2]], [[-3], [-2]], [[0, 1]], [[1]])
    assert data["states"] == ["q1", "q2"] and data["form"] == "observable"
    for key in ("title", "states", "inputs", "outputs", "A", "B", "C", "D", "x0", "eliminated"):
        assert key in data


def test_jordan_form_of_exercise_6_4(capsys):
    data = run_json(capsys, "realize", "--tf", "1 0 -2", "1 2 1", "--form", "jordan")
    assert_model(data, [[-1, 0], [1, -1]], [[-1], [-2]], [[0, 1]], [[1]])


def test_controllable_form_of_example_1_10(capsys):
    data = run_json(capsys, "realize", "--tf", "1 2 -1", "1 2 3 4", "--form", "controllable")
    assert_model(data, [[0, 1, 0], [0, 0, 1], [-4, -3, -2]], [[0], [0], [1]], [[-1, 2, 1]], [[0]])


def test_companion_form_of_the_rrlc_circuit(capsys):
    data = run_json(capsys, "realize", RRLC, "--form", "controllable")
    assert_model(data, [[0, 1], [-4, -6]], [[0], [1]], [[-2, -1]], [[0.5]])
    assert data["inputs"] == ["V1"] and data["outputs"] == ["i(R2)"]


def test_minimal_realization_of_a_non_minimal_function(capsys):
    data = run_json(capsys, "realize", "--tf", "1 1 0", "1 2 1", "--form", "minimal")
    assert_model(data, [[-1]], [[1]], [[-1]], [[1]])


def test_modal_form_with_a_complex_pair(capsys):
    # (s + 1)/((s + 2)(s^2 + 2s + 5)): residues -1/5 at -2 and 1/10 - j/5 at -1 + 2j (tests/compiler/test_realization.py)
    data = run_json(capsys, "realize", "--tf", "1 1", "1 4 9 10", "--form", "modal")
    assert_model(data, [[-2, 0, 0], [0, -1, -2], [0, 2, -1]], [[-0.2], [0.1], [-0.2]], [[1, 2, 0]], [[0]])


def test_dual_of_a_circuit_swaps_its_signals(capsys):
    data = run_json(capsys, "realize", RLC_VC, "--form", "dual")
    assert data["inputs"] == ["v(3)"] and data["outputs"] == ["V1"]
    assert_model(data, [[0, -1], [2, -3]], [[1], [0]], [[0, 1]], [[0]])


def test_kalman_report_of_the_cancellation(capsys):
    status, out, _ = run(capsys, "realize", CANCELLATION, "--form", "kalman")
    assert status == 0
    assert "controllability: rank 1 of 2" in out and "observability: rank 2 of 2" in out
    assert "-2 (uncontrollable; carried by v_C1 67%, i_L1 33%) -> C1, L1" in out
    assert "minimal realization (1 state)" in out


def test_kalman_json(capsys):
    data = run_json(capsys, "realize", CANCELLATION, "--form", "kalman")
    assert data["controllability"]["rank"] == 1 and data["observability"]["rank"] == 2
    (mode,) = data["hidden_modes"]
    assert mode["kind"] == "uncontrollable" and mode["elements"] == ["C1", "L1"]
    assert mode["value"] == pytest.approx([-2, 0])
    np.testing.assert_allclose(data["controllability"]["matrix"], [[1, -1], [1, -1]], atol=1e-12)
    assert len(data["minimal"]["states"]) == 1


def test_a_leading_negative_coefficient_is_read(capsys):
    data = run_json(capsys, "realize", "--tf", "-1 2", "1 2")  # (-s + 2)/(s + 2) = -1 + 4/(s + 2)
    assert_model(data, [[-2]], [[1]], [[4]], [[-1]])


def test_brackets_and_commas_are_accepted(capsys):
    data = run_json(capsys, "realize", "--tf", "[1, 0, -2]", "[1, 2, 1]", "--form", "observable")
    assert_model(data, [[0, -1], [1, -2]], [[-3], [-2]], [[0, 1]], [[1]])


def test_improper_function_is_rejected_with_exit_1(capsys):
    status, out, err = run(capsys, "realize", "--tf", "1 0 0", "1 1")
    assert status == 1 and out == "" and "improper" in err


def test_neither_or_both_sources_of_a_system_is_misuse(capsys):
    assert "FILE or --tf" in misuse(capsys, "realize")
    assert "FILE or --tf" in misuse(capsys, "realize", RRLC, "--tf", "1", "1 1")


def test_bad_coefficients_are_misuse(capsys):
    assert "not a list of numbers" in misuse(capsys, "realize", "--tf", "1 x", "1 2")


def test_signals_with_tf_are_misuse(capsys):
    assert "--tf has one input" in misuse(capsys, "realize", "--tf", "1", "1 1", "--output", "v(1)")


def test_two_outputs_for_a_canonical_form_is_misuse(capsys):
    assert "one --output" in misuse(capsys, "realize", RLC_VC, "--output", "v(3)", "--output", "i(L1)")


def test_help_lists_both_commands(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    assert "ode" in out and "realize" in out
