"""Running a batch on a Dask cluster: the same work as the local pool, sent to the cluster's workers in chunks."""

from __future__ import annotations

from collections.abc import Callable, Sequence

from .job import analyse_chunk, lost
from .tasks import BatchError, Outcome, Task

__all__ = ["run_on_dask"]


def run_on_dask(address: str, tasks: Sequence[Task], analyses: Sequence[str],
                deliver: Callable[[Outcome], None], *, chunk: int = 16) -> None:  # fmt: skip
    """Analyse every task on the Dask cluster whose scheduler is at ``address``.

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
        size = max(1, min(chunk, len(tasks) // (4 * threads)))
        futures = {}
        for start in range(0, len(tasks), size):
            part = list(tasks[start : start + size])
            futures[client.submit(analyse_chunk, part, tuple(analyses), pure=False)] = part
        queue = as_completed(list(futures), loop=client.loop)
        suspects = []
        for future in queue:
            part = futures.pop(future)
            try:
                outcomes = future.result()
            except Exception:  # noqa: BLE001 - KilledWorker, a lost connection: the netlists decide
                if len(part) > 1:
                    for task in part:
                        single = client.submit(analyse_chunk, [task], tuple(analyses), pure=False)
                        futures[single] = [task]
                        queue.add(single)
                else:
                    suspects.append(part[0])
                continue
            for outcome in outcomes:
                deliver(outcome)
        for task in suspects:
            try:
                (outcome,) = client.submit(analyse_chunk, [task], tuple(analyses), pure=False).result()
            except Exception as exc:  # noqa: BLE001
                outcome = lost(task, analyses, f"died on the Dask cluster ({type(exc).__name__}: {exc})")
            deliver(outcome)
