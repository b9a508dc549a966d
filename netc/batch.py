"""``netc batch``: many netlists through the library in parallel, one result file each, fault-tolerant and resumable.

The parent process finds the netlists (`discover`), fingerprints them
(`fingerprint`: SHA-256 of the netlist and of the files it includes),
hands them to worker processes that each import netc once (`LocalPool`,
or a Dask cluster with `run_on_dask`), and writes what comes back
(`write_atomic`: a temporary file in the same folder, then
``os.replace``), so a killed run never leaves a truncated result. The work
on one netlist is `analyse`: ``netc.load`` then each analysis of
``netc.results.ANALYSES``; its outcome is a JSON document::

    {"netlist": PATH, "status": "ok" | "error", "diagnostics": [...],
     "compile": {...}, "tf": {...} | {"error": [...]}, ...,
     "seconds": float, "analyses": [...], "sandbox": DIR | null,
     "source": {"sha256": str, "includes": {PATH: str | null}}, "netc": VERSION}

Status rule: ``"error"`` when the netlist cannot be read or is rejected
(``"diagnostics"`` says why), when every requested analysis failed, or
when the process running it died; otherwise ``"ok"``, and an analysis that
failed holds ``{"error": [diagnostics]}`` under its own key (listed in the
summary row's ``"failed"``). `run_batch` ties it together and writes
``summary.json`` and ``summary.csv``.
"""

from __future__ import annotations

import collections
import csv
import dataclasses
import glob
import hashlib
import io
import json
import os
import re
import signal
import tempfile
import threading
import time
from collections.abc import Callable, Iterable, Sequence

__all__ = [
    "EXTENSIONS",
    "DEFAULT_ANALYSES",
    "BatchError",
    "Task",
    "Outcome",
    "Summary",
    "discover",
    "fingerprint",
    "analyse",
    "write_atomic",
    "LocalPool",
    "run_on_dask",
    "Progress",
    "run_batch",
]

#: the endings (any case) a folder's netlists have
EXTENSIONS = (".cir", ".sp", ".net", ".spice")
#: what `run_batch` computes unless told otherwise
DEFAULT_ANALYSES = ("compile", "tf")
#: summary.csv's columns, the keys of every summary row
COLUMNS = ("netlist", "status", "output", "error", "seconds", "failed")

_GLOB = re.compile(r"[*?[]")
_INCLUDE = re.compile(
    r"""^[ \t]*\.(?:include|inc|lib)[ \t]+(?:"([^"]+)"|'([^']+)'|(\S+))""", re.IGNORECASE | re.MULTILINE
)
_TEMPORARY = re.compile(r"^\..+\.json\.[A-Za-z0-9_]+\.tmp$")
_MAX_INCLUDES = 1000
_UMASK_LOCK = threading.Lock()


class BatchError(Exception):
    """The batch cannot run as asked: a PATH that names nothing, two netlists with one result file, no cluster."""


@dataclasses.dataclass(frozen=True)
class Task:
    """One netlist to analyse.

    Attributes
    ----------
    index : its place in the batch (the summary's row order)
    netlist : its path as the user gave or globbed it (``"netlist"`` in its result)
    source : its absolute path (what the worker reads)
    output : its result file, relative to the output folder (``lab1/rc.cir.json``)
    sandbox : absolute folder ``.include`` may read from, or None
    cwd : the working folder of the run, against which diagnostics' paths are written
    """

    index: int
    netlist: str
    source: str
    output: str
    sandbox: str | None
    cwd: str


@dataclasses.dataclass(frozen=True)
class Outcome:
    """What one netlist gave: its summary row and its result document as JSON text."""

    index: int
    row: dict
    text: str


@dataclasses.dataclass(frozen=True)
class Summary:
    """A finished batch: one row per netlist in `COLUMNS`, the counts, and how many results were reused."""

    rows: list[dict]
    reused: int
    seconds: float

    @property
    def ok(self) -> int:
        return sum(row["status"] == "ok" for row in self.rows)

    @property
    def error(self) -> int:
        return len(self.rows) - self.ok

    def to_json(self, analyses: Sequence[str]) -> dict:
        """``summary.json``: counts at the top level, then the rows."""
        return {"ok": self.ok, "error": self.error, "total": len(self.rows), "reused": self.reused,
                "analyses": list(analyses), "seconds": round(self.seconds, 3), "netlists": self.rows}  # fmt: skip


