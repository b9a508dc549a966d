"""netc batch: one atomically written result per netlist, fault isolation, resume by content, summary, Dask.

Worker deaths are real: a ``sitecustomize`` module put on the workers'
PYTHONPATH makes the ``compile`` analysis SIGKILL its own process on any
circuit whose title holds `DIE`; every other netlist must come out as if
nothing had happened.
"""

import csv
import hashlib
import io
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from netc.batch import Progress, run_batch
from netc.cli import main


def close_to(value: float):
    """``value`` to the last bits: 1/(R C) from R = 1k, C = 1u in doubles (1e-6 is inexact) may round either way."""
    return pytest.approx(value, rel=4 * sys.float_info.epsilon)


SAMPLES = Path(__file__).resolve().parents[2] / "samples"
DIE = "KILL-THIS-WORKER"
SITECUSTOMIZE = f"""\
import os, signal
import netc.results

_compile = netc.results.ANALYSES["compile"]


def _dying(held):
    if {DIE!r} in held.circuit.title:
        os.kill(os.getpid(), signal.SIGKILL)
    return _compile(held)


netc.results.ANALYSES["compile"] = _dying
"""
DYING = f"{DIE}\nV1 1 0 AC 1\nR1 1 2 1k\nC1 2 0 1u\n"
BROKEN = "broken: a resistor without a value\nV1 1 0 AC 1\nR1 1 2\n"
INCLUDED = "R1 1 2 1k\nC1 2 0 1u\n"


def make_tree(root: Path) -> dict[str, str]:
    """A small course folder; returns each netlist's expected status by path relative to ``root``."""
    expected = {}
    for relative, sample in [
        ("lab1/rc.cir", "course_first_order_step_rc.cir"),
        ("lab1/rlc.cir", "course_series_rlc_ic_vc.cir"),
        ("lab2/a.cir", "course_parallel_rlc.cir"),
        ("lab2/a.sp", "opamp_inverting.cir"),
        ("lab2/deep/summer.net", "opamp_summer.cir"),
    ]:
        (root / relative).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(SAMPLES / sample, root / relative)
        expected[relative] = "ok"
    (root / "lab3").mkdir()
    (root / "lab3/parts.inc").write_text(INCLUDED)
    (root / "lab3/main.cir").write_text("rc through an include\nV1 1 0 DC 0 AC 1\n.include parts.inc\n.print ac v(2)\n")
    (root / "lab3/broken.cir").write_text(BROKEN)
    (root / "notes.txt").write_text("not a netlist\n")
    expected.update({"lab3/main.cir": "ok", "lab3/broken.cir": "error"})
    return expected


def results(out: Path) -> dict[str, dict]:
    """Every result document under ``out`` by netlist path (relative, extension kept)."""
    found = {}
    for path in out.rglob("*.json"):
        if path.name != "summary.json":
            found[str(path.relative_to(out))[: -len(".json")]] = json.loads(path.read_text())
    return found


def _digits(value):
    """Floats to 12 significant digits: workers with more BLAS threads round differently in the last bits."""
    if isinstance(value, float):
        return float(f"{value:.12g}")
    if isinstance(value, dict):
        return {k: _digits(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_digits(v) for v in value]
    return value


def analyses_of(document: dict) -> dict:
    """What must not depend on how, when or from which folder the netlist ran: status, diagnostics, analyses."""
    where = [(d["severity"], d["line"], d["column"], d["message"]) for d in document["diagnostics"]]
    return _digits({"diagnostics": where, **{key: document.get(key) for key in ("status", "compile", "tf")}})


def netc_batch(*arguments: str, env: dict | None = None, **options) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "netc", "batch", *arguments], capture_output=True, text=True,
                          env={**os.environ, **(env or {})}, timeout=120, **options)  # fmt: skip


@pytest.fixture(scope="module")
def tree(tmp_path_factory) -> tuple[Path, dict[str, str]]:
    root = tmp_path_factory.mktemp("course")
    return root, make_tree(root)


@pytest.fixture(scope="module")
def reference(tree, tmp_path_factory) -> dict[str, dict]:
    """The results of an undisturbed local run with two workers."""
    root, _ = tree
    out = tmp_path_factory.mktemp("reference")
    run_batch([str(root)], str(out), jobs=2)
    return {name: analyses_of(document) for name, document in results(out).items()}


