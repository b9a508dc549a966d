"""netc twoport, netc thevenin, tran --step --metrics and ac --metrics: JSON shapes, values, misuse."""

import json
from pathlib import Path

import numpy as np
import pytest

from tests.cli.running import run

SAMPLES = Path(__file__).resolve().parents[2] / "samples"
LADDER = SAMPLES / "s0_ex6_3c_rc_cr_ladder.cir"  # V1 - R1 1k - node 2 (C1 1u) - C2 1u - node 3 (R2 1k)
RLC = SAMPLES / "course_second_order_step_rlc.cir"  # wn = 1000 rad/s, zeta = 0.5, output v(3)
TEE = "tee\nV1 1 0 AC 1\nR1 1 3 10\nR2 3 2 20\nR3 3 0 30\n"


def test_twoport_json_is_a_matrix_of_functions_and_the_port_source_is_removed(capsys, monkeypatch):
    status, out, _ = run(capsys, "twoport", "-", "--port1", "1", "0", "--port2", "2", "0", "--format", "json",
                         stdin=TEE, monkeypatch=monkeypatch)  # fmt: skip
    data = json.loads(out)
    assert status == 0 and data["params"] == "z" and data["removed"] == ["V1"]
    # z of the T network: [[R1 + R3, R3], [R3, R2 + R3]] (V1 across port 1 is its excitation, not a short)
    gains = [[entry["gain"] for entry in row] for row in data["matrix"]]
    np.testing.assert_allclose(gains, [[40.0, 30.0], [30.0, 50.0]], rtol=1e-12)
    assert data["matrix"][1][0]["name"] == "z21" and data["matrix"][1][0]["from"] == "I1"
    assert data["reciprocal"] is True and data["passive"] is True


def test_twoport_text_names_each_entry_and_the_verdicts(capsys):
    status, out, _ = run(capsys, "twoport", LADDER, "--port1", "1", "0", "--port2", "3", "0", "--params", "abcd")
    assert status == 0
    assert "abcd parameters: [V1, I1] = T [V2, -I2]" in out and "removed, as the ports' own sources: V1" in out
    # D = I1/(-I2) with port 2 shorted: R2 is shorted, C1 and C2 split I1 equally
    assert "D(s) = I1/-I2\n  = (2) / (1)" in out
    assert "reciprocal: yes (AD - BC = 1 holds)" in out and "passive: yes (elements:" in out


def test_twoport_that_does_not_exist_says_why_and_bad_z0_is_misuse(capsys, monkeypatch):
    ideal = "ideal 2:1\nVs 1 3 0\nE1 3 0 2 0 2\nF1 0 2 Vs 2\nRL 2 0 8\n"
    status, out, err = run(capsys, "twoport", "-", "--port1", "1", "0", "--port2", "2", "0", "--params", "y",
                           stdin=ideal, monkeypatch=monkeypatch)  # fmt: skip
    assert status == 1 and out == "" and "the y parameters of this two-port do not exist" in err
    with pytest.raises(SystemExit) as caught:
        run(capsys, "twoport", LADDER, "--port1", "1", "0", "--port2", "3", "0", "--params", "s", "--z0", "-5")
    assert caught.value.code == 2


def test_thevenin_json_of_a_divider(capsys, monkeypatch):
    divider = "divider\nV1 1 0 DC 10 AC 1\nR1 1 2 1k\nR2 2 0 4k\n"
    status, out, _ = run(capsys, "thevenin", "-", "2", "--format", "json", stdin=divider, monkeypatch=monkeypatch)
    data = json.loads(out)
    assert status == 0
    assert data["voc"] == pytest.approx(8.0, rel=1e-12)  # 10 V * 4k / 5k
    assert data["zth"]["gain"] == pytest.approx(800.0, rel=1e-12)  # 1k || 4k
    assert data["isc"] == pytest.approx(0.01, rel=1e-12)  # 10 V through R1 into the short
    assert data["voc_s"]["gain"] == pytest.approx(0.8, rel=1e-12)  # per the AC phasor of V1


