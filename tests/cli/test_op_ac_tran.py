"""netc op, ac, tran and discretize keep DESIGN.md's contract: JSON shapes, exit codes, streams, values."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from netc.cli import main
from tests.cli.running import run

SAMPLES = Path(__file__).resolve().parents[2] / "samples"
RC = str(SAMPLES / "course_first_order_step_rc.cir")  # V1 1 0 ... PULSE, R1 1k, C1 1u: tau = 1 ms
SALLEN_KEY = str(SAMPLES / "opamp_sallen_key_lowpass.cir")
HIGHPASS = str(SAMPLES / "s0_ex6_1a_cr_highpass.cir")


def test_op_json_is_a_flat_map_of_signals_with_spice_signs(capsys, monkeypatch):
    text = "divider\nV1 1 0 10\nR1 1 2 1k\nR2 2 0 1k\n"
    status, out, _ = run(capsys, "op", "-", "--format", "json", stdin=text, monkeypatch=monkeypatch)
    data = json.loads(out)
    assert status == 0
    assert data["v(1)"] == pytest.approx(10) and data["v(2)"] == pytest.approx(5)
    assert data["i(V1)"] == pytest.approx(-0.005)  # into + through the source: negative when it delivers power


def test_op_text_lists_each_signal_with_its_unit(capsys, monkeypatch):
    status, out, _ = run(capsys, "op", "-", stdin="d\nV1 1 0 2\nR1 1 0 1k\n", monkeypatch=monkeypatch)
    assert status == 0
    assert "v(1)  = 2 V" in out and "i(V1) = -0.002 A" in out


def test_op_floating_node_exits_1_naming_it_without_traceback(capsys, monkeypatch):
    text = "floating\nV1 1 0 1\nR1 1 2 1k\nC1 2 3 1u\nR2 3 4 1k\n"
    status, out, err = run(capsys, "op", "-", stdin=text, monkeypatch=monkeypatch)
    assert status == 1 and out == ""
    assert "no DC path to ground" in err and "3, 4" in err and "R_leak" in err and "Traceback" not in err


def test_ac_json_shape_and_the_rc_pole(capsys):
    status, out, _ = run(capsys, "ac", RC, "--sweep", "dec 10 1 1e5", "--output", "v(2)", "--format", "json")
    data = json.loads(out)
    assert status == 0 and set(data) == {"freq", "outputs"}
    freqs = np.array(data["freq"])
    y = np.array(data["outputs"]["v(2)"]["re"]) + 1j * np.array(data["outputs"]["v(2)"]["im"])
    assert freqs.size == 51
    np.testing.assert_allclose(y, 1 / (1 + 2j * np.pi * freqs * 1e-3), rtol=1e-12)


def test_ac_text_is_db_and_degrees(capsys):
    status, out, _ = run(capsys, "ac", RC, "--sweep", "lin 1 159.15494309189535 159.15494309189535", "--output", "v(2)")
    assert status == 0
    header, row = out.strip().splitlines()
    assert "|v(2)| [dB]" in header and "arg v(2) [deg]" in header
    freq, db, deg = row.split()
    assert float(db) == pytest.approx(-10 * math.log10(2), abs=1e-9)  # at 1/(2 pi tau): -3.01 dB, -45 deg
    assert float(deg) == pytest.approx(-45, abs=1e-9)


def test_ac_csv_has_re_and_im_columns(capsys):
    status, out, _ = run(capsys, "ac", RC, "--sweep", "dec 1 10 1k", "--output", "v(2)", "--format", "csv")
    lines = out.strip().splitlines()
    assert status == 0 and lines[0] == "freq,v(2) re,v(2) im" and len(lines) == 4


@pytest.mark.parametrize("sweep", ["dec 10", "log 10 1 10", "dec ten 1 10", "dec 1.5 1 10"])
def test_a_malformed_sweep_is_misuse(capsys, sweep):
    with pytest.raises(SystemExit) as caught:
        main(["ac", RC, "--sweep", sweep])
    assert caught.value.code == 2


def test_tran_json_on_the_grid_from_the_command_line(capsys):
    status, out, _ = run(capsys, "tran", RC, "--tstep", "0.5m", "--tstop", "2m", "--format", "json", "--output", "v(2)")
    data = json.loads(out)
    assert status == 0 and set(data) == {"time", "outputs"}
    t = np.array(data["time"])
    np.testing.assert_allclose(t, [0, 0.5e-3, 1e-3, 1.5e-3, 2e-3])
    np.testing.assert_allclose(data["outputs"]["v(2)"], 1 - np.exp(-t / 1e-3), atol=1e-5)  # the PULSE has 1 ns edges


def test_tran_step_of_the_sallen_key_settles_to_its_dc_gain(capsys):
    status, out, _ = run(capsys, "tran", SALLEN_KEY, "--step", "V1", "--output", "v(out)", "--format", "csv")
    rows = [line.split(",") for line in out.strip().splitlines()]
    assert status == 0 and rows[0] == ["time", "v(out)"]
    assert float(rows[-1][1]) == pytest.approx(1.0, abs=1e-3)


def test_tran_impulse_reports_the_delta_term_apart(capsys):
    # C-R high-pass: g(t) = delta(t) - (1/RC) e^{-t/RC}
    status, out, _ = run(capsys, "tran", HIGHPASS, "--impulse", "V1", "--format", "json")
    data = json.loads(out)
    assert status == 0
    (signal,) = data["outputs"]
    assert data["delta"][signal] == pytest.approx(1.0)
    assert data["outputs"][signal][0] < 0


def test_tran_step_and_impulse_exclude_each_other(capsys):
    with pytest.raises(SystemExit) as caught:
        main(["tran", RC, "--step", "V1", "--impulse", "V1"])
    assert caught.value.code == 2


def test_tran_unreadable_time_is_misuse(capsys):
    with pytest.raises(SystemExit) as caught:
        main(["tran", RC, "--tstep", "soon"])
    assert caught.value.code == 2


def test_discretize_zoh_of_the_rc_is_e_to_the_minus_T_over_tau(capsys):
    status, out, _ = run(capsys, "discretize", RC, "--ts", "1m", "--method", "zoh", "--format", "json")
    data = json.loads(out)
    assert status == 0
    assert data["Ad"] == [[pytest.approx(math.exp(-1))]] and data["Bd"] == [[pytest.approx(1 - math.exp(-1))]]


def test_discretize_a_transfer_function_writes_its_difference_equation(capsys):
    status, out, _ = run(capsys, "discretize", RC, "--ts", "1m", "--method", "zoh", "--input", "V1", "--output", "v(2)")
    assert status == 0
    # tau = RC = 1 ms = T: a = e^-1 = 0.3678794412, b = 1 - e^-1 = 0.6321205588 (ten digits, as every report)
    assert "v(2)[k] = 0.3678794412 v(2)[k-1] + 0.6321205588 V1[k-1]" in out


def test_discretize_with_prewarp_only_for_tustin(capsys):
    status, out, err = run(capsys, "discretize", RC, "--ts", "1m", "--method", "zoh", "--prewarp", "100")
    assert status == 1 and out == "" and "tustin" in err