@pytest.fixture
def dying_workers(tmp_path) -> dict[str, str]:
    """Environment variables under which a worker dies on a netlist titled `DIE`."""
    folder = tmp_path / "site"
    folder.mkdir()
    (folder / "sitecustomize.py").write_text(SITECUSTOMIZE)
    return {"PYTHONPATH": os.pathsep.join(filter(None, [str(folder), os.environ.get("PYTHONPATH")]))}


def test_every_netlist_gets_its_result_file_with_its_own_extension_kept(tree, tmp_path, reference):
    root, expected = tree
    summary = run_batch([str(root)], str(tmp_path / "out"), jobs=2)
    found = results(tmp_path / "out")
    assert set(found) == set(expected)  # lab2/a.cir and lab2/a.sp do not collide; notes.txt is no netlist
    assert {name: document["status"] for name, document in found.items()} == expected
    assert (summary.ok, summary.error) == (6, 1)
    rc = found["lab1/rc.cir"]
    assert rc["netlist"] == os.path.join(str(root), "lab1", "rc.cir")
    assert rc["compile"]["A"] == [[close_to(-1000.0)]] and rc["compile"]["states"] == [
        "v_C1"
    ]  # 1/(R C) with R = 1k, C = 1u
    assert rc["tf"]["transfer_functions"][0]["poles"] == [[close_to(-1000.0), 0.0]]
    broken = found["lab3/broken.cir"]
    assert "compile" not in broken and broken["diagnostics"][0]["severity"] == "error"
    assert broken["diagnostics"][0]["line"] == 3  # the card without a value, positioned


def test_a_worker_killed_under_a_netlist_fails_that_netlist_only(tree, tmp_path, reference, dying_workers):
    work = tmp_path / "course"
    shutil.copytree(tree[0], work)
    (work / "lab2/deep/die.cir").write_text(DYING)
    done = netc_batch(str(work), "--out", str(tmp_path / "out"), "--jobs", "2", env=dying_workers)
    found = results(tmp_path / "out")
    died = found.pop("lab2/deep/die.cir")
    assert done.returncode == 1 and "Traceback" not in done.stderr
    assert died["status"] == "error" and "was killed by SIGKILL" in died["diagnostics"][0]["message"]
    assert {name: analyses_of(document) for name, document in found.items()} == reference