# -- finding the netlists ----------------------------------------------------------------


def _is_netlist(name: str) -> bool:
    return name.lower().endswith(EXTENSIONS)


def _walk(folder: str, skip: str) -> Iterable[str]:
    """Netlists under ``folder``, sorted, hidden folders and the folder ``skip`` left out."""
    for top, folders, files in os.walk(folder):
        folders[:] = sorted(
            f for f in folders if not f.startswith(".") and os.path.realpath(os.path.join(top, f)) != skip
        )
        yield from (os.path.join(top, f) for f in sorted(files) if _is_netlist(f))


def _named(path: str, cwd: str) -> str:
    """A file's result path: the path as given when it lies in the working folder, else its name."""
    relative = os.path.relpath(os.path.abspath(path), cwd)
    return os.path.basename(path) if relative.startswith(os.pardir) else relative


def _found(path: str, cwd: str, skip: str) -> Iterable[tuple[str, str, str]]:
    """``(netlist, output path, folder it was found in)`` for each netlist one PATH names."""
    if os.path.isdir(path):
        for netlist in _walk(path, skip):
            yield netlist, os.path.relpath(netlist, path), path
    elif os.path.isfile(path):
        yield path, _named(path, cwd), os.path.dirname(path) or os.curdir
    elif _GLOB.search(path):
        for match in sorted(glob.glob(path, recursive=True)):
            if os.path.isfile(match) or os.path.isdir(match):
                yield from _found(match, cwd, skip)


def _nothing(path: str) -> str:
    if os.path.isdir(path):
        return f"no netlists ({', '.join(EXTENSIONS)}) in this folder"
    return "nothing matches" if _GLOB.search(path) else "no such file or folder"


def discover(paths: Sequence[str], out: str, *, sandbox: bool | str | os.PathLike = True) -> list[Task]:
    """The netlists ``paths`` name, in order, each with its result path under ``out``.

    Parameters
    ----------
    paths : files (any extension), folders (searched recursively for `EXTENSIONS`,
        any case, hidden folders skipped) or globs (``*``, ``?``, ``[...]``, ``**``)
    out : the output folder (skipped when it lies inside a searched folder)
    sandbox : True: includes may read only inside the folder a PATH names (a file's
        own folder); False: anywhere; a folder: only inside it

    Raises
    ------
    BatchError
        When a PATH names no netlist, or two netlists would share a result file.
    """
    cwd, skip = os.getcwd(), os.path.realpath(out)
    tasks, seen, owners = [], set(), {}
    for path in paths:
        found = list(_found(path, cwd, skip))
        if not found:
            raise BatchError(f"{path}: {_nothing(path)}")
        for netlist, relative, folder in found:
            source = os.path.realpath(netlist)
            if source in seen:
                continue
            output = os.path.normpath(relative) + ".json"
            if output in owners:
                raise BatchError(f"{owners[output]} and {netlist} would both write {os.path.join(out, output)}; "
                                 "give their common folder instead of each file")  # fmt: skip
            seen.add(source)
            owners[output] = netlist
            jail = os.path.realpath(folder) if sandbox is True else os.path.realpath(sandbox) if sandbox else None
            tasks.append(Task(len(tasks), netlist, source, output, jail, cwd))
    return tasks


# -- fingerprints --------------------------------------------------------------------------


def _sha256(path: str) -> str | None:
    try:
        with open(path, "rb") as stream:
            return hashlib.sha256(stream.read()).hexdigest()
    except OSError:
        return None


def fingerprint(source: str) -> dict:
    """``{"sha256": ..., "includes": {path: sha256 or None}}`` of a netlist and every file it may include.

    Includes are found by their cards (``.include``, ``.inc``, ``.lib``, any
    case) in the netlist and, recursively, in what they include, relative
    to the including file; a file that cannot be read is None, so that its
    appearing later counts as a change too.
    """
    includes: dict[str, str | None] = {}
    stack = [source]
    while stack and len(includes) < _MAX_INCLUDES:
        current = stack.pop()
        try:
            with open(current, "rb") as stream:
                text = stream.read().decode("latin-1")
        except OSError:
            continue
        for match in _INCLUDE.finditer(text):
            path = os.path.normpath(os.path.join(os.path.dirname(current), next(g for g in match.groups() if g)))
            if path not in includes and path != source:
                includes[path] = _sha256(path)
                stack.append(path)
    return {"sha256": _sha256(source), "includes": includes}


