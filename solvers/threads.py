"""Independent sparse factorizations on a few threads at once, and BLAS held to one thread.

SuperLU releases the GIL while it factors, so factoring the matrices of
several frequencies on threads uses every core. BLAS's own threads inside
each factorization would then multiply the threads past the cores; on a busy
machine that made factorizations about twenty times slower. While the
threads run, BLAS is held to one thread each (threadpoolctl) and restored
afterwards, whatever the caller's setting. The same holds for the many
products of a tall basis with a vector in the AC projection sweep: on two
busy cores a threaded BLAS made them ten times slower than one thread.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import TypeVar

from threadpoolctl import threadpool_limits

__all__ = ["one_blas_thread", "thread_count", "threaded_map"]

#: the most threads factoring at once
MOST = 4

T = TypeVar("T")
R = TypeVar("R")


def one_blas_thread():
    """A context in which BLAS uses one thread (the caller's setting comes back on exit)."""
    return threadpool_limits(limits=1, user_api="blas")


def thread_count(wanted: int) -> int:
    """How many threads ``wanted`` independent factorizations get: at least 1, at most the cores and 4."""
    return max(1, min(MOST, os.cpu_count() or 1, wanted))


def threaded_map(function: Callable[[T], R], items: Sequence[T]) -> list[R]:
    """``[function(item) for item in items]``, on :func:`thread_count` threads, in order.

    The first exception raised by ``function`` propagates, as from the loop.

    Examples
    --------
    >>> threaded_map(lambda x: x * x, [1, 2, 3])
    [1, 4, 9]
    """
    threads = thread_count(len(items))
    if threads == 1:
        return [function(item) for item in items]
    with one_blas_thread(), ThreadPoolExecutor(threads) as pool:
        return list(pool.map(function, items))
