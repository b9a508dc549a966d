"""How fast and how safely `netc batch` runs a course's worth of netlists: local pool, a killed run resumed, Dask.

Prints times, rates and checks; asserts nothing. Run:

    python bench/bench_batch.py              # 1000 netlists (995 good, 5 broken), --jobs 2
    python bench/bench_batch.py --quick      # 200 netlists

Target (issue 7): >= 100 netlists/s with ``--jobs 2`` for compile + tf on a
2-core machine, whole process (start-up, worker imports, writing every
result and the summary). Three runs: a fresh batch; a second one SIGKILLed
at 1.5 s into a fresh folder, then ``--resume``; the same tree through a
local Dask cluster (``distributed.LocalCluster``, two single-threaded worker
processes). Each run is checked: every result present, parseable and of
the expected status, the summary's counts and rows consistent, exit 1
(there are broken netlists). The load average is printed beside each run,
since other processes on the machine take CPU from the workers.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

__all__ = ["BROKEN", "make_tree", "check", "netc_batch"]

#: netlists every analysis rejects: name -> text (each gives status "error")
BROKEN = {
    "syntax.cir": "broken: a resistor without a value\nV1 1 0 AC 1\nR1 1 2\nC1 2 0 1u\n",
    "unknown_card.sp": "broken: an element letter netc does not know\nV1 1 0 AC 1\nQ1 1 2 0 npn\nR1 1 2 1k\n",
    "missing_include.net": "broken: the include is not there\n.include nowhere.lib\nV1 1 0 AC 1\nR1 1 0 1k\n",
    "voltage_loop.spice": "broken: two sources in parallel\nV1 1 0 1\nV2 1 0 2\nR1 1 0 1k\n",
    "empty.CIR": "",
}
_EXTENSIONS = (".cir", ".sp", ".net", ".spice", ".CIR")


def make_tree(folder: Path, total: int, broken: int = 5) -> dict[str, str]:
    """``total`` netlists under ``folder`` in lab folders, ``broken`` of them from `BROKEN`, the rest copies of the samples.

    Returns the expected status of each, by its path relative to ``folder``.
    """
    samples = sorted((ROOT / "samples").glob("*.cir"))
    expected = {}
    for k in range(total - broken):
        sample = samples[k % len(samples)]
        path = folder / f"lab{k % 20:02d}" / f"{k:04d}_{sample.stem}{_EXTENSIONS[k % len(_EXTENSIONS)]}"
        path.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(sample, path)
        expected[str(path.relative_to(folder))] = "ok"
    for k, (name, text) in zip(range(broken), BROKEN.items()):
        path = folder / f"lab{k:02d}" / f"broken_{name}"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        expected[str(path.relative_to(folder))] = "error"
    return expected


def check(out: Path, expected: dict[str, str]) -> list[str]:
    """What is wrong with a finished batch in ``out``: missing, unreadable or mis-statused results, an inconsistent summary."""
    problems = []
    summary = json.loads((out / "summary.json").read_text())
    rows = {os.path.relpath(row["output"], out)[: -len(".json")]: row for row in summary["netlists"]}
    for relative, status in expected.items():
        path = out / f"{relative}.json"
        try:
            document = json.loads(path.read_text())
        except (OSError, ValueError) as exc:
            problems.append(f"{relative}: {exc}")
            continue
        if document["status"] != status or rows.get(relative, {}).get("status") != status:
            problems.append(f"{relative}: status {document['status']}, summary {rows.get(relative)}, expected {status}")
    counts = {s: sum(1 for v in expected.values() if v == s) for s in ("ok", "error")}
    if (summary["ok"], summary["error"], summary["total"]) != (counts["ok"], counts["error"], len(expected)):
        problems.append(f"summary counts {summary['ok']}/{summary['error']}/{summary['total']}, expected {counts}")
    if len(rows) != len(expected):
        problems.append(f"summary has {len(rows)} rows for {len(expected)} netlists")
    return problems


def netc_batch(arguments: list[str], *, kill_after: float | None = None) -> tuple[float, int, str]:
    """Run ``netc batch ARGUMENTS`` as a fresh process: wall time [s], exit status (-9 when killed), stdout."""
    start = time.perf_counter()
    child = subprocess.Popen([sys.executable, "-m", "netc", "batch", *arguments], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, cwd=ROOT)  # fmt: skip
    try:
        out, err = child.communicate(timeout=kill_after)
    except subprocess.TimeoutExpired:
        child.send_signal(signal.SIGKILL)
        out, err = child.communicate()
    seconds = time.perf_counter() - start
    if child.returncode not in (0, 1, -signal.SIGKILL):
        raise RuntimeError(f"netc batch {' '.join(arguments)} failed ({child.returncode}): {err}")
    return seconds, child.returncode, out.strip()


def _load() -> str:
    return f"load {os.getloadavg()[0]:.1f}"


def _partial(out: Path) -> tuple[int, int]:
    """Result files in ``out`` and how many of them do not parse."""
    files = [p for p in out.rglob("*.json") if p.name != "summary.json"]
    broken = 0
    for path in files:
        try:
            json.loads(path.read_text())
        except ValueError:
            broken += 1
    return len(files), broken


def local(tree: Path, expected: dict[str, str], folder: Path, jobs: int, repeat: int) -> None:
    print(f"local pool, --jobs {jobs}, compile + tf, whole process ({len(expected)} netlists)")
    for k in range(repeat):
        out = folder / f"out{k}"
        before = _load()
        seconds, status, line = netc_batch([str(tree), "--out", str(out), "--jobs", str(jobs)])
        problems = check(out, expected)
        print(f"  {seconds:6.2f} s  {len(expected) / seconds:6.1f} netlists/s  exit {status}  {before}  "
              f"{'all results correct' if not problems else problems[:3]}")  # fmt: skip
        print(f"           netc: {line}")


def killed_and_resumed(tree: Path, expected: dict[str, str], folder: Path, jobs: int) -> None:
    print("SIGKILL at 1.5 s into a fresh folder, then --resume")
    out = folder / "killed"
    seconds, status, _ = netc_batch([str(tree), "--out", str(out), "--jobs", str(jobs)], kill_after=1.5)
    written, unreadable = _partial(out)
    temporaries = len(list(out.rglob("*.tmp")))
    print(f"  killed after {seconds:.2f} s (exit {status}): {written} results written, {unreadable} unreadable, "
          f"{temporaries} temporary files left")  # fmt: skip
    before = _load()
    seconds, status, line = netc_batch([str(tree), "--out", str(out), "--jobs", str(jobs), "--resume"])
    summary = json.loads((out / "summary.json").read_text())
    problems = check(out, expected)
    print(f"  --resume: {seconds:.2f} s, exit {status}, {summary['reused']} reused, "
          f"{summary['total'] - summary['reused']} redone  {before}  {'all results correct' if not problems else problems[:3]}")  # fmt: skip
    print(f"           netc: {line}")
    print("SIGKILL at 1.5 s of a rerun over a complete folder, then --resume")
    seconds, status, _ = netc_batch([str(tree), "--out", str(out), "--jobs", str(jobs)], kill_after=1.5)
    written, unreadable = _partial(out)
    print(f"  killed after {seconds:.2f} s (exit {status}): {written} results, {unreadable} unreadable")
    seconds, status, line = netc_batch([str(tree), "--out", str(out), "--jobs", str(jobs), "--resume"])
    problems = check(out, expected)
    print(f"  --resume: {seconds:.2f} s, exit {status}  {'all results correct' if not problems else problems[:3]}")
    print(f"           netc: {line}")


def dask(tree: Path, expected: dict[str, str], folder: Path, workers: int) -> None:
    try:
        from distributed import LocalCluster
    except ModuleNotFoundError:
        print("Dask: not installed (pip install 'netc[dask]')")
        return
    print(f"Dask LocalCluster, {workers} single-threaded worker processes, --scheduler")
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        out = folder / "dask"
        for label in ("first run (workers import netc)", "second run"):
            shutil.rmtree(out, ignore_errors=True)
            before = _load()
            seconds, status, line = netc_batch([str(tree), "--out", str(out), "--scheduler", cluster.scheduler_address])
            problems = check(out, expected)
            print(f"  {label}: {seconds:6.2f} s  {len(expected) / seconds:6.1f} netlists/s  exit {status}  {before}  "
                  f"{'all results correct' if not problems else problems[:3]}")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="200 netlists instead of 1000")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--repeat", type=int, default=3, help="fresh local runs")
    args = parser.parse_args()
    total = 200 if args.quick else 1000
    with tempfile.TemporaryDirectory(prefix="netc-bench-batch-") as folder:
        tree = Path(folder) / "course"
        expected = make_tree(tree, total)
        local(tree, expected, Path(folder), args.jobs, args.repeat)
        killed_and_resumed(tree, expected, Path(folder), args.jobs)
        dask(tree, expected, Path(folder), args.jobs)


if __name__ == "__main__":
    main()
