"""``netc compile --format F [-o FILE]`` for every export format: files that reload exactly, text on stdout."""

from __future__ import annotations

import io
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.io

import netc
from netc.cli import main
from netc.compiler.exporters.latex import model_latex
from netc.compiler.exporters.matlab import model_matlab
from netc.compiler.exporters.modelica import model_modelica
from tests.cli.running import run

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "samples"
SALLEN_KEY = SAMPLES / "opamp_sallen_key_lowpass.cir"
FORMATS = ("json", "npz", "mat", "matlab", "modelica", "latex")

HIER = """two rc stages
.subckt rc in out
R1 in out 1k
C1 out 0 1u
.ends
V1 1 0 AC 1
X1 1 2 rc
X2 2 3 rc
.print ac v(3) i(X2.R1)
"""


def _model(path: Path):
    return netc.compile(netc.load(path))


def test_npz_to_a_file_reloads_exact_matrices_and_names(tmp_path, capsys):
    target = tmp_path / "sk.npz"
    status, out, _ = run(capsys, "compile", SALLEN_KEY, "--format", "npz", "-o", target)
    assert status == 0 and out == ""
    archive = np.load(target, allow_pickle=False)
    model = _model(SALLEN_KEY)
    for name, matrix in zip("ABCD", model.dense()):
        assert np.array_equal(archive[name], matrix)
    assert tuple(archive["states"]) == model.states == ("v_C1", "v_C2")
    assert tuple(archive["inputs"]) == ("V1",) and tuple(archive["outputs"]) == ("v(out)",)


def test_mat_to_a_file_reloads_with_cell_names(tmp_path, capsys):
    path = tmp_path / "two_stages.cir"
    path.write_text(HIER)
    target = tmp_path / "x.mat"
    assert run(capsys, "compile", path, "--format", "mat", "-o", target)[0] == 0
    struct = scipy.io.loadmat(target)["model"][0, 0]  # MATLAB's shapes: no squeezing
    model = _model(path)
    for name, matrix in zip("ABCD", model.dense()):
        assert np.array_equal(struct[name], matrix)
    assert [str(name[0]) for name in struct["StateName"][:, 0]] == ["v_X1.C1", "v_X2.C1"]
    assert [str(name[0]) for name in struct["OutputName"][:, 0]] == ["v(3)", "i(X2.R1)"]


def test_output_option_selects_the_exported_signals(tmp_path, capsys):
    target = tmp_path / "x.npz"
    argv = ["compile", SALLEN_KEY, "--output", "v(a)", "--output", "i(R1)", "--format", "npz", "-o", target]
    assert run(capsys, *argv)[0] == 0
    assert tuple(np.load(target, allow_pickle=False)["outputs"]) == ("v(a)", "i(R1)")


@pytest.mark.parametrize(
    ("fmt", "writer"), [("matlab", model_matlab), ("modelica", model_modelica), ("latex", model_latex)]
)
def test_text_formats_go_to_stdout_as_the_library_writes_them(capsys, fmt, writer):
    status, out, _ = run(capsys, "compile", SALLEN_KEY, "--format", fmt)
    assert status == 0 and out == writer(_model(SALLEN_KEY))


def test_text_format_to_a_file(tmp_path, capsys):
    target = tmp_path / "sk.m"
    status, out, _ = run(capsys, "compile", SALLEN_KEY, "--format", "matlab", "-o", target)
    assert status == 0 and out == ""
    assert target.read_text() == model_matlab(_model(SALLEN_KEY))


def test_binary_format_goes_to_a_pipe(tmp_path):
    command = [sys.executable, "-m", "netc", "compile", str(SALLEN_KEY), "--format", "npz"]
    result = subprocess.run(command, capture_output=True, check=True, cwd=ROOT)
    archive = np.load(io.BytesIO(result.stdout), allow_pickle=False)
    assert tuple(archive["states"]) == ("v_C1", "v_C2")


def test_binary_format_on_a_terminal_needs_o_and_is_misuse(capsys, monkeypatch):
    monkeypatch.setattr(sys.stdout, "isatty", lambda: True)
    with pytest.raises(SystemExit) as caught:
        main(["compile", str(SALLEN_KEY), "--format", "mat"])
    assert caught.value.code == 2
    assert "give -o FILE" in capsys.readouterr().err


def test_standard_input_exports_too(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(sys, "stdin", io.StringIO(HIER))
    target = tmp_path / "x.npz"
    assert run(capsys, "compile", "-", "--format", "npz", "-o", target)[0] == 0
    assert tuple(np.load(target, allow_pickle=False)["states"]) == ("v_X1.C1", "v_X2.C1")


def test_a_rejected_netlist_writes_no_file(tmp_path, capsys):
    path = tmp_path / "bad.cir"
    path.write_text("bad\nR1 1 0\n")
    target = tmp_path / "x.npz"
    status, out, err = run(capsys, "compile", path, "--format", "npz", "-o", target)
    assert status == 1 and out == "" and "error:" in err
    assert not target.exists()


@pytest.mark.parametrize("path", sorted(SAMPLES.glob("*.cir")), ids=lambda p: p.stem)
def test_every_sample_exports_in_every_format(tmp_path, capsys, path):
    model = _model(path)
    for fmt in FORMATS:
        target = tmp_path / f"model.{fmt}"
        status, _, err = run(capsys, "compile", path, "--format", fmt, "-o", target)
        assert status == 0, (fmt, err)
        assert target.stat().st_size > 0
    data = json.loads((tmp_path / "model.json").read_text())
    assert data["states"] == list(model.states)
    assert np.array_equal(np.array(data["A"], dtype=float).reshape(model.A.shape), model.dense()[0])
    archive = np.load(tmp_path / "model.npz", allow_pickle=False)
    assert np.array_equal(archive["A"], model.dense()[0]) and tuple(archive["outputs"]) == model.outputs


@pytest.mark.parametrize("fmt", ["json", "modelica"])  # latex writes a large matrix's corners only
def test_a_model_too_large_for_dense_text_is_refused_with_the_sparse_formats_named(capsys, monkeypatch, fmt):
    import netc.compiler.exporters.numbers as numbers

    monkeypatch.setattr(numbers, "DENSE_TEXT_LIMIT", 9)  # (states + outputs) * (states + inputs) = 3 * 3 with v(out)
    status, out, err = run(capsys, "compile", SALLEN_KEY, "--format", fmt, "--output", "v(out)")
    assert status == 0 and out
    status, out, err = run(capsys, "compile", SALLEN_KEY, "--format", fmt, "--output", "v(out)", "--output", "v(a)")
    assert status == 1 and out == ""
    assert err.startswith(f"{SALLEN_KEY}:1:1: error: the model has 2 states") and "--format npz" in err
    status, out, err = run(capsys, "compile", SALLEN_KEY, "--format", "npz", "-o", "/dev/null")
    assert status == 0