def _reusable(document: dict, task: Task, analyses: Sequence[str], stamp: dict, version: str) -> bool:
    """Whether a stored result answers this run: same netlist and includes, analyses, sandbox and netc."""
    return (
        document.get("source") == stamp
        and document.get("analyses") == list(analyses)
        and document.get("sandbox") == task.sandbox
        and document.get("netc") == version
        and document.get("netlist") == task.netlist
    )


# -- the work on one netlist (runs in the workers) ---------------------------------------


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


def _row(document: dict, output: str) -> dict:
    """The summary row of a result document (`COLUMNS`)."""
    failed = [name for name in document["analyses"] if set(document.get(name) or ()) == {"error"}]
    errors = [d for d in document["diagnostics"] if d["severity"] == "error"]
    errors += [d for name in failed for d in document[name]["error"]]
    message = errors[0]["message"] if errors and document["status"] == "error" else None
    return {"netlist": document["netlist"], "status": document["status"], "output": output,
            "error": message, "seconds": document["seconds"], "failed": failed}  # fmt: skip


def _finish(task: Task, document: dict, analyses: Sequence[str], stamp: dict, start: float) -> Outcome:
    from netc.commands._common import write_json

    from . import __version__

    document["diagnostics"] = _relocated(document["diagnostics"], task)
    for name in analyses:
        if set(document.get(name) or ()) == {"error"}:
            document[name] = {"error": _relocated(document[name]["error"], task)}
    document["seconds"] = round(time.perf_counter() - start, 6)
    document.update(analyses=list(analyses), sandbox=task.sandbox, source=stamp, netc=__version__)
    text = io.StringIO()
    try:
        write_json(document, text)
    except (TypeError, ValueError) as exc:  # a result JSON cannot hold: report it, keep the batch going
        failure = {
            "netlist": task.netlist,
            "status": "error",
            "diagnostics": [_internal(task, "writing the result", exc)],
        }
        return _finish(task, failure, analyses, stamp, start)
    return Outcome(task.index, _row(document, task.output), text.getvalue())


def analyse(task: Task, analyses: Sequence[str], stamp: dict) -> Outcome:
    """Load ``task``'s netlist and run each of ``analyses`` (names in ``netc.results.ANALYSES``).

    Never raises for a bad netlist or a failing analysis: their diagnostics
    go into the result document (see the module docstring for the status).
    ``stamp`` is the netlist's `fingerprint`, stored with the result.
    """
    import netc

    from .results import ANALYSES

    start = time.perf_counter()
    document: dict = {"netlist": task.netlist, "status": "error", "diagnostics": []}
    try:
        circuit = netc.load(task.source, sandbox=task.sandbox)
    except netc.NetcError as exc:
        document["diagnostics"] = [d.to_json() for d in exc.diagnostics]
    except Exception as exc:  # noqa: BLE001 - a bug in netc must not stop the batch
        document["diagnostics"] = [_internal(task, "load", exc)]
    else:
        document["diagnostics"] = [d.to_json() for d in circuit.diagnostics]
        held = netc.compilation(circuit)  # compile and tf of one netlist reduce it once
        for name in analyses:
            try:
                document[name] = ANALYSES[name](held)
            except netc.NetcError as exc:
                document[name] = {"error": [d.to_json() for d in exc.diagnostics]}
            except Exception as exc:  # noqa: BLE001
                document[name] = {"error": [_internal(task, name, exc)]}
        if any(set(document[name]) != {"error"} for name in analyses):
            document["status"] = "ok"
    return _finish(task, document, analyses, stamp, start)


def _lost(task: Task, analyses: Sequence[str], stamp: dict, why: str) -> Outcome:
    """The outcome of a netlist whose worker died under it."""
    document = {"netlist": task.netlist, "status": "error",
                "diagnostics": [_diagnostic(task, f"the process analysing this netlist {why}",
                                            "the netlist may need more memory or time than the worker had")]}  # fmt: skip
    return _finish(task, document, analyses, stamp, time.perf_counter())


def _analyse_chunk(jobs: list[tuple[Task, dict]], analyses: Sequence[str]) -> list[Outcome]:
    return [analyse(task, analyses, stamp) for task, stamp in jobs]


# -- writing ---------------------------------------------------------------------------------


