"""``netc batch``: many netlists through the library in parallel, one result file each, fault-tolerant and resumable.

One module per job:

- `netc.batch.discovery`: which netlists a run names (`discover`), each a `Task`
  with its own result path;
- `netc.batch.fingerprints`: what decides that a stored result is current (the
  files the front end read for it), so that ``--resume`` redoes only what changed;
- `netc.batch.job`: the work on one netlist in a worker (`analyse`): load it,
  keeping what the front end read, then run each analysis of
  ``netc.results.ANALYSES``, into a JSON result document;
- `netc.batch.pool` and `netc.batch.cluster`: where the work runs, worker processes
  on this machine (`LocalPool`) or a Dask cluster (`run_on_dask`), both robust to a
  worker dying under a netlist;
- `netc.batch.writing`: each result written atomically (`write_atomic`), so a
  killed run never leaves a truncated file;
- `netc.batch.summary` and `netc.batch.progress`: the summary rows and files, the
  progress bar;
- `netc.batch.run`: `run_batch`, which ties them together.
"""

from .cluster import run_on_dask
from .discovery import EXTENSIONS, discover
from .fingerprints import fingerprint
from .job import analyse
from .pool import LocalPool
from .progress import Progress
from .run import DEFAULT_ANALYSES, run_batch
from .summary import COLUMNS, Summary
from .tasks import BatchError, Outcome, Task
from .writing import write_atomic

__all__ = [
    "EXTENSIONS",
    "DEFAULT_ANALYSES",
    "COLUMNS",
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
