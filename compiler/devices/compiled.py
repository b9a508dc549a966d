"""How device equations are compiled: numba's ``njit``, with the settings every device kernel shares.

A device's equations are written once, for one instance, as plain scalar
Python (``math.exp``, ``if``) and compiled to machine code by `kernel`; a
second kernel loops it over the instances and writes into arrays the
caller allocated. This is what makes one Newton iteration cost microseconds
rather than the hundreds of numpy calls of a vectorised formulation.

The settings:

``cache=True``
    compiled once per installation, kept beside the source in
    ``__pycache__`` and loaded by later processes (about 5 ms a kernel);
``error_model="numpy"``
    IEEE arithmetic, as numpy's: a division by zero gives inf or nan
    instead of raising, so a runaway Newton iterate gives an infinite
    current that the linear solve reports, as ngspice's does;
``nogil=True``
    threads of a batch (Dask's among them) evaluate devices in parallel.

``fastmath`` is off: the results must be ngspice's to the last digits the
tests ask for, and reassociation would change them.

`inlined` is `kernel` with ``inline="always"``, for the small functions that
take a device group's tuples of arrays (`netc.solvers.newton.kernels`): a
call passes every array of its tuples by value (a MOSFET group's are some
thirty arrays), which cost 0.5 to 2.6 µs a Newton iteration on the bench's
circuits (`bench/bench_ntran.py`); inlined into its
caller at numba's level, it passes nothing. The arithmetic is the same.
"""

from __future__ import annotations

import numba

__all__ = ["kernel", "inlined"]

#: the decorator of every compiled device function
kernel = numba.njit(cache=True, error_model="numpy", nogil=True)
#: `kernel`, inlined into its callers (for the functions that take the groups' tuples)
inlined = numba.njit(cache=True, error_model="numpy", nogil=True, inline="always")
