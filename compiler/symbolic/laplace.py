"""The Laplace variable s and time t as SymPy symbols, shared by every SymPy result (imports SymPy)."""

from __future__ import annotations

import sympy

__all__ = ["s", "t"]

#: the Laplace variable and time
s = sympy.Symbol("s")
t = sympy.Symbol("t", nonnegative=True)
