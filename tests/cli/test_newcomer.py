"""What a newcomer hit, each with the old failure in a comment: formats, silent zeros, warnings, names, noise."""

import io
import json
import warnings
from pathlib import Path

import numpy as np
import pytest
import scipy.io

import netc
from netc.cli import main
from tests.cli.running import run

SAMPLES = Path(__file__).resolve().parents[2] / "samples"
RLC = SAMPLES / "course_series_rlc_ic_vc.cir"
LADDER = SAMPLES / "s0_ex6_3c_rc_cr_ladder.cir"  # V1 1 0 AC 1, R1 1-2 1k, C1 2-0 1u, C2 2-3 1u, R2 3-0 1k


@pytest.mark.parametrize("name, check", [
    ("model.mat", lambda p: list(scipy.io.loadmat(p, simplify_cells=True)["model"]["StateName"]) == ["v_C1", "i_L1"]),
    ("model.npz", lambda p: list(np.load(p, allow_pickle=False)["states"]) == ["v_C1", "i_L1"]),
    ("model.json", lambda p: json.loads(p.read_text())["states"] == ["v_C1", "i_L1"]),
    ("model.m", lambda p: "ss(" in p.read_text()),
])  # fmt: skip
def test_the_format_comes_from_the_extension(tmp_path, capsys, name, check):
    # was: -o model.mat wrote the text report under a .mat name, exit 0
    status, out, _ = run(capsys, "compile", RLC, "-o", tmp_path / name)
    assert status == 0 and out == "" and check(tmp_path / name)


def test_an_unknown_extension_without_format_is_misuse(tmp_path, capsys):
    with pytest.raises(SystemExit) as caught:
        main(["compile", str(RLC), "-o", str(tmp_path / "model.bin")])
    assert caught.value.code == 2 and not (tmp_path / "model.bin").exists()
    assert "its extension does not say which format" in capsys.readouterr().err


def test_binary_is_refused_on_a_terminal_and_dash_is_standard_output(capsys, monkeypatch):
    # was: -o - wrote a file named "-"
    monkeypatch.setattr("sys.stdout.isatty", lambda: True)
    with pytest.raises(SystemExit) as caught:
        main(["compile", str(RLC), "--format", "npz", "-o", "-"])
    assert caught.value.code == 2 and "is binary" in capsys.readouterr().err
    assert not Path("-").exists()


def test_binary_goes_to_standard_output_when_it_is_a_file(tmp_path, monkeypatch):
    sink = io.BytesIO()
    monkeypatch.setattr("sys.stdout", io.TextIOWrapper(sink))
    assert main(["compile", str(RLC), "--format", "npz", "-o", "-"]) == 0
    assert list(np.load(io.BytesIO(sink.getvalue()), allow_pickle=False)["states"]) == ["v_C1", "i_L1"]


def test_ac_without_ac_values_warns_naming_the_sources(capsys, monkeypatch):
    # was: -inf dB everywhere, no word, exit 0
    deck = "rc\nV1 1 0 DC 1\nR1 1 2 1k\nC1 2 0 1u\n"
    status, out, err = run(capsys, "ac", "-", "--sweep", "dec 1 10 100", stdin=deck, monkeypatch=monkeypatch)
    assert status == 0 and "-inf" in out
    assert "<stdin>:2:1: warning: no source has an AC value (V1)" in err
    assert "hint: give the input an AC magnitude on its card, e.g. `V1 in 0 DC 0 AC 1`" in err
    assert "NetcWarning" not in err  # printed as a diagnostic, not as a Python warning


def test_impedance_at_a_node_held_by_a_source_says_why_and_offers_the_source(capsys):
    # was: Z = 0 with no word
    status, out, err = run(capsys, "impedance", LADDER, "1")
    assert status == 0 and "Z(0) = 0 ohm" in out
    assert "warning: Z(1,0) = 0: V1 holds the voltage there" in err and "--source V1" in err
    status, out, _ = run(capsys, "impedance", LADDER, "--source", "V1", "--format", "json")
    data = json.loads(out)
    s = 1e3j  # V1 sees R1 + 1/(s C1) || (1/(s C2) + R2)
    z = 1e3 + 1 / (s * 1e-6 + 1 / (1 / (s * 1e-6) + 1e3))
    value = np.polyval(data["num"], s) / np.polyval(data["den"], s)
    assert (data["from"], data["to"]) == ("1", "0") and value == pytest.approx(z, rel=1e-12)


def test_impedances_and_admittances_are_labelled_by_their_value_at_zero(capsys):
    # was: "DC gain H(0)" for an impedance
    _, out, _ = run(capsys, "impedance", RLC, "3")
    assert "Z(0) = 3 ohm" in out and "DC gain" not in out
    _, out, _ = run(capsys, "impedance", RLC, "3", "--admittance")
    assert "Y(0) = 0.3333333333 S" in out


def test_text_and_csv_frequencies_carry_no_float_noise_json_keeps_them_exact(capsys):
    # a decade sweep steps by multiplication: its 100 Hz is 100.00000000000001
    _, out, _ = run(capsys, "ac", RLC, "--sweep", "dec 2 10 1k", "--format", "csv")
    assert [line.split(",")[0] for line in out.splitlines()[1:]] == [
        "10.0",
        "31.6227766",
        "100.0",
        "316.227766",
        "1000.0",
    ]
    _, out, _ = run(capsys, "ac", RLC, "--sweep", "dec 2 10 1k", "--format", "json")
    assert json.loads(out)["freq"][2] == 100.00000000000001  # the frequency the response was computed at