def write_atomic(path: str, text: str) -> None:
    """Write ``text`` to ``path`` through a synced temporary file in the same folder and ``os.replace``.

    A reader (or a run killed at any instant) sees the old file or the new
    one, never part of one. The file gets the permissions the umask allows.
    """
    folder, name = os.path.split(path)
    descriptor, temporary = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=folder or os.curdir)
    try:
        with os.fdopen(descriptor, "w", encoding="utf-8", newline="\n") as stream:
            stream.write(text)
            stream.flush()
            os.fchmod(stream.fileno(), 0o666 & ~_umask())
            os.fsync(stream.fileno())
        os.replace(temporary, path)
    except BaseException:
        os.unlink(temporary)
        raise


def _write_result(path: str, text: str) -> None:
    os.makedirs(os.path.dirname(path), exist_ok=True)
    write_atomic(path, text)


def _umask() -> int:
    """The process's umask; reading it means setting it, so writer threads take turns."""
    with _UMASK_LOCK:
        mask = os.umask(0o022)
        os.umask(mask)
    return mask


def _remove_temporaries(out: str) -> None:
    """Delete the temporary files a killed run left in ``out``."""
    for top, _, files in os.walk(out):
        for name in files:
            if _TEMPORARY.match(name):
                os.unlink(os.path.join(top, name))


def _summary_csv(rows: list[dict]) -> str:
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows({**row, "failed": " ".join(row["failed"])} for row in rows)
    return text.getvalue()


# -- the local pool ----------------------------------------------------------------------------


_PIPELINE = ("netc", "netc.api", "netc.results", "netc.netlist.frontend", "netc.compiler", "netc.solvers")
_READY = "ready"


def _serve(connection, analyses: tuple[str, ...]) -> None:
    """A worker: import the pipeline once, then analyse each ``(task, fingerprint)`` received until None or EOF."""
    import gc
    import importlib

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    for module in _PIPELINE:
        importlib.import_module(module)
    gc.freeze()  # the imported modules are never garbage: keep the collector off them
    connection.send(_READY)
    while True:
        try:
            job = connection.recv()
            if job is None:
                return
            task, stamp = job
            connection.send(analyse(task, analyses, stamp))
        except (EOFError, OSError):  # the parent is gone
            return


@dataclasses.dataclass
class _Worker:
    process: object
    connection: object
    inflight: collections.deque = dataclasses.field(default_factory=collections.deque)
    ready: bool = False


