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

A big read leaves millions of young objects (the elements and their
spans), which the collector, left to itself, would walk three times as they
age from its youngest generation to its oldest, the first time at the next
allocation. One full collection on the way out walks them once and puts
them in the oldest generation, the way a full collection walks the
heap when that much has been allocated; a small read leaves the collector
to its own schedule.
"""

from __future__ import annotations

import gc
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["collector_paused", "YOUNG"]

#: a read that leaves more young objects than this ends with one full collection
YOUNG = 200_000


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
            if gc.get_count()[0] > YOUNG:  # a big read: walk its objects once, not once per generation
                gc.collect()