def test_the_ac_table_phase_is_unwrapped_like_the_plot(capsys, monkeypatch):
    # three RC sections: the phase runs to -270 deg; wrapped it jumped from -180 to +180
    deck = "rc3\nV1 1 0 AC 1\nR1 1 2 1k\nC1 2 0 1u\nE1 3 0 2 0 1\nR2 3 4 1k\nC2 4 0 1u\nE2 5 0 4 0 1\nR3 5 6 1k\nC3 6 0 1u\n"
    _, out, _ = run(
        capsys, "ac", "-", "--sweep", "dec 1 10 100k", "--output", "v(6)", stdin=deck, monkeypatch=monkeypatch
    )
    phases = [float(line.split()[2]) for line in out.splitlines()[1:]]
    expected = -3 * np.degrees(np.arctan(2 * np.pi * np.array([10, 100, 1e3, 1e4, 1e5]) * 1e-3))
    np.testing.assert_allclose(phases, expected, atol=1e-7)


def test_plot_says_which_file_it_wrote_and_prints_no_table_unless_asked(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    path = tmp_path / "bode.png"
    status, out, err = run(capsys, "ac", RLC, "--sweep", "dec 2 1 10", "--plot", path)
    assert status == 0 and out == "" and err == f"netc: wrote {path}\n" and path.is_file()
    status, out, err = run(capsys, "ac", RLC, "--sweep", "dec 2 1 10", "--plot", path, "--format", "text")
    assert "freq [Hz]" in out


def test_to_control_keeps_a_title_readable_and_names_a_transfer_function():
    control = pytest.importorskip("control")
    ckt = netc.parse("Q = 0.707 filter\nV1 1 0 AC 1\nR1 1 2 1k\nC1 2 0 1u\n.print ac v(2)\n")
    # was: "Q = 0:707 filter" and "sys[3]"
    assert netc.compile(ckt).to_control().name == "Q = 0\u2024707 filter"
    (h,) = netc.transfer_functions(ckt)
    system = h.to_control()
    assert isinstance(system, control.TransferFunction) and system.name == "v(2)/V1"


def test_the_api_issues_warnings_once_each_as_netc_warnings():
    # was: the warnings stayed in ckt.diagnostics, unseen by a script
    deck = "warned\nV1 1 0 AC 1\nR1 1 2 1k\nC1 2 0 1F\nR2 2 0 1M\n"  # 1F is a femtofarad, 1M a milliohm
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ckt = netc.parse(deck)
    issued = [w for w in caught if issubclass(w.category, netc.NetcWarning)]
    assert [w.message.diagnostic for w in issued] == list(ckt.diagnostics) and len(issued) == 2
    assert issued[0].filename == __file__  # it points at the caller's line, not inside netc
    assert str(issued[0].message).startswith("<string>:4:8: warning: C1: '1F' is 1e-15 F")
    assert issubclass(netc.NetcWarning, UserWarning)
    with warnings.catch_warnings():
        warnings.simplefilter("error", netc.NetcWarning)  # a script can make them errors
        with pytest.raises(netc.NetcWarning):
            netc.parse(deck)


def test_the_api_takes_a_sweep_as_written_on_a_card():
    # was: netc.ac(ckt, "dec 2 10 1k") raised a bare ValueError
    ckt = netc.parse("rc\nV1 1 0 AC 1\nR1 1 2 1k\nC1 2 0 1u\n")
    freqs, _ = netc.ac(ckt, "dec 2 10 1k")
    np.testing.assert_allclose(freqs, [10, 10**1.5, 100, 10**2.5, 1000], rtol=1e-12)
    with pytest.raises(netc.ArgumentError, match="is no AC sweep") as caught:
        netc.ac(ckt, "decade 2 10 1k")
    assert isinstance(caught.value, ValueError) and caught.value.diagnostics[0].span is None


def test_compile_input_zeroes_the_other_sources(capsys, monkeypatch):
    # node 2 joined to V1 by R1 = 1k and to V2 by R2 = 2k, C1 = 1u to ground: with V2 zeroed (a short),
    # C dv/dt = (V1 - v)/R1 - v/R2, so A = -(1/R1 + 1/R2)/C and B = 1/(R1 C)
    deck = "two sources\nV1 1 0 DC 1\nV2 3 0 DC 2\nR1 1 2 1k\nR2 3 2 2k\nC1 2 0 1u\n.print tran v(2)\n"
    status, out, _ = run(
        capsys, "compile", "-", "--input", "V1", "--format", "json", stdin=deck, monkeypatch=monkeypatch
    )
    data = json.loads(out)
    assert status == 0 and data["inputs"] == ["V1"]
    np.testing.assert_allclose(data["A"], [[-(1e-3 + 0.5e-3) / 1e-6]], rtol=1e-12)
    np.testing.assert_allclose(data["B"], [[1e-3 / 1e-6]], rtol=1e-12)
    assert any("the other sources (V2) are zeroed" in note for note in data["notes"])
