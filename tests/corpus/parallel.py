"""Decks checked in parallel, each in a child process of its own, with a deadline per phase.

A child is forked from a process that has already imported netc and run it
once on a small deck (:func:`_warm_up`), so it starts at once; it runs :func:`~.check.check_deck` and sends its phases and
then its report through a pipe. A child that overstays its phase's deadline
is killed and reported ``timed out`` (netc's stages) or ``not checked``
(ngspice or the comparison); one that dies without a report is ``crashed``.
netc's deadline counts the child's CPU time where the system tells it
(Linux's ``/proc``), so that a machine busy with other work does not time
out a deck netc handles in time; the wall clock still stops a child that
waits four times as long without using the processor.
The largest decks start first, so that the small ones fill in around them.
"""

from __future__ import annotations

import multiprocessing
import os
import time
import traceback
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from multiprocessing.connection import Connection, wait
from pathlib import Path

from .check import CRASHED, NOT_CHECKED, SECONDS, TIMED_OUT, DeckReport, check_deck

__all__ = ["default_jobs", "check_all"]

#: ngspice's time limit for each of its runs on a deck [s]
NGSPICE_SECONDS = 120.0

#: the comparison's time limit (the model's responses are computed here) [s]
COMPARE_SECONDS = 300.0


#: a small deck that takes netc through its grammar, subcircuits, couplings, a controlled
#: source, the operating point, compilation and AC
_WARM_UP = """warm-up
.param r=1k
.subckt stage a b
R1 a b {r}
C1 b 0 1u
.ends
V1 1 0 DC 1 AC 1
X1 1 2 stage
L1 2 3 1m
L2 4 0 1m
K1 L1 L2 0.5
E1 5 0 3 0 2
R2 3 0 1k
R3 4 0 1k
R4 5 0 1k
C2 1 0 1u
.end
"""

#: ... and through the errors of a node without a DC path and of an output that needs dV/dt
_WARM_UP_ERRORS = "floating\nI1 0 1 DC 1m\nC1 1 0 1u\nV2 2 0 AC 1\nC2 2 0 1u\nR1 2 0 1k\n.end\n"


def _warm_up() -> None:
    """Import and build, once in the parent, what netc loads lazily, so that no child pays for it."""
    import netc

    circuit = netc.parse(_WARM_UP, filename="<warm-up>")
    netc.operating_point(circuit)
    netc.compile(circuit, outputs=["v(3)", "v(5)", "i(L1)"])
    netc.ac(circuit, [1.0, 10.0], outputs=["v(3)"])
    floating = netc.parse(_WARM_UP_ERRORS, filename="<warm-up>")
    for attempt in (lambda: netc.operating_point(floating), lambda: netc.compile(floating, outputs=["i(V2)"])):
        try:
            attempt()
        except netc.NetcError:
            pass


def default_jobs() -> int:
    """``NETC_CORPUS_JOBS`` when set, else the number of processors."""
    return int(os.environ.get("NETC_CORPUS_JOBS") or os.cpu_count() or 1)


@dataclass
class _Child:
    path: Path
    process: multiprocessing.Process
    phase: str = "start"
    kind: str = "?"
    since: float = field(default_factory=time.monotonic)
    netc_since: float | None = None
    netc_cpu: float | None = None  # the child's CPU seconds when netc's stages began

    def netc_seconds(self, now: float) -> float:
        """How long netc's stages have run: CPU seconds where they can be read, else wall-clock seconds."""
        cpu = _cpu_seconds(self.process.pid)
        if cpu is None or self.netc_cpu is None:
            return now - self.netc_since
        return cpu - self.netc_cpu

    def overdue(self, now: float, netc_seconds: float) -> bool:
        if self.phase.startswith("netc"):
            return self.netc_seconds(now) > netc_seconds or now - self.netc_since > 4 * netc_seconds
        limit = COMPARE_SECONDS if self.phase == "compare" else 2 * NGSPICE_SECONDS + 10
        return now - self.since > limit


def _cpu_seconds(pid: int) -> float | None:
    """The processor time process ``pid`` has used [s], user and system (Linux's /proc), or None."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError, ValueError):
        return None


def _work(connection: Connection, path: Path) -> None:
    """The child: check one deck, sending ("phase", (name, kind)) messages and then ("report", report)."""

    def progress(phase: str, kind: str | None = None) -> None:
        connection.send(("phase", (phase, kind)))

    try:
        report = check_deck(path, ngspice_timeout=NGSPICE_SECONDS, report=progress)
    except Exception as exc:  # noqa: BLE001 - the check's own failure is reported, not raised
        last = traceback.extract_tb(exc.__traceback__)[-1]
        where = f"{Path(last.filename).name}:{last.lineno} in {last.name}"
        report = DeckReport(path.name, "?", NOT_CHECKED, f"{type(exc).__name__}: {exc} ({where})")
    connection.send(("report", report))
    connection.close()


def check_all(paths: Iterable[Path], *, jobs: int | None = None, netc_seconds: float = SECONDS) -> Iterator[DeckReport]:
    """Check every deck, ``jobs`` at a time; yield each report as its deck finishes.

    netc's stages on one deck get ``netc_seconds`` in all before the deck is
    reported ``timed out``.
    """
    jobs = jobs or default_jobs()
    _warm_up()
    context = multiprocessing.get_context("fork")
    pending = sorted(paths, key=lambda p: p.stat().st_size, reverse=True)
    running: dict[Connection, _Child] = {}
    while pending or running:
        while pending and len(running) < jobs:
            path = pending.pop(0)
            receiver, sender = context.Pipe(duplex=False)
            process = context.Process(target=_work, args=(sender, path), daemon=True)
            process.start()
            sender.close()
            running[receiver] = _Child(path, process)
        for connection in wait(list(running), timeout=0.25):
            child = running[connection]
            try:
                kind, value = connection.recv()
            except EOFError:
                yield _finish(running, connection, CRASHED, f"the process died without a report ({child.phase})")
                continue
            if kind == "report":
                _finish(running, connection)
                yield value
                continue
            child.phase, child.kind, child.since = value[0], value[1] or child.kind, time.monotonic()
            if child.phase.startswith("netc") and child.netc_since is None:
                child.netc_since, child.netc_cpu = child.since, _cpu_seconds(child.process.pid)
        now = time.monotonic()
        for connection, child in list(running.items()):
            if child.overdue(now, netc_seconds):
                in_netc = child.phase.startswith("netc")
                spent = f"{child.netc_seconds(now):.0f} s" if in_netc else f"{now - child.since:.0f} s"
                message = f"still in {child.phase} after {spent}"
                yield _finish(running, connection, TIMED_OUT if in_netc else NOT_CHECKED, message)


def _finish(running: dict[Connection, _Child], connection: Connection, outcome: str = "", message: str = ""):
    """Stop a child (killing it if it still runs); the report of its failure when ``outcome`` is given."""
    child = running.pop(connection)
    if child.process.is_alive() and outcome:
        child.process.kill()
    child.process.join()
    connection.close()
    if not outcome:
        return None
    seconds = time.monotonic() - child.netc_since if child.netc_since is not None else 0.0
    return DeckReport(child.path.name, child.kind, outcome, message, seconds=seconds)