class LocalPool:
    """Worker processes on this machine, each importing netc once, robust to a worker dying.

    Each worker holds at most ``depth`` netlists (the one it is analysing and
    the next), so when a worker dies the netlist that killed it is known: it
    gets an error result, the others it held go back to the queue, and a new
    worker takes its place. Workers fork from a server that has imported the
    pipeline (``forkserver``), so a replacement starts at once; where there
    is no forkserver they are spawned.

    Parameters
    ----------
    jobs : the number of worker processes
    analyses : names in ``netc.results.ANALYSES``
    depth : netlists sent ahead to each worker
    """

    def __init__(self, jobs: int, analyses: Sequence[str], *, depth: int = 2):
        import multiprocessing

        if "forkserver" in multiprocessing.get_all_start_methods():
            self._context = multiprocessing.get_context("forkserver")
            self._context.set_forkserver_preload(["netc.batch", *_PIPELINE])
        else:
            self._context = multiprocessing.get_context("spawn")
        self._jobs, self._analyses, self._depth = jobs, tuple(analyses), depth
        self._workers: list[_Worker] = []

    def __enter__(self) -> LocalPool:
        return self

    def __exit__(self, *exc_info) -> None:
        for worker in self._workers:
            if exc_info[0] is None:
                try:
                    worker.connection.send(None)
                except OSError:
                    pass
            else:
                worker.process.kill()
        for worker in self._workers:
            worker.process.join(timeout=10)
            if worker.process.is_alive():
                worker.process.kill()
                worker.process.join()
        self._workers.clear()

    def run(self, jobs: Sequence[tuple[Task, dict]], deliver: Callable[[Outcome], None]) -> None:
        """Analyse every ``(task, fingerprint)``; ``deliver`` gets each outcome as it arrives, in any order."""
        from multiprocessing.connection import wait

        pending = collections.deque(jobs)
        while len(self._workers) < min(self._jobs, len(pending)):
            self._start()
        for worker in self._workers:
            self._fill(worker, pending)
        while any(worker.inflight for worker in self._workers):
            ready = set(wait([w.connection for w in self._workers] + [w.process.sentinel for w in self._workers]))
            for worker in list(self._workers):
                if worker.connection in ready or worker.process.sentinel in ready:
                    self._collect(worker, pending, deliver)

    def _start(self) -> None:
        mine, theirs = self._context.Pipe()
        process = self._context.Process(target=_serve, args=(theirs, self._analyses), daemon=True, name="netc-batch")
        process.start()
        theirs.close()
        self._workers.append(_Worker(process, mine))

    def _fill(self, worker: _Worker, pending: collections.deque) -> None:
        while pending and len(worker.inflight) < self._depth:
            job = pending.popleft()
            worker.connection.send(job)
            worker.inflight.append(job)

    def _collect(self, worker: _Worker, pending: collections.deque, deliver: Callable[[Outcome], None]) -> None:
        try:
            while worker.connection.poll():
                message = worker.connection.recv()
                if message == _READY:
                    worker.ready = True
                    continue
                worker.inflight.popleft()
                deliver(message)
        except (EOFError, OSError):
            pass
        if worker.process.is_alive():
            self._fill(worker, pending)
            return
        self._bury(worker, pending, deliver)

    def _bury(self, worker: _Worker, pending: collections.deque, deliver: Callable[[Outcome], None]) -> None:
        """A worker died: its current netlist gets an error result, the rest go back; start a replacement."""
        worker.process.join()
        code = worker.process.exitcode
        self._workers.remove(worker)
        worker.connection.close()
        if not worker.ready:
            raise ChildProcessError(
                f"a batch worker died while starting (exit status {code}); run one netlist with `netc compile` to see why"
            )
        why = f"was killed by {signal.Signals(-code).name}" if code < 0 else f"exited with status {code}"
        if worker.inflight:
            task, stamp = worker.inflight.popleft()
            deliver(_lost(task, self._analyses, stamp, why))
            pending.extendleft(reversed(worker.inflight))
        if pending:
            self._start()
            self._fill(self._workers[-1], pending)


# -- Dask ------------------------------------------------------------------------------------------


