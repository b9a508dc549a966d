"""`run_batch`: discover the netlists, keep the current results, analyse the rest, write every result and the summary."""

from __future__ import annotations

import collections
import json
import os
import time
from collections.abc import Sequence

from netc.compiler.exporters.jsontext import json_text

from .cluster import run_on_dask
from .discovery import discover
from .fingerprints import is_current
from .options import Options
from .pool import LocalPool
from .progress import Progress
from .stale import stale_results
from .summary import Summary, row, summary_csv
from .tasks import Outcome, Task
from .writing import remove_temporaries, write_atomic, write_result

__all__ = ["DEFAULT_ANALYSES", "run_batch"]

#: what `run_batch` computes unless told otherwise
DEFAULT_ANALYSES = ("compile", "tf")


def _reuse(task: Task, out: str, analyses: Sequence[str], version: str) -> dict | None:
    """The row of ``task``'s stored result when it still answers this run."""
    try:
        with open(os.path.join(out, task.output), encoding="utf-8") as stream:
            document = json.load(stream)
        return row(document, task.output) if is_current(document, task, analyses, version) else None
    except (OSError, ValueError, KeyError, TypeError):
        return None


def _cpus() -> int:
    """The CPUs this process may run on."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def run_batch(
    paths: Sequence[str],
    out: str,
    *,
    analyses: Sequence[str] = DEFAULT_ANALYSES,
    jobs: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    sandbox: bool | str | os.PathLike = True,
    options: Options | None = None,
    progress=None,
) -> Summary:
    """Analyse every netlist ``paths`` name; write ``out/<path>.json`` for each, ``summary.json`` and ``summary.csv``.

    Parameters
    ----------
    paths, sandbox : see `discover`
    out : the output folder (created when missing)
    analyses : names in ``netc.results.ANALYSES``, in the order they run
    jobs : local worker processes (default: the CPUs this process may use)
    scheduler : a Dask scheduler address (``tcp://HOST:PORT``); then the cluster's workers run the netlists
    resume : keep each stored result that is current (`netc.batch.fingerprints.is_current`: the same analyses,
        options, sandbox and netc, and every file the front end read for it unchanged)
    options : ``--sweep``/``--tstep``/``--tstop``, cards that stand in for each netlist's own
        (`netc.batch.options.Options`)
    progress : a stream for the progress bar, drawn only if it is a terminal

    Returns
    -------
    Summary
        In discovery order; the rows' ``output`` paths are joined to ``out``; the results of
        netlists deleted since they were written are listed as stale (`netc.batch.stale`).

    Raises
    ------
    BatchError
        See `discover` and `run_on_dask`.
    OSError
        When ``out`` or a result cannot be written.
    """
    from concurrent.futures import ThreadPoolExecutor

    from netc import __version__

    started = time.perf_counter()
    tasks = discover(paths, out, sandbox=sandbox, options=options)
    os.makedirs(out, exist_ok=True)
    remove_temporaries(out)
    rows: dict[int, dict] = {}
    if resume:
        for task in tasks:
            stored = _reuse(task, out, analyses, __version__)
            if stored is not None:
                rows[task.index] = stored
    reused = len(rows)
    todo = [task for task in tasks if task.index not in rows]
    bar = Progress(progress, len(todo))
    analysing = time.perf_counter()
    with ThreadPoolExecutor(
        max_workers=4, thread_name_prefix="netc-batch-write"
    ) as writer:  # fsync off the main thread
        writes: collections.deque = collections.deque()

        def deliver(outcome: Outcome) -> None:
            while writes and writes[0].done():
                writes.popleft().result()  # a result that could not be written stops the batch
            writes.append(writer.submit(write_result, os.path.join(out, outcome.row["output"]), outcome.text))
            rows[outcome.index] = outcome.row
            bar.advance()

        if todo and scheduler:
            run_on_dask(scheduler, todo, analyses, deliver)
        elif todo:
            with LocalPool(jobs or _cpus(), analyses) as pool:
                pool.run(todo, deliver)
        for write in writes:
            write.result()
    analysing = time.perf_counter() - analysing
    bar.close()
    ordered = [{**rows[task.index], "output": os.path.join(out, rows[task.index]["output"])} for task in tasks]
    stale = stale_results(out, [task.output for task in tasks])
    summary = Summary(ordered, reused, time.perf_counter() - started, analysing, stale)
    write_atomic(os.path.join(out, "summary.json"), json_text(summary.to_json(analyses)))
    write_atomic(os.path.join(out, "summary.csv"), summary_csv(ordered))
    return summary
