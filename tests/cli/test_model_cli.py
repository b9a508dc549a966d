"""The compile, tf and impedance commands keep DESIGN.md's contract: JSON shapes, exit codes, streams."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from netc.cli import main
from tests.cli.running import run

SAMPLES = Path(__file__).resolve().parents[2] / "samples"
RLC = str(SAMPLES / "course_series_rlc_ic_vc.cir")


def test_compile_json_has_the_fixed_keys_and_shapes(capsys):
    status, out, _ = run(capsys, "compile", RLC, "--format", "json")
    data = json.loads(out)
    assert status == 0
    for key in ("title", "states", "inputs", "outputs", "A", "B", "C", "D", "x0", "eliminated"):
        assert key in data
    n, m, p = len(data["states"]), len(data["inputs"]), len(data["outputs"])
    assert [len(data["A"]), len(data["A"][0])] == [n, n]
    assert [len(data["B"]), len(data["B"][0])] == [n, m]
    assert [len(data["C"]), len(data["C"][0])] == [p, n]
    assert [len(data["D"]), len(data["D"][0])] == [p, m]
    assert len(data["x0"]) == n


def test_compile_text_shows_states_equations_and_labelled_matrices(capsys):
    status, out, _ = run(capsys, "compile", RLC)
    assert status == 0
    assert "v_C1 = v(3)" in out and "d/dt v_C1 = 2 i_L1" in out and "A =" in out


def test_rejected_output_exits_1_with_nothing_on_stdout(capsys):
    status, out, err = run(capsys, "compile", str(SAMPLES / "degenerate_cap_across_source.cir"), "--output", "i(C1)")
    assert status == 1 and out == ""
    assert "error: the output i(C1) depends on dV1/dt" in err and "Traceback" not in err


def test_standard_input_is_read_for_a_dash(capsys, monkeypatch):
    text = "rc\nV1 1 0 AC 1\nR1 1 2 1k\nC1 2 0 1u\n"
    status, out, _ = run(capsys, "tf", "-", "--output", "v(2)", "--format", "json", stdin=text, monkeypatch=monkeypatch)
    (h,) = json.loads(out)["transfer_functions"]
    assert (
        status == 0
        and h["den"] == pytest.approx([1.0, 1000.0], rel=1e-12)
        and h["input"] == "V1"
        and h["output"] == "v(2)"
    )
    assert set(h) >= {"input", "output", "num", "den", "zeros", "poles", "gain"}


def test_impedance_json_names_its_nodes(capsys):
    status, out, _ = run(
        capsys, "impedance", str(SAMPLES / "degenerate_current_driven_series_rlc.cir"), "1", "--format", "json"
    )
    data = json.loads(out)
    assert status == 0 and data["from"] == "1" and data["to"] == "0"
    assert data["num"] == pytest.approx([1.0, 3.0, 2.0]) and data["den"] == pytest.approx([1.0, 0.0])


def test_unknown_format_is_misuse_exit_2(capsys):
    with pytest.raises(SystemExit) as caught:
        main(["compile", RLC, "--format", "nope"])
    assert caught.value.code == 2


def test_missing_file_is_a_positioned_error_not_a_traceback(capsys):
    status, out, err = run(capsys, "compile", "no/such/file.cir")
    assert status == 1 and out == "" and "error:" in err and "Traceback" not in err


def test_help_lists_commands_with_examples_without_importing_scipy():
    code = "import sys; from netc.cli import main\ntry:\n    main(['--help'])\nexcept SystemExit: pass\nprint('scipy' in sys.modules)"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert "compile" in result.stdout and "examples:" in result.stdout
    assert result.stdout.strip().endswith("False")


def test_the_public_api_resolves_every_name_and_imports_no_numpy_until_used():
    code = ("import sys, netc\nlight = not {'numpy', 'scipy', 'lark'} & set(sys.modules)\n"
            "print(light, all(getattr(netc, name) is not None for name in netc.__all__))")  # fmt: skip
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert result.stdout.split() == ["True", "True"]


def test_a_linear_circuit_is_compiled_and_solved_without_loading_the_compiled_devices():
    """numba and the device equations cost start-up time that only a circuit with devices needs."""
    code = (
        "import sys, netc\n"
        "c = netc.parse('t\\nV1 1 0 1 AC 1\\nR1 1 2 1k\\nC1 2 0 1u\\n.tran 1u 1m\\n.end\\n')\n"
        "netc.compile(c); netc.transfer_functions(c); netc.operating_point(c); netc.transient(c)\n"
        "print(sorted(m for m in sys.modules if m == 'numba' or m.startswith('netc.compiler.devices')))"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]"