def run_on_dask(address: str, jobs: Sequence[tuple[Task, dict]], analyses: Sequence[str],
                deliver: Callable[[Outcome], None], *, chunk: int = 16) -> None:  # fmt: skip
    """Analyse every ``(task, fingerprint)`` on the Dask cluster whose scheduler is at ``address``.

    Netlists go in chunks of up to ``chunk`` (at least four chunks a worker
    thread); a chunk whose worker died is split into single netlists. A
    worker's death also fails the work queued on it, so a single netlist
    whose worker died runs once more, alone on the cluster, after the rest:
    when that worker dies too, the netlist gets an error result. Workers read the
    netlists from the same paths as this process (a shared file system);
    results come back here to be written.

    Raises
    ------
    BatchError
        When dask is not installed, the scheduler cannot be reached, or it has no workers.
    """
    try:
        from distributed import Client, as_completed
    except ModuleNotFoundError as exc:
        raise BatchError(f"--scheduler needs dask: pip install 'netc[dask]' ({exc})") from None
    try:
        client = Client(address, timeout="20s", set_as_default=False)
    except (OSError, TimeoutError) as exc:
        raise BatchError(f"cannot reach the Dask scheduler at {address}: {exc}") from None
    with client:
        try:
            client.wait_for_workers(1, timeout=60)
        except TimeoutError:
            raise BatchError(f"the Dask scheduler at {address} has no workers") from None
        threads = sum(client.nthreads().values())
        size = max(1, min(chunk, len(jobs) // (4 * threads)))
        futures = {}
        for start in range(0, len(jobs), size):
            part = list(jobs[start : start + size])
            futures[client.submit(_analyse_chunk, part, tuple(analyses), pure=False)] = part
        queue = as_completed(list(futures), loop=client.loop)
        suspects = []
        for future in queue:
            part = futures.pop(future)
            try:
                outcomes = future.result()
            except Exception:  # noqa: BLE001 - KilledWorker, a lost connection: the netlists decide
                if len(part) > 1:
                    for job in part:
                        single = client.submit(_analyse_chunk, [job], tuple(analyses), pure=False)
                        futures[single] = [job]
                        queue.add(single)
                else:
                    suspects.append(part[0])
                continue
            for outcome in outcomes:
                deliver(outcome)
        for task, stamp in suspects:
            try:
                (outcome,) = client.submit(_analyse_chunk, [(task, stamp)], tuple(analyses), pure=False).result()
            except Exception as exc:  # noqa: BLE001
                outcome = _lost(task, analyses, stamp, f"died on the Dask cluster ({type(exc).__name__}: {exc})")
            deliver(outcome)


# -- progress --------------------------------------------------------------------------------------


class Progress:
    """A one-line progress bar (count, rate, ETA) on ``stream`` when it is a terminal; nothing otherwise.

    Redrawn at most every ``interval`` seconds, and once more by `close`.
    """

    def __init__(self, stream, total: int, *, interval: float = 0.1, clock: Callable[[], float] = time.monotonic):
        self._stream = stream if total and stream is not None and stream.isatty() else None
        self._total, self._done, self._interval, self._clock = total, 0, interval, clock
        self._start = self._drawn = clock()

    def advance(self) -> None:
        self._done += 1
        if self._stream is not None and (self._clock() - self._drawn >= self._interval or self._done == self._total):
            self._draw()

    def close(self) -> None:
        if self._stream is not None:
            self._draw()
            self._stream.write("\n")
            self._stream.flush()

    def _draw(self) -> None:
        now = self._drawn = self._clock()
        rate = self._done / (now - self._start) if now > self._start else 0.0
        eta = f"{(self._total - self._done) / rate:4.0f}s" if rate > 0 else "   ?"
        filled = 24 * self._done // self._total
        bar = "#" * filled + "." * (24 - filled)
        self._stream.write(f"\r[{bar}] {self._done}/{self._total} {rate:6.1f}/s ETA {eta}")
        self._stream.flush()


# -- the whole batch ---------------------------------------------------------------------------------


def _reuse(task: Task, out: str, analyses: Sequence[str], stamp: dict, version: str) -> dict | None:
    """The row of ``task``'s stored result when it still answers this run."""
    try:
        with open(os.path.join(out, task.output), encoding="utf-8") as stream:
            document = json.load(stream)
        return _row(document, task.output) if _reusable(document, task, analyses, stamp, version) else None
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
    resume : keep each stored result whose netlist, includes, analyses, sandbox and netc version are unchanged
    progress : a stream for the progress bar, drawn only if it is a terminal

    Returns
    -------
    Summary
        In discovery order; the rows' ``output`` paths are joined to ``out``.

    Raises
    ------
    BatchError
        See `discover` and `run_on_dask`.
    OSError
        When ``out`` or a result cannot be written.
    """
    from concurrent.futures import ThreadPoolExecutor

    from . import __version__

    started = time.perf_counter()
    tasks = discover(paths, out, sandbox=sandbox)
    os.makedirs(out, exist_ok=True)
    _remove_temporaries(out)
    prints = {task.index: fingerprint(task.source) for task in tasks}
    rows: dict[int, dict] = {}
    if resume:
        for task in tasks:
            row = _reuse(task, out, analyses, prints[task.index], __version__)
            if row is not None:
                rows[task.index] = row
    reused = len(rows)
    todo = [(task, prints[task.index]) for task in tasks if task.index not in rows]
    bar = Progress(progress, len(todo))
    with ThreadPoolExecutor(
        max_workers=4, thread_name_prefix="netc-batch-write"
    ) as writer:  # fsync off the main thread
        writes: collections.deque = collections.deque()

        def deliver(outcome: Outcome) -> None:
            while writes and writes[0].done():
                writes.popleft().result()  # a result that could not be written stops the batch
            writes.append(writer.submit(_write_result, os.path.join(out, outcome.row["output"]), outcome.text))
            rows[outcome.index] = outcome.row
            bar.advance()

        if todo and scheduler:
            run_on_dask(scheduler, todo, analyses, deliver)
        elif todo:
            with LocalPool(jobs or _cpus(), analyses) as pool:
                pool.run(todo, deliver)
        for write in writes:
            write.result()
    bar.close()
    ordered = [{**rows[task.index], "output": os.path.join(out, rows[task.index]["output"])} for task in tasks]
    summary = Summary(ordered, reused, time.perf_counter() - started)
    write_atomic(os.path.join(out, "summary.json"), json.dumps(summary.to_json(analyses), indent=2) + "\n")
    write_atomic(os.path.join(out, "summary.csv"), _summary_csv(ordered))
    return summary