def test_a_killed_run_leaves_only_whole_results_and_resume_redoes_the_rest(tmp_path, reference):
    root = tmp_path / "many"
    for k in range(150):
        (root / f"lab{k % 5}").mkdir(parents=True, exist_ok=True)
        shutil.copyfile(SAMPLES / "course_series_rlc_ic_vc.cir", root / f"lab{k % 5}" / f"{k:03d}.cir")
    out = tmp_path / "out"
    child = subprocess.Popen([sys.executable, "-m", "netc", "batch", str(root), "--out", str(out), "--jobs", "2"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)  # fmt: skip
    try:
        deadline = time.monotonic() + 60
        while len(list(out.rglob("*.cir.json"))) < 10 and child.poll() is None and time.monotonic() < deadline:
            time.sleep(0.01)
    finally:
        os.killpg(child.pid, signal.SIGKILL)  # the parent, its workers and their fork server, as a power cut would
        child.wait()
    assert child.returncode == -signal.SIGKILL
    written = results(out)  # each one parses: never a truncated file
    assert 10 <= len(written) < 150 and not (out / "summary.json").exists()
    expected = reference["lab1/rlc.cir"]
    assert all(analyses_of(document) == expected for document in written.values())
    done = netc_batch(str(root), "--out", str(out), "--jobs", "2", "--resume")
    summary = json.loads((out / "summary.json").read_text())
    assert done.returncode == 0 and summary["reused"] == len(written) and summary["ok"] == 150
    assert not [p for p in out.rglob("*") if p.name.endswith(".tmp")]
    assert all(analyses_of(document) == expected for document in results(out).values())


def test_resume_redoes_what_is_missing_or_changed_including_an_included_file(tree, tmp_path):
    root, expected = tree
    work = tmp_path / "course"
    shutil.copytree(root, work)
    out = tmp_path / "out"
    run_batch([str(work)], str(out), jobs=2)
    before = results(out)
    (work / "lab3/parts.inc").write_text(INCLUDED.replace("1k", "2k"))  # main.cir's included part
    (work / "lab1/rlc.cir").write_text((work / "lab1/rlc.cir").read_text().replace("R1 1 2 3", "R1 1 2 4"))
    (out / "lab2/a.sp.json").unlink()
    summary = run_batch([str(work)], str(out), jobs=2, resume=True)
    after = results(out)
    assert summary.reused == len(expected) - 3
    assert after["lab3/main.cir"]["compile"]["A"] == [[close_to(-500.0)]]  # 1/(R C) with R now 2k
    assert after["lab1/rlc.cir"]["compile"]["A"] == [[0.0, 2.0], [-1.0, -4.0]]  # -R/L with R now 4
    assert after["lab2/a.sp"] == before["lab2/a.sp"] | {"seconds": after["lab2/a.sp"]["seconds"]}
    for name in set(expected) - {"lab3/main.cir", "lab1/rlc.cir", "lab2/a.sp"}:
        assert after[name] == before[name]  # untouched, seconds and all
    assert run_batch([str(work)], str(out), jobs=2, resume=True).reused == len(expected)


def test_summary_json_and_csv_agree_with_the_result_files(tree, tmp_path):
    root, expected = tree
    out = tmp_path / "out"
    run_batch([str(root)], str(out), jobs=2)
    summary = json.loads((out / "summary.json").read_text())
    assert (summary["ok"], summary["error"], summary["total"], summary["reused"]) == (6, 1, 7, 0)
    rows = summary["netlists"]
    assert [os.path.relpath(row["output"], out)[: -len(".json")] for row in rows] == sorted(expected)
    for row in rows:
        document = json.loads(Path(row["output"]).read_text())
        assert (row["netlist"], row["status"]) == (document["netlist"], document["status"])
        assert (row["error"] is None) == (document["status"] == "ok")
    with open(out / "summary.csv", newline="") as stream:
        table = list(csv.DictReader(stream))
    assert [{k: r[k] for k in ("netlist", "status", "output")} for r in table] == [
        {k: row[k] for k in ("netlist", "status", "output")} for row in rows
    ]
    assert [r["error"] for r in table] == [row["error"] or "" for row in rows]


def test_exit_status_is_0_when_all_succeed_1_when_any_fails_2_on_misuse(tree, tmp_path, capsys):
    root, _ = tree
    assert main(["batch", str(root / "lab1"), "--out", str(tmp_path / "a"), "--jobs", "2"]) == 0
    assert "2 netlists: 2 ok, 0 error" in capsys.readouterr().out
    assert main(["batch", str(root), "--out", str(tmp_path / "b"), "--jobs", "2"]) == 1
    assert "7 netlists: 6 ok, 1 error" in capsys.readouterr().out
    for misuse in (["--jobs", "0"], ["--analyses", "compile,bode"], ["--jobs", "2", "--scheduler", "tcp://x:1"], []):
        with pytest.raises(SystemExit) as exited:
            main(["batch", str(root if misuse else tmp_path / "nowhere"), "--out", str(tmp_path / "c"), *misuse])
        assert exited.value.code == 2
    assert "no such file or folder" in capsys.readouterr().err


def test_two_netlists_that_would_share_a_result_file_are_refused(tmp_path, capsys):
    for folder in ("x", "y"):
        (tmp_path / folder).mkdir()
        shutil.copyfile(SAMPLES / "course_first_order_step_rc.cir", tmp_path / folder / "rc.cir")
    files = [str(tmp_path / "x/rc.cir"), str(tmp_path / "y/rc.cir")]
    with pytest.raises(SystemExit) as exited:
        main(["batch", *files, "--out", str(tmp_path / "out")])
    assert exited.value.code == 2 and "would both write" in capsys.readouterr().err


class _Stream(io.StringIO):
    def __init__(self, tty: bool):
        super().__init__()
        self._tty = tty

    def isatty(self) -> bool:
        return self._tty


def test_the_progress_bar_is_drawn_on_a_terminal_only(tree, tmp_path):
    root, _ = tree
    terminal, pipe = _Stream(tty=True), _Stream(tty=False)
    run_batch([str(root)], str(tmp_path / "a"), jobs=2, progress=terminal)
    run_batch([str(root)], str(tmp_path / "b"), jobs=2, progress=pipe)
    assert "\r[" in terminal.getvalue() and "7/7" in terminal.getvalue() and "/s ETA" in terminal.getvalue()
    assert terminal.getvalue().endswith("\n") and pipe.getvalue() == ""
    done = netc_batch(str(root), "--out", str(tmp_path / "c"), "--jobs", "2")  # standard error is a pipe
    assert done.returncode == 1 and done.stderr == ""


def test_progress_shows_count_rate_and_eta():
    clock = iter([0.0, 1.0, 1.0, 2.0, 2.0]).__next__  # the start, then a look and a draw per advance
    stream = _Stream(tty=True)
    bar = Progress(stream, 4, interval=0.5, clock=clock)
    bar.advance()  # at 1 s: 1 of 4 at 1/s, 3 s to go
    bar.advance()  # at 2 s
    assert stream.getvalue().split("\r")[1:] == [f"[{'#' * 6}{'.' * 18}] 1/4    1.0/s ETA    3s",
                                                f"[{'#' * 12}{'.' * 12}] 2/4    1.0/s ETA    2s"]  # fmt: skip


def test_dask_local_cluster_gives_the_same_results_and_isolates_a_dying_worker(tree, tmp_path, reference,
                                                                                dying_workers, monkeypatch):  # fmt: skip
    distributed = pytest.importorskip("distributed")
    import dask

    root, _ = tree
    work = tmp_path / "course"
    shutil.copytree(root, work)
    (work / "lab2/deep/die.cir").write_text(DYING)
    for name, value in dying_workers.items():
        monkeypatch.setenv(name, value)  # the worker processes start with it
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        with distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster:
            summary = run_batch([str(work)], str(tmp_path / "out"), scheduler=cluster.scheduler_address)
    found = results(tmp_path / "out")
    died = found.pop("lab2/deep/die.cir")
    assert (summary.ok, summary.error) == (6, 2)
    assert died["status"] == "error" and "died on the Dask cluster" in died["diagnostics"][0]["message"]
    assert {name: analyses_of(document) for name, document in found.items()} == reference


LIBRARY = "* models, one section per corner\n.lib typ\n{typ}.endl typ\n.lib slow\nR1 1 2 10k\nC1 2 0 1u\n.endl slow\n"
RC_PARTS = "R1 1 2 1k\nC1 2 0 1u\n"  # 1/(R C) = 1000/s


def _library_tree(root: Path) -> dict[str, Path]:
    """Netlists that take section typ of a library, each naming it another way; -> the file that holds typ's cards.

    The front end reads every one of them; an include scanner that decodes Latin-1,
    reads line by line or resolves a link's includes beside the link misses the last three.
    """
    (root / "shared").mkdir(parents=True)
    (root / "lab").mkdir()
    cards = {
        "plain.cir": ".lib models.lib typ",
        "utf8.cir": '.lib "modelos_básicos.lib" typ',
        "continued.cir": ".lib\n+ models_too.lib typ",
        "linked.cir": ".lib linked.lib typ",
    }
    for name, card in cards.items():
        (root / "lab" / name).write_text(
            f"rc from a library\nV1 1 0 DC 0 AC 1\n{card}\n.print ac v(2)\n", encoding="utf-8"
        )
    (root / "lab/unrelated.cir").write_text(f"rc\nV1 1 0 DC 0 AC 1\n{RC_PARTS}")
    for name in ("models.lib", "modelos_básicos.lib", "models_too.lib"):
        (root / "lab" / name).write_text(LIBRARY.format(typ=RC_PARTS), encoding="utf-8")
    (root / "shared/linked.lib").write_text(LIBRARY.format(typ=".include typ_parts.inc\n"))  # beside the link's target
    (root / "shared/typ_parts.inc").write_text(RC_PARTS)
    (root / "lab/linked.lib").symlink_to(root / "shared/linked.lib")
    return {
        "plain.cir": root / "lab/models.lib",
        "utf8.cir": root / "lab/modelos_básicos.lib",
        "continued.cir": root / "lab/models_too.lib",
        "linked.cir": root / "shared/typ_parts.inc",
    }


def test_resume_redoes_a_netlist_whose_library_section_changed_however_the_library_is_named(tmp_path):
    # regression: batch fingerprinted with an include scanner of its own, which missed these changes
    root, out = tmp_path / "course", tmp_path / "out"
    holders = _library_tree(root)
    run_batch([str(root)], str(out), jobs=2)
    first = {name: document["compile"]["A"] for name, document in results(out).items()}
    assert first == {
        f"lab/{name}": [[close_to(-1000.0)]] for name in [*holders, "unrelated.cir"]
    }  # 1/(R C), R = 1k, C = 1u
    for holder in holders.values():
        holder.write_text(holder.read_text(encoding="utf-8").replace("R1 1 2 1k", "R1 1 2 2k"), encoding="utf-8")
    summary = run_batch([str(root)], str(out), jobs=2, resume=True)
    after = {name: document["compile"]["A"] for name, document in results(out).items()}
    assert after == {
        **{f"lab/{name}": [[close_to(-500.0)]] for name in holders},
        "lab/unrelated.cir": [[close_to(-1000.0)]],
    }  # R = 2k
    assert summary.reused == 1


def _sha256(path: Path) -> str:
    """SHA-256 of a UTF-8 file's bytes: the digest of the text the front end reads from it."""
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_a_result_lists_the_files_the_front_end_read_for_it_also_when_it_is_an_error(tmp_path):
    lab, out = tmp_path / "lab", tmp_path / "out"
    lab.mkdir()
    (lab / "models.lib").write_text(LIBRARY.format(typ=".include parts.inc\n"))
    (lab / "parts.inc").write_text(RC_PARTS)
    (tmp_path / "outside.inc").write_text(RC_PARTS)
    netlists = {
        "main.cir": ".lib models.lib typ",
        "missing.cir": ".include nowhere.inc",
        "refused.cir": ".include ../outside.inc",  # the sandbox is lab/, the folder named
        "broken.cir": "R2 1 0",
    }
    for name, card in netlists.items():
        (lab / name).write_text(f"rc\nV1 1 0 DC 0 AC 1\n{card}\n")
    run_batch([str(lab)], str(out), jobs=2)
    found = results(out)
    real = os.path.realpath(lab)
    netlist = lambda name: {"path": os.path.join(real, name), "section": None, "sha256": _sha256(lab / name)}  # noqa: E731
    assert {name: document["files"] for name, document in found.items()} == {
        "main.cir": [netlist("main.cir"),
                     {"path": os.path.join(real, "models.lib"), "section": "typ", "sha256": _sha256(lab / "models.lib")},
                     {"path": os.path.join(real, "parts.inc"), "section": None, "sha256": _sha256(lab / "parts.inc")}],
        "missing.cir": [netlist("missing.cir"), {"path": os.path.join(real, "nowhere.inc"), "section": None, "sha256": None}],
        "refused.cir": [netlist("refused.cir"),
                        {"path": os.path.join(os.path.realpath(tmp_path), "outside.inc"), "section": None, "sha256": None}],
        "broken.cir": [netlist("broken.cir")],
    }  # fmt: skip
    assert {name: document["status"] for name, document in found.items()} == {
        "main.cir": "ok", "missing.cir": "error", "refused.cir": "error", "broken.cir": "error"}  # fmt: skip


def test_resume_keeps_a_failed_include_until_the_file_appears(tmp_path):
    lab, out = tmp_path / "lab", tmp_path / "out"
    lab.mkdir()
    (lab / "main.cir").write_text("rc\nV1 1 0 DC 0 AC 1\n.include parts.inc\n")
    (lab / "broken.cir").write_text("rc\nV1 1 0 DC 0 AC 1\n.include broken.inc\n")
    (lab / "broken.inc").write_text("R1 1 2\nC1 2 0 1u\n")  # a resistor without a value
    assert (run_batch([str(lab)], str(out), jobs=2).ok, results(out)["main.cir"]["status"]) == (0, "error")
    assert run_batch([str(lab)], str(out), jobs=2, resume=True).reused == 2  # nothing changed: both errors stand
    (lab / "parts.inc").write_text(RC_PARTS)
    (lab / "broken.inc").write_text(RC_PARTS)
    summary = run_batch([str(lab)], str(out), jobs=2, resume=True)
    assert (summary.reused, summary.ok) == (0, 2)
    rate = 1 / (1e3 * 1e-6)  # 1/(R C), R = 1k, C = 1u
    assert {name: document["compile"]["A"] for name, document in results(out).items()} == {
        "main.cir": [[close_to(-rate)]], "broken.cir": [[close_to(-rate)]]}  # fmt: skip


def test_resume_redoes_a_netlist_whose_worker_died(tmp_path, dying_workers):
    lab, out = tmp_path / "lab", tmp_path / "out"
    lab.mkdir()
    (lab / "die.cir").write_text(DYING)
    shutil.copyfile(SAMPLES / "course_first_order_step_rc.cir", lab / "rc.cir")
    netc_batch(str(lab), "--out", str(out), "--jobs", "2", env=dying_workers)
    died = results(out)["die.cir"]
    assert died["status"] == "error" and died["files"] is None  # what it read died with the worker
    summary = run_batch([str(lab)], str(out), jobs=2, resume=True)  # this time nothing kills the worker
    assert summary.reused == 1 and results(out)["die.cir"]["compile"]["A"] == [
        [close_to(-1000.0)]
    ]  # 1/(R C), R = 1k, C = 1u
