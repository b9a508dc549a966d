"""`collector_paused`: the garbage collector held off while a big netlist is read.

Reading a netlist allocates a handful of objects per card (the card, its
record, its element and span) and frees almost none of them until the
circuit exists; none of them forms a reference cycle. CPython's cyclic
collector still walks the young ones at every few hundred allocations and
every object ever made at each full collection, which is a third of the time
of reading a flat netlist of 10^5 cards and finds nothing to free. Holding it
off while the netlist is read, and letting it run again afterwards, costs
nothing in memory: whatever the reading leaves as garbage is collected as
soon as the collector runs again.
"""

from __future__ import annotations

import gc
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["collector_paused"]


@contextmanager
def collector_paused() -> Iterator[None]:
    """Disable the cyclic garbage collector for the ``with`` block, then restore its state.

    The collector is enabled again on the way out only when it was enabled on
    the way in, so a caller who turned it off keeps it off, and blocks in
    several threads at once leave it as they found it: a block that found it
    already off (another block's pause) leaves it alone.

    Examples
    --------
    >>> import gc
    >>> with collector_paused():
    ...     gc.isenabled()
    False
    >>> gc.isenabled()
    True
    """
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()
