"""``netc reduce``: compile's JSON plus error and method, every export format, and clear errors for bad requests."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import scipy.io

import netc
from netc.commands.reduce import FORMATS
from netc.compiler.report import LATEX
from tests.cli.running import run
from tests.mor.netlists import ladder_response, rc_ladder, rlc_line
from tests.support import ngspice

ROOT = Path(__file__).resolve().parents[2]
RC_CR = ROOT / "samples" / "s0_ex6_3c_rc_cr_ladder.cir"
#: the keys of DESIGN.md's compile shape
COMPILE_KEYS = {"title", "states", "inputs", "outputs", "A", "B", "C", "D", "x0", "eliminated"}


@pytest.fixture
def ladder(tmp_path) -> Path:
    path = tmp_path / "ladder.cir"
    path.write_text(rc_ladder(400))
    return path


def _json(capsys, *argv) -> dict:
    status, out, err = run(capsys, "reduce", *argv, "--format", "json")
    assert status == 0, err
    return json.loads(out)


def test_json_is_compiles_shape_plus_error_and_method(capsys, ladder):
    data = _json(capsys, ladder, "--order", "6")
    assert COMPILE_KEYS <= set(data) and isinstance(data["error"], float) and data["method"] == "prima"
    assert data["states"] == [f"z{k}" for k in range(1, 7)]
    assert data["inputs"] == ["V1"] and data["outputs"] == ["v(n400)"]
    A, B, C, D = (np.array(data[k]) for k in "ABCD")
    assert A.shape == (6, 6) and B.shape == (6, 1) and C.shape == (1, 6) and D.shape == (1, 1)
    # the reduced model in the JSON against the chain matrix of the ladder, on the grid it reports
    f = np.concatenate([[0.0], np.geomspace(data["grid"]["fmin"], data["grid"]["fmax"], 40)])
    s = 2j * np.pi * f
    H = np.array([(C @ np.linalg.solve(p * np.eye(6) - A, B) + D)[0, 0] for p in s])
    error = np.abs(H - ladder_response(400, f)).max()
    assert error <= data["error"] * 1.01 + 1e-15  # its own grid is denser: it finds at least this much
    assert data["errors"][0]["input"] == "V1" and data["errors"][0]["output"] == "v(n400)"
    assert data["passivity"]["passive"] is True and data["full_model"]["unknowns"] == 402


def test_tol_picks_the_smallest_order_that_meets_it(capsys, ladder):
    data = _json(capsys, ladder, "--tol", "1e-4")
    order = data["order"]
    assert data["tol_met"] is True and data["error"] <= 1e-4 and order > 1
    below = _json(capsys, ladder, "--order", str(order - 1))
    assert below["error"] > 1e-4


def test_balanced_json_carries_its_bound_and_hankel_values(capsys):
    data = _json(capsys, RC_CR, "--order", "1", "--method", "balanced")
    assert data["method"] == "balanced" and data["method_reason"] == "asked for"
    assert data["error_absolute"] <= data["error_bound"] * (1 + 1e-9)
    assert len(data["hankel_singular_values"]) == 2


def test_text_says_the_method_the_error_and_passivity(capsys, ladder):
    status, out, _ = run(capsys, "reduce", ladder, "--order", "4")
    assert status == 0
    assert "reduced by prima to 4 states from 402 MNA unknowns" in out
    assert "V1 -> v(n400): max |H - Hr|" in out and "passivity: passive" in out
    assert "d/dt z1 =" in out


@pytest.mark.parametrize("fmt", [f for f in FORMATS if f not in ("text", "json", "spice")])
def test_every_export_format_carries_the_reduced_model(capsys, ladder, tmp_path, fmt):
    target = tmp_path / f"reduced.{fmt}"
    status, out, err = run(capsys, "reduce", ladder, "--order", "3", "--format", fmt, "-o", target)
    assert status == 0 and out == "", err
    model = netc.reduce(netc.load(ladder), order=3).model
    if fmt == "npz":
        archive = np.load(target, allow_pickle=False)
        for name, matrix in zip("ABCD", model.dense()):
            np.testing.assert_array_equal(archive[name], matrix)
        assert tuple(archive["states"]) == ("z1", "z2", "z3") and tuple(archive["outputs"]) == ("v(n400)",)
    elif fmt == "mat":
        struct = scipy.io.loadmat(target)["model"][0, 0]
        np.testing.assert_array_equal(struct["A"], model.A)
    else:  # matlab and modelica write every entry in full, LaTeX as the report's renderer rounds it
        text = target.read_text()
        assert "z3" in text and "n400" in text
        written = LATEX.number if fmt == "latex" else lambda v: repr(float(v))
        assert all(written(v) in text for v in np.concatenate([m.ravel() for m in model.dense()]))


#: the reduced subcircuit driven by each input at unit AC in turn, every output saved
def _driving(subcircuit: str, inputs: int, outputs: int, driven: int) -> str:
    pins = " ".join([f"u{k + 1}" for k in range(inputs)] + [f"y{j + 1}" for j in range(outputs)])
    sources = [f"V{k + 1} u{k + 1} 0 DC 0 AC {1 if k == driven else 0}" for k in range(inputs)]
    return "\n".join(["reduced model in a circuit", subcircuit, *sources, f"X1 {pins} reduced", ".end", ""])


@pytest.mark.parametrize("reader", ["netc", "ngspice"])
def test_the_spice_export_is_a_subcircuit_whose_ac_response_is_the_reduced_models(capsys, tmp_path, reader):
    """The reduced model has no elements, so ``spice`` writes its state equations as a subcircuit of 1 F
    integrators and controlled sources; read back in a circuit it gives H_r(jw) = C (jwI - A)^-1 B + D."""
    deck = tmp_path / "two.cir"
    deck.write_text(rlc_line(6).replace(".end", "I2 n3 0 DC 0 AC 1\n.end"))
    status, out, err = run(capsys, "reduce", deck, "--order", "4", "--format", "spice", "--output", "v(n6)",
                           "--output", "i(V1)")  # fmt: skip
    assert status == 0, err
    model = netc.reduce(netc.load(deck), order=4, outputs=["v(n6)", "i(V1)"]).model
    A, B, C, D = model.dense()
    freqs = np.logspace(3, 9, 13)
    if reader == "ngspice" and not ngspice.available():
        pytest.skip("ngspice is not installed")
    for driven in range(B.shape[1]):
        text = _driving(out, B.shape[1], C.shape[0], driven)
        signals = [f"v(y{j + 1})" for j in range(C.shape[0])]
        if reader == "netc":
            _, found = netc.ac(netc.parse(text), freqs, outputs=signals)
            responses = {signal: np.asarray(found[signal]) for signal in signals}
        else:
            _, responses = ngspice.run_ac(text, signals, freqs)
        for w, f in zip(2j * np.pi * freqs, range(freqs.size)):
            expected = C @ np.linalg.solve(w * np.eye(A.shape[0]) - A, B[:, driven]) + D[:, driven]
            got = np.array([responses[signal][f] for signal in signals])
            assert np.allclose(got, expected, rtol=1e-9, atol=1e-12 * np.abs(expected).max()), (reader, driven)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--order", "0"], "at least one state"),
        (["--tol", "-1"], "positive tolerance"),
        (["--order", "3", "--band", "10"], "two frequencies"),
        (["--order", "3", "--band", "1k 10"], "0 <= F1 < F2"),
    ],
)
def test_bad_requests_are_misuse(capsys, ladder, argv, message):
    with pytest.raises(SystemExit) as caught:
        run(capsys, "reduce", ladder, *argv)
    captured = capsys.readouterr()
    assert caught.value.code == 2 and captured.out == "" and message in captured.err


def test_order_and_tol_together_are_misuse(capsys, ladder):
    with pytest.raises(SystemExit) as caught:
        run(capsys, "reduce", ladder, "--order", "3", "--tol", "1e-3")
    assert caught.value.code == 2


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--order", "2", "--input", "V9"], "netc: --input V9: 'V9' is not an independent source"),
        (["--order", "2", "--output", "v(nowhere)"], "netc: --output v(nowhere): there is no node 'nowhere'"),
        (["--order", "2", "--method", "balanced"], "{path}:1:1: error: "),
    ],
)
def test_circuit_errors_name_the_argument_or_the_file(capsys, tmp_path, argv, message):
    path = tmp_path / "integrator.cir"
    path.write_text("integrator\nI1 0 1 AC 1\nC1 1 0 1u\nR1 1 2 1k\nC2 2 0 1u\n.save v(2)\n.end\n")
    status, out, err = run(capsys, "reduce", path, *argv)
    assert status == 1 and out == ""
    assert err.startswith(message.format(path=path)), err  # a wrong name is the argument's fault, not the file's
    assert "Traceback" not in err
    if argv[-1] == "balanced":
        assert "asymptotically stable" in err


def test_a_netlist_error_keeps_its_position(capsys, tmp_path):
    path = tmp_path / "bad.cir"
    path.write_text("bad\nV1 1 0 AC 1\nR1 1 2 1k\nC1 2 0 one\n.end\n")
    status, out, err = run(capsys, "reduce", path, "--order", "1")
    assert status == 1 and out == "" and f"{path}:4:" in err


def test_a_circuit_without_sources_has_nothing_to_reduce(capsys, tmp_path):
    path = tmp_path / "free.cir"
    path.write_text("free\nR1 1 0 1k\nC1 1 0 1u\n.end\n")
    status, _, err = run(capsys, "reduce", path, "--order", "1")
    assert status == 1 and "no independent source" in err


def test_the_api_refuses_malformed_requests():
    circuit = netc.load(RC_CR)
    for kwargs in (
        {},
        {"order": 1, "tol": 1e-3},
        {"order": 0},
        {"order": 1.5},
        {"tol": 0},
        {"order": 1, "method": "x"},
    ):
        with pytest.raises(ValueError):
            netc.reduce(circuit, **kwargs)
    with pytest.raises(ValueError, match="band"):
        netc.reduce(circuit, order=1, band=(5.0, 1.0))


def test_a_tolerance_out_of_reach_is_a_warning_and_says_so_in_json(capsys, tmp_path):
    path = tmp_path / "line.cir"
    path.write_text(rlc_line(400))
    status, out, err = run(capsys, "reduce", path, "--tol", "1e-9", "--format", "json")
    data = json.loads(out)
    assert status == 0 and data["tol_met"] is False and data["error"] > 1e-9
    assert f"{path}:1:1: warning: the tolerance 1e-09 was not met" in err


DIODE = "diode and capacitor\nV1 a 0 DC 1 AC 1\nR1 a b 1k\nD1 b 0 dd\nC1 b 0 1n\n.model dd D(IS=1e-14 CJO=2p)\n.end\n"


def test_a_non_linear_circuit_is_reduced_as_its_small_signal_model_at_the_operating_point(capsys, tmp_path):
    """As compile takes it: the JSON carries the operating point, and the model compile's response."""
    deck = tmp_path / "diode.cir"
    deck.write_text(DIODE)
    data = _json(capsys, deck, "--order", "1", "--output", "v(b)")
    bias = netc.operating_point(netc.load(deck))
    assert data["at"] == "op" and data["operating_point"]["v(b)"] == pytest.approx(bias["v(b)"], rel=1e-12)
    assert any("linearized at the DC operating point" in note for note in data["notes"])
    full = netc.compile(netc.load(deck), outputs=["v(b)"])
    A, B, C, D = (np.array(data[k]) for k in "ABCD")
    for w in (1e3, 1e6, 1e9):
        reduced = C @ np.linalg.solve(1j * w * np.eye(A.shape[0]) - A, B) + D
        exact = full.C @ np.linalg.solve(1j * w * np.eye(full.A.shape[0]) - full.A, full.B) + full.D
        assert reduced == pytest.approx(exact, rel=1e-9)
