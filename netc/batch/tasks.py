"""What the parts of a batch pass each other: a `Task` (one netlist to analyse), its `Outcome`, and `BatchError`."""

from __future__ import annotations

import dataclasses

from .options import Options

__all__ = ["BatchError", "Task", "Outcome"]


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
    options : the run's ``--sweep``/``--tstep``/``--tstop``, cards that stand in for the netlist's own
    """

    index: int
    netlist: str
    source: str
    output: str
    sandbox: str | None
    cwd: str
    options: Options = Options()


@dataclasses.dataclass(frozen=True)
class Outcome:
    """What one netlist gave: its summary row and its result document as JSON text."""

    index: int
    row: dict
    text: str
