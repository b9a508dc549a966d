"""The work on one netlist, done in a worker: load it, run each analysis, and make its result document.

The document is JSON::

    {"netlist": PATH, "status": "ok" | "error", "diagnostics": [...],
     "compile": {...}, "tf": {...} | {"error": [...]}, ...,
     "seconds": float, "analyses": [...], "options": {...}, "sandbox": DIR | null,
     "files": [{"path": str, "section": str | null, "sha256": str | null}] | null,
     "netc": VERSION}

``"options"`` are the run's ``--sweep``/``--tstep``/``--tstop``
(`netc.batch.options.Options.to_json`), which stand in for the netlist's
own cards; ``"files"`` is what the front end read, the netlist first (see
`netc.batch.fingerprints`); null when the worker died.

Status rule: ``"error"`` when the netlist cannot be read or is rejected
(``"diagnostics"`` says why), when every requested analysis failed, or
when the process running it died (`lost`); otherwise ``"ok"``, and an
analysis that failed holds ``{"error": [diagnostics]}`` under its own key
(listed in the summary row's ``"failed"``).
"""

from __future__ import annotations

import io
import os
import time
import warnings
from collections.abc import Iterable, Sequence

from netc.netlist.circuit import SourceFile

from .fingerprints import fingerprint
from .summary import row
from .tasks import Outcome, Task

__all__ = ["analyse", "analyse_chunk", "lost"]


def _diagnostic(task: Task, message: str, hint: str | None) -> dict:
    return {"severity": "error", "file": task.netlist, "line": 1, "column": 1, "message": message, "hint": hint}


def _internal(task: Task, stage: str, exc: Exception) -> dict:
    return _diagnostic(task, f"internal error in {stage}: {type(exc).__name__}: {exc}",
                       "netc should give a result or a positioned diagnostic here: please report it")  # fmt: skip


def _relocated(diagnostics: Iterable[dict], task: Task) -> list[dict]:
    """Diagnostics with the netlist named as given and other files relative to the run's folder."""
    result = []
    for d in diagnostics:
        file = d.get("file")
        if file == task.source:
            d = {**d, "file": task.netlist}
        elif file and os.path.isabs(file) and not os.path.relpath(file, task.cwd).startswith(os.pardir):
            d = {**d, "file": os.path.relpath(file, task.cwd)}
        result.append(d)
    return result


def _finish(task: Task, document: dict, analyses: Sequence[str], files: Sequence[SourceFile] | None,
            start: float) -> Outcome:  # fmt: skip
    from netc import __version__
    from netc.commands._common import write_json

    document["diagnostics"] = _relocated(document["diagnostics"], task)
    for name in analyses:
        if set(document.get(name) or ()) == {"error"}:
            document[name] = {"error": _relocated(document[name]["error"], task)}
    document["seconds"] = round(time.perf_counter() - start, 6)
    document.update(
        analyses=list(analyses),
        options=task.options.to_json(),
        sandbox=task.sandbox,
        files=fingerprint(files),
        netc=__version__,
    )
    text = io.StringIO()
    try:
        write_json(document, text)
    except (TypeError, ValueError) as exc:  # a result JSON cannot hold: report it, keep the batch going
        failure = {
            "netlist": task.netlist,
            "status": "error",
            "diagnostics": [_internal(task, "writing the result", exc)],
        }
        return _finish(task, failure, analyses, files, start)
    return Outcome(task.index, row(document, task.output), text.getvalue())


def analyse(task: Task, analyses: Sequence[str]) -> Outcome:
    """Load ``task``'s netlist and run each of ``analyses`` (names in ``netc.results.ANALYSES``).

    Never raises for a bad netlist or a failing analysis: their diagnostics
    go into the result document (see the module docstring for the status),
    with the files the front end read, also when it rejected the netlist.
    """
    from netc import NetcWarning

    with warnings.catch_warnings():  # the document records every diagnostic; none is also issued
        warnings.simplefilter("ignore", NetcWarning)
        return _analyse(task, analyses)


class _Held:
    """The held compilation of a circuit that every analysis of one netlist shares, made on first use.

    A non-linear circuit is compiled at its operating point, which can fail
    (a model netc does not compute, no convergence): the failure is raised by
    each analysis that asks, as its own error, and the search is not repeated.
    """

    def __init__(self, circuit):
        self._circuit, self._held, self._failure = circuit, None, None

    def compilation(self):
        from netc import compilation

        if self._failure is not None:
            raise self._failure
        if self._held is None:
            try:
                self._held = compilation(self._circuit)
            except Exception as exc:
                self._failure = exc
                raise
        return self._held


def _analyse(task: Task, analyses: Sequence[str]) -> Outcome:
    from netc.netlist.diagnostics import NetcError
    from netc.netlist.frontend import load
    from netc.results import ANALYSES

    start = time.perf_counter()
    document: dict = {"netlist": task.netlist, "status": "error", "diagnostics": []}
    files: list[SourceFile] = []
    try:
        circuit = load(task.source, sandbox=task.sandbox, files=files)
    except NetcError as exc:
        document["diagnostics"] = [d.to_json() for d in exc.diagnostics]
    except Exception as exc:  # noqa: BLE001 - a bug in netc must not stop the batch
        document["diagnostics"] = [_internal(task, "load", exc)]
    else:
        document["diagnostics"] = [d.to_json() for d in circuit.diagnostics]
        held = _Held(task.options.apply(circuit))
        for name in analyses:
            try:
                document[name] = ANALYSES[name](held.compilation())
            except NetcError as exc:
                document[name] = {"error": [d.to_json() for d in exc.diagnostics]}
            except Exception as exc:  # noqa: BLE001
                document[name] = {"error": [_internal(task, name, exc)]}
        if any(set(document[name]) != {"error"} for name in analyses):
            document["status"] = "ok"
    return _finish(task, document, analyses, files, start)


def lost(task: Task, analyses: Sequence[str], why: str) -> Outcome:
    """The outcome of a netlist whose worker died under it: an error, with no files (``--resume`` redoes it)."""
    document = {"netlist": task.netlist, "status": "error",
                "diagnostics": [_diagnostic(task, f"the process analysing this netlist {why}",
                                            "the netlist may need more memory or time than the worker had")]}  # fmt: skip
    return _finish(task, document, analyses, None, time.perf_counter())


def analyse_chunk(tasks: Sequence[Task], analyses: Sequence[str]) -> list[Outcome]:
    return [analyse(task, analyses) for task in tasks]