def test_thevenin_text_says_what_is_missing(capsys, monkeypatch):
    held = "held\nV1 1 0 5\nR1 1 2 1k\nR2 2 0 1k\n"
    status, out, _ = run(capsys, "thevenin", "-", "1", stdin=held, monkeypatch=monkeypatch)
    assert status == 0 and "Voc = 5 V (DC, the port open)" in out and "Isc: none" in out
    assert "note: Zth = 0: a voltage source (or a short) holds the voltage between 1 and 0" in out


def test_tran_step_metrics_of_one_output_are_flat_in_json(capsys):
    status, out, _ = run(capsys, "tran", RLC, "--step", "V1", "--metrics", "--format", "json")
    data = json.loads(out)
    assert status == 0 and {"time", "outputs", "metrics"} <= set(data)
    m = data["metrics"]
    zeta, wn = 0.5, 1000.0
    assert m["overshoot"] == pytest.approx(np.exp(-np.pi * zeta / np.sqrt(1 - zeta**2)), rel=1e-9)
    assert m["peak_time"] == pytest.approx(np.pi / (wn * np.sqrt(1 - zeta**2)), rel=1e-9)
    assert m["final_value"] == pytest.approx(1.0, rel=1e-12)
    assert {"rise_time", "overshoot", "peak_time", "settling_time", "final_value"} <= set(m)


def test_tran_step_metrics_of_several_outputs_are_keyed_by_signal(capsys):
    status, out, _ = run(capsys, "tran", RLC, "--step", "V1", "--metrics", "--output", "v(3)", "--output", "i(L1)",
                         "--format", "json")  # fmt: skip
    metrics = json.loads(out)["metrics"]
    assert status == 0 and set(metrics) == {"v(3)", "i(L1)"}
    assert metrics["i(L1)"]["final_value"] == pytest.approx(0.0, abs=1e-15) and metrics["i(L1)"]["rise_time"] is None


def test_tran_metrics_text_and_misuse(capsys):
    status, out, _ = run(capsys, "tran", RLC, "--step", "V1", "--metrics", "--tstep", "1m", "--tstop", "2m")
    assert status == 0 and "step metrics of v(3) (unit step of V1, from rest)" in out
    assert "overshoot = 16.30335348 %" in out and "peak time = 3.627598728 ms" in out
    with pytest.raises(SystemExit) as caught:
        run(capsys, "tran", RLC, "--metrics")
    assert caught.value.code == 2


def test_ac_metrics_of_a_band_pass_and_a_loop(capsys):
    status, out, _ = run(capsys, "ac", SAMPLES / "opamp_mfb_bandpass.cir", "--metrics", "--format", "json")
    m = json.loads(out)["metrics"]
    assert status == 0 and m["band"] == "band-pass"
    assert m["bandwidth_hz"] == pytest.approx(m["high_edge_hz"] - m["low_edge_hz"], rel=1e-12)
    assert m["q"] == pytest.approx(m["natural_hz"] / m["bandwidth_hz"], rel=1e-9)  # second order: Q = fn / B
    loop = "loop\nV1 1 0 AC 2\nE1 2 0 1 0 1\nR1 2 3 1k\nC1 3 0 1u\nE2 4 0 3 0 1\nR2 4 5 1k\nC2 5 0 1u\n.print ac v(5)\n"
    status, out, _ = run(capsys, "ac", "-", "--sweep", "dec 1 1 10", "--metrics", "--loop", "--format", "json",
                         stdin=loop, monkeypatch=pytest.MonkeyPatch())  # fmt: skip
    m = json.loads(out)["metrics"]
    # L = 2 / (tau s + 1)^2, tau = 1 ms: |L| = 1 where (w tau)^2 = 1, phase -2 atan(1) = -90 deg: PM = 90
    assert m["gain_crossover_hz"] == pytest.approx(1 / (2 * np.pi * 1e-3), rel=1e-9)
    assert m["phase_margin_deg"] == pytest.approx(90.0, rel=1e-9) and m["gain_margin_db"] is None


def test_ac_loop_needs_metrics(capsys):
    with pytest.raises(SystemExit) as caught:
        run(capsys, "ac", LADDER, "--loop")
    assert caught.value.code == 2
