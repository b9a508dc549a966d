"""``netc tran`` on non-linear circuits: the table, JSON and CSV of the circuit itself, and its errors."""

from __future__ import annotations

import json

import numpy as np

from tests.cli.running import run

DECK = "k\nV1 1 0 SIN(0 5 1k)\nR1 1 2 1k\nD1 2 0 dm\nD2 0 2 dm\nQ1 3 2 0 qm\nR3 4 3 1k\nV4 4 0 5\nB1 5 0 V=v(2)\nR5 5 0 1\n"
MODELS = ".model dm D\n.model qm NPN\n"


def test_tran_runs_a_circuit_with_devices_and_behavioural_sources(tmp_path, capsys):
    path = tmp_path / "k.cir"
    path.write_text(DECK + MODELS)
    status, out, err = run(capsys, "tran", path, "--tstep", "0.25m", "--tstop", "1m", "--format", "json",
                           "--output", "v(2)", "--output", "v(5)")  # fmt: skip
    assert status == 0 and "Traceback" not in err
    data = json.loads(out)
    assert data["time"] == [0.0, 0.00025, 0.0005, 0.00075, 0.001]
    v2, v5 = np.array(data["outputs"]["v(2)"]), np.array(data["outputs"]["v(5)"])
    assert np.allclose(v2, v5, atol=1e-9)  # B1 copies v(2)
    assert 0.5 < v2[1] < 0.8 and -0.8 < v2[3] < -0.5  # the antiparallel diodes clip both peaks


def test_tran_says_where_a_time_point_does_not_converge(tmp_path, capsys):
    path = tmp_path / "s.cir"
    path.write_text(
        "s\nV1 1 0 PULSE(0 5 0 1u)\nR1 1 2 1k\nD1 2 0 dm\nC1 2 0 1n\n.options itl4=1\n.tran 1u 10u\n" + MODELS
    )
    status, out, err = run(capsys, "tran", path)
    assert status == 1 and out == "" and "Traceback" not in err
    assert "error: the transient does not converge at t = " in err
