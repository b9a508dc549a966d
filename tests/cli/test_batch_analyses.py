"""netc batch runs every analysis: dc, noise and sens beside the others, --sweep and --tstop, stale results, the rate.

Regressions: a batch refused ``--analyses dc,noise,sens``; ac and tran
could not run on netlists without .ac or .tran lines; a non-linear netlist
whose model netc rejects killed its worker (a traceback, and a result that
only said the process had exited); the result of a deleted netlist stayed
in the output folder unexplained; the rate printed after ``--resume`` was
that of the whole run, reuse checks included, rounded to whole netlists per
second (``0/s``). Expected values are closed forms written beside each
assertion.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from netc.batch import Summary, run_batch
from netc.batch.options import POINTS, Options

from .running import run

BOLTZMANN, TEMPERATURE = 1.380649e-23, 300.15  # J/K; ngspice's default 27 degrees C

RC = """RC low-pass: R 1k, C 1u
V1 1 0 DC 2 AC 1
R1 1 2 1k
C1 2 0 1u
.dc V1 0 2 1
.noise v(2) V1 dec 1 10 1k
.sens v(2)
.meas dc top MAX v(2)
.end
"""
DIVIDER = "divider: R1 1k, R2 3k, no analysis card\nV1 1 0 DC 2 AC 1\nR1 1 2 1k\nR2 2 0 3k\n.end\n"
REJECTED = "a diode model netc does not compute\nV1 1 0 DC 5\nR1 1 2 1k\nD1 2 0 dm\n.model dm D(IS=1e-14 LEVEL=3)\n"
EVERY = "compile,tf,op,dc,noise,sens"


def lab(root: Path, decks: dict[str, str]) -> Path:
    root.mkdir(parents=True, exist_ok=True)
    for name, text in decks.items():
        (root / name).write_text(text)
    return root


def result(out: Path, name: str) -> dict:
    return json.loads((out / f"{name}.json").read_text())


def test_dc_noise_and_sens_run_with_the_netlists_cards(tmp_path, capsys):
    folder = lab(tmp_path / "lab", {"rc.cir": RC})
    status, printed, _ = run(capsys, "batch", folder, "--out", tmp_path / "out", "--analyses", EVERY, "--jobs", "1")
    assert status == 0 and "1 netlists: 1 ok" in printed
    document = result(tmp_path / "out", "rc.cir")
    assert document["status"] == "ok" and all("error" not in document[name] for name in EVERY.split(","))
    dc = document["dc"]
    assert dc["sweep"] == {"name": "V1", "values": [0.0, 1.0, 2.0]}
    assert dc["outputs"]["v(2)"] == pytest.approx([0.0, 1.0, 2.0], abs=1e-12)  # no DC current in C1
    assert dc["measurements"] == {"top": pytest.approx(2.0, abs=1e-12)}
    noise = document["noise"]
    assert noise["freq"] == pytest.approx([10.0, 100.0, 1000.0])
    for f, density in zip(noise["freq"], noise["onoise"]):  # 4kTR through |1/(1 + j w R C)|
        w = 2 * math.pi * f * 1e3 * 1e-6
        assert density == pytest.approx(math.sqrt(4 * BOLTZMANN * TEMPERATURE * 1e3 / (1 + w * w)), rel=1e-9)
    assert document["sens"]["sensitivities"] == pytest.approx({"R1": 0.0, "C1": 0.0, "V1": 1.0}, abs=1e-12)


@pytest.mark.parametrize("command", ["dc", "noise", "sens"])
def test_each_result_is_the_single_commands_json(tmp_path, capsys, command):
    folder = lab(tmp_path / "lab", {"rc.cir": RC})
    run_batch([str(folder)], str(tmp_path / "out"), analyses=(command,), jobs=1)
    status, printed, _ = run(capsys, command, folder / "rc.cir", "--format", "json")
    assert status == 0 and result(tmp_path / "out", "rc.cir")[command] == json.loads(printed)


def test_a_netlist_without_the_card_fails_that_analysis_only(tmp_path):
    folder = lab(tmp_path / "lab", {"divider.cir": DIVIDER})
    summary = run_batch([str(folder)], str(tmp_path / "out"), analyses=("op", "dc", "noise", "sens"), jobs=1)
    (row,) = summary.rows
    assert row["status"] == "ok" and row["failed"] == ["dc", "noise", "sens"]
    document = result(tmp_path / "out", "divider.cir")
    assert document["op"]["v(2)"] == pytest.approx(1.5, rel=1e-12)  # 2 V * 3k / (1k + 3k)
    assert document["dc"]["error"][0]["message"] == "the netlist has no .dc line"


def test_sweep_runs_ac_and_noise_on_that_sweep_and_tstop_runs_tran(tmp_path, capsys):
    folder = lab(tmp_path / "lab", {"rc.cir": RC, "divider.cir": DIVIDER})
    out = tmp_path / "out"
    status, _, _ = run(capsys, "batch", folder, "--out", out, "--analyses", "ac,tran,noise", "--jobs", "1",
                       "--sweep", "dec 1 1 100", "--tstop", "2m")  # fmt: skip
    assert status == 0
    rc, divider = result(out, "rc.cir"), result(out, "divider.cir")
    assert rc["options"] == {"sweep": ["dec", 1, 1.0, 100.0], "tstep": None, "tstop": 2e-3}
    for document, h in [(rc, lambda w: 1 / (1 + 1j * w * 1e-3)), (divider, lambda w: 0.75 + 0j)]:
        assert document["ac"]["freq"] == pytest.approx([1.0, 10.0, 100.0], rel=1e-12)
        response = document["ac"]["outputs"]["v(2)"]
        for f, re, im in zip(document["ac"]["freq"], response["re"], response["im"]):
            assert complex(re, im) == pytest.approx(h(2 * math.pi * f), rel=1e-9)
        time = document["tran"]["time"]  # no .tran line: the step is tstop / POINTS
        assert len(time) == POINTS + 1 and time[-1] == pytest.approx(2e-3, rel=1e-12)
        assert time[1] == pytest.approx(2e-3 / POINTS, rel=1e-9)
    assert rc["noise"]["freq"] == pytest.approx([1.0, 10.0, 100.0], rel=1e-12)  # the .noise card's own: 10 to 1k
    assert set(divider["noise"]) == {"error"}  # no .noise card: no output or input source to refer to


def test_tstep_and_tstop_stand_in_for_the_tran_line():
    import netc
    from netc.netlist.circuit import Transient

    circuit = netc.parse(RC.replace(".end", ".tran 1u 5m 0 2u uic\n.end"))
    edited = Options(tstop=1e-3).apply(circuit).analysis(Transient)
    assert (edited.tstep, edited.tstop, edited.tmax, edited.uic) == (1e-6, 1e-3, 2e-6, True)  # the rest: the card's
    assert Options(tstep=1e-4).apply(circuit).analysis(Transient).tstep == 1e-4
    assert Options().apply(circuit) is circuit


def test_a_rejected_model_fails_each_analysis_with_its_position_not_the_worker(tmp_path, capsys):
    folder = lab(tmp_path / "lab", {"diode.cir": REJECTED, "divider.cir": DIVIDER})
    status, _, errors = run(
        capsys, "batch", folder, "--out", tmp_path / "out", "--analyses", "compile,op", "--jobs", "1"
    )
    assert status == 1 and "Traceback" not in errors
    document = result(tmp_path / "out", "diode.cir")
    assert document["status"] == "error" and document["files"] is not None  # not a dead worker's result
    for name in ("compile", "op"):
        (diagnostic,) = document[name]["error"]
        assert diagnostic["line"] == 5 and "LEVEL=3" in diagnostic["message"]
    assert result(tmp_path / "out", "divider.cir")["status"] == "ok"


def test_the_results_of_deleted_netlists_are_stale_and_in_no_count(tmp_path, capsys):
    folder = lab(tmp_path / "lab", {"rc.cir": RC, "divider.cir": DIVIDER, "other.cir": DIVIDER})
    out = tmp_path / "out"
    run_batch([str(folder)], str(out), jobs=1)
    (folder / "divider.cir").unlink()
    (folder / "other.cir").rename(tmp_path / "other.cir")  # moved: its old result is stale
    run_batch([str(tmp_path / "other.cir")], str(out / "elsewhere"), jobs=1)  # a netlist this run does not name
    status, printed, errors = run(capsys, "batch", folder, "--out", out, "--resume", "--jobs", "1")
    assert status == 0 and "1 netlists: 1 ok, 0 error, 1 reused" in printed
    summary = json.loads((out / "summary.json").read_text())
    stale = {entry["netlist"].rpartition("/")[2] for entry in summary["stale"]}
    assert stale == {"divider.cir", "other.cir"} and (summary["total"], summary["reused"]) == (1, 1)
    assert (out / "divider.cir.json").exists()  # left in place
    assert "2 stale results of deleted netlists" in errors
    assert [entry["netlist"] for entry in summary["stale"] if "elsewhere" in entry["output"]] == []


def test_resume_redoes_a_result_made_with_other_options(tmp_path):
    folder = lab(tmp_path / "lab", {"divider.cir": DIVIDER})
    out = tmp_path / "out"
    options = Options(sweep=("dec", 1, 1.0, 10.0))
    run_batch([str(folder)], str(out), analyses=("ac",), options=options, jobs=1)
    assert run_batch([str(folder)], str(out), analyses=("ac",), options=options, jobs=1, resume=True).reused == 1
    again = run_batch([str(folder)], str(out), analyses=("ac",), options=Options(), jobs=1, resume=True)
    assert again.reused == 0 and set(result(out, "divider.cir")["ac"]) == {"error"}  # no .ac line, no --sweep


def test_the_rate_is_that_of_the_netlists_analysed_over_the_time_analysing_them():
    rows = [{"status": "ok"}] * 10
    summary = Summary(rows, reused=8, seconds=10.0, analysing=4.0)
    assert (summary.analysed, summary.rate) == (2, 0.5)  # 2 analysed in 4 s; the reuse checks are not counted
    assert Summary(rows, reused=10, seconds=3.0, analysing=0.0).rate is None  # nothing analysed: no rate


def test_the_printed_rate_keeps_its_digits(tmp_path, capsys):
    import re

    folder = lab(tmp_path / "lab", {"divider.cir": DIVIDER})
    status, printed, _ = run(capsys, "batch", folder, "--out", tmp_path / "out", "--jobs", "1")
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    (rate,) = re.findall(r", ([0-9.e+-]+)/s;", printed)
    assert status == 0 and float(rate) == pytest.approx(summary["rate"], rel=5e-3) and float(rate) > 0
    status, printed, _ = run(capsys, "batch", folder, "--out", tmp_path / "out", "--jobs", "1", "--resume")
    assert status == 0 and "/s;" not in printed  # everything reused: nothing was analysed, so there is no rate
