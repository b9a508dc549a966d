"""``netc tran --linearized`` and ``--phase X,Y --ic STATE...``: the outputs, the phase plane and their errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import netc
from tests.cli.running import run

SAMPLES = Path(__file__).resolve().parents[2] / "samples" / "nonlinear"
PENDULUM = SAMPLES / "pendulum_friction_swing.cir"


def _pendulum(t, v):
    return [v[1], -9.81 * np.sin(v[0]) - v[1]]


def test_json_carries_the_linearized_outputs_beside_the_circuits(capsys):
    status, out, err = run(capsys, "tran", PENDULUM, "--tstop", "2", "--linearized", "--format", "json")
    assert status == 0, err
    data = json.loads(out)
    assert set(data["linearized"]) == {"note", "outputs"} and "operating point" in data["linearized"]["note"]
    assert list(data["linearized"]["outputs"]) == list(data["outputs"]) == ["v(theta)", "v(omega)"]
    time, lin = np.array(data["time"]), np.array(data["linearized"]["outputs"]["v(theta)"])
    wd = np.sqrt(9.81 - 0.25)  # theta'' + theta' + 9.81 theta = 0 from (pi/3, 0)
    assert np.allclose(lin, np.pi / 3 * np.exp(-time / 2) * (np.cos(wd * time) + np.sin(wd * time) / (2 * wd)),
                       rtol=0, atol=1e-7)  # fmt: skip


def test_text_and_csv_put_each_linearized_column_after_its_signal(capsys):
    status, out, _ = run(capsys, "tran", PENDULUM, "--tstop", "0.1", "--linearized", "--output", "v(theta)")
    assert status == 0
    assert "v(theta) [V]" in out and "v(theta) linearized [V]" in out and out.rstrip().endswith("added back")
    status, out, _ = run(capsys, "tran", PENDULUM, "--tstop", "0.1", "--linearized", "--format", "csv")
    assert out.splitlines()[0] == "time,v(theta),v(theta) linearized,v(omega),v(omega) linearized"


def test_phase_trajectories_follow_dop853_from_each_ic(capsys, tmp_path):
    starts = [(1.0, 0.0), (3.0, 0.0), (0.0, 8.0)]
    ics = [a for theta, omega in starts for a in ("--ic", f"v(theta)={theta} v(omega)={omega}")]
    deck = tmp_path / "p.cir"
    deck.write_text(PENDULUM.read_text().replace(".end", ".options reltol=1e-7 abstol=1e-12 vntol=1e-12\n.end"))
    image = tmp_path / "phase.png"
    status, out, err = run(capsys, "tran", deck, "--tstop", "4", "--phase", "v(theta),v(omega)", *ics,
                           "--linearized", "--plot", image, "--format", "json")  # fmt: skip
    assert status == 0, err
    phase = json.loads(out)["phase"]
    assert (phase["x"], phase["y"]) == ("v(theta)", "v(omega)")
    assert phase["equilibrium"] == {"v(theta)": 0.0, "v(omega)": 0.0}
    assert [t["ic"] for t in phase["trajectories"]] == [{"theta": a, "omega": b} for a, b in starts]
    for (theta, omega), trajectory in zip(starts, phase["trajectories"]):
        time = np.array(trajectory["time"])
        reference = solve_ivp(_pendulum, (0, time[-1]), [theta, omega], method="DOP853", rtol=1e-10, atol=1e-12,
                              t_eval=time).y  # fmt: skip
        for k, signal in enumerate(("v(theta)", "v(omega)")):
            found = np.array(trajectory["outputs"][signal])
            assert np.max(np.abs(found - reference[k])) <= 2e-3 * np.max(np.abs(reference[k])), (theta, signal)
        assert set(trajectory["linearized"]) == {"v(theta)", "v(omega)"}
    assert image.stat().st_size > 0 and "wrote" in err


def test_phase_text_names_the_equilibrium_and_each_start(capsys):
    status, out, _ = run(capsys, "tran", PENDULUM, "--tstop", "0.05", "--phase", "v(theta),v(omega)",
                         "--ic", "v(theta)=0.5 v(omega)=0", "--ic", "v(theta)=-1,v(omega)=2")  # fmt: skip
    assert status == 0
    assert out.startswith("equilibrium (the DC operating point): v(theta) = 0, v(omega) = 0")
    assert "from v(theta)=0.5 v(omega)=0" in out and "from v(theta)=-1 v(omega)=2" in out


def test_phase_without_ic_uses_the_decks_start(capsys):
    status, out, _ = run(capsys, "tran", PENDULUM, "--tstop", "0.05", "--phase", "v(theta),v(omega)", "--format",
                         "json")  # fmt: skip
    (trajectory,) = json.loads(out)["phase"]["trajectories"]
    assert trajectory["ic"] == {"theta": pytest.approx(np.pi / 3), "omega": 0.0}
    assert trajectory["outputs"]["v(theta)"][0] == pytest.approx(np.pi / 3)


def test_phase_plot_draws_each_trajectory_and_the_equilibrium(tmp_path):
    from netc.plots import phase_plot

    trajectories = [{"ic": {"x": 1.0}, "outputs": {"v(x)": [1.0, 0.5], "v(y)": [0.0, 0.2]},
                     "linearized": {"v(x)": [1.0, 40.0], "v(y)": [0.0, -40.0]}}]  # fmt: skip
    phase = {"x": "v(x)", "y": "v(y)", "equilibrium": {"v(x)": 0.0, "v(y)": 0.0}, "trajectories": trajectories}
    (ax,) = phase_plot(phase, tmp_path / "p.svg").axes
    labels = [line.get_label() for line in ax.get_lines()]
    assert "v(x)=1" in labels and "v(x)=1 linearized" in labels and "equilibrium" in labels
    assert ax.get_xlim()[1] < 2 and ax.get_ylim()[0] > -1  # the runaway linearization leaves the frame


def test_time_plot_draws_the_linearized_dashed(tmp_path):
    from netc.plots import time_plot

    (ax,) = time_plot([0, 1], {"v(1)": [0, 1]}, tmp_path / "t.png", linearized={"v(1)": [0, 2]}).axes
    lines = {line.get_label(): line for line in ax.get_lines()}
    assert lines["v(1) linearized"].get_linestyle() == "--"
    assert lines["v(1) linearized"].get_color() == lines["v(1)"].get_color()


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--phase", "v(theta)"], "give two signals separated by a comma"),
        (["--phase", "v(theta),v(omega)", "--ic", "theta=1"], "give node voltages as v(NODE)=VALUE"),
        (["--phase", "v(theta),v(omega)", "--ic", "v(thet)=1"], "the circuit has no node 'thet'"),
        (["--ic", "v(theta)=1", "--ic", "v(theta)=2"], "give --phase X,Y too"),
        (["--linearized", "--step", "V1"], "cannot go with --step"),
        (["--phase", "v(theta),v(omega)", "--format", "csv"], "not csv"),
    ],
)
def test_misuse_is_named(capsys, argv, message):
    with pytest.raises(SystemExit) as stop:
        run(capsys, "tran", PENDULUM, "--tstop", "0.05", *argv)
    captured = capsys.readouterr()
    assert stop.value.code == 2 and captured.out == "" and message in captured.err


def test_a_single_ic_replaces_the_decks(capsys):
    status, out, _ = run(capsys, "tran", PENDULUM, "--tstop", "0.02", "--ic", "v(theta)=0.25 v(omega)=0",
                         "--format", "json")  # fmt: skip
    assert status == 0 and json.loads(out)["outputs"]["v(theta)"][0] == 0.25
    direct = netc.transient(netc.load(PENDULUM), tstop=0.02)[1]["v(theta)"]
    assert direct[0] == pytest.approx(np.pi / 3)
