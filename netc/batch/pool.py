"""The local process pool: worker processes on this machine, each importing netc once, robust to a worker dying."""

from __future__ import annotations

import collections
import dataclasses
import signal
from collections.abc import Callable, Sequence

from .job import analyse, lost
from .tasks import Outcome, Task

__all__ = ["LocalPool"]

_PIPELINE = (
    "netc",
    "netc.api",
    "netc.results",
    "netc.netlist.frontend",
    "netc.compiler",
    "netc.solvers.ac",
    "netc.solvers.transient",
)
_READY = "ready"


def _serve(connection, analyses: tuple[str, ...]) -> None:
    """A worker: import the pipeline once, then analyse each task received until None or EOF."""
    import gc
    import importlib

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    for module in _PIPELINE:
        importlib.import_module(module)
    gc.freeze()  # the imported modules are never garbage: keep the collector off them
    connection.send(_READY)
    while True:
        try:
            task = connection.recv()
            if task is None:
                return
            connection.send(analyse(task, analyses))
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
            self._context.set_forkserver_preload([__name__, *_PIPELINE])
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

    def run(self, tasks: Sequence[Task], deliver: Callable[[Outcome], None]) -> None:
        """Analyse every task; ``deliver`` gets each outcome as it arrives, in any order."""
        from multiprocessing.connection import wait

        pending = collections.deque(tasks)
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
            task = pending.popleft()
            worker.connection.send(task)
            worker.inflight.append(task)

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
            deliver(lost(worker.inflight.popleft(), self._analyses, why))
            pending.extendleft(reversed(worker.inflight))
        if pending:
            self._start()
            self._fill(self._workers[-1], pending)
