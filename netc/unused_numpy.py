"""numpy's submodules that a command does not use, run on first use instead of when SciPy looks at them.

SciPy 1.17's array-API layer (``scipy._lib.array_api_compat.numpy``, which
every SciPy submodule imports through ``scipy._lib._util``) copies numpy's
namespace by asking numpy for each public name, and numpy imports a
submodule when its name is asked for: f2py, testing, ma, polynomial and the
rest, about 70 ms of a process's start-up (a third of what SciPy costs).

`defer` puts a finder first on ``sys.meta_path`` that hands those modules
out through importlib's `importlib.util.LazyLoader`: the module object is
made at once, so numpy and SciPy see the attribute they ask for, and its
code runs on the first access to one of its attributes (``np.ma.masked``,
``np.polynomial.polynomial``), so a use anywhere gets the whole module as
ever. Only the command line calls it: its process is netc's own, while
``import netc`` leaves a program's imports as they are.

Only modules that nothing a command runs uses are deferred: numpy's test
tools, f2py and its legacy namespaces. numpy.ma (which ``np.unique`` asks
for) and numpy.polynomial (numba's and the LAPLACE reader's) are imported as
ever, since Python 3.10 and 3.11's lazy module takes no lock: a second thread
touching a module while its first use runs it would find it half made, and
netc's AC factorizations and batch analyses run on threads.
"""

from __future__ import annotations

import importlib.abc
import importlib.machinery
import importlib.util
import sys

__all__ = ["DEFERRED", "defer"]

#: the submodules deferred: those that neither netc nor the libraries it runs use once imported
DEFERRED = frozenset(f"numpy.{name}" for name in ("f2py", "testing", "rec", "char", "strings", "ctypeslib"))


class _Deferring(importlib.abc.MetaPathFinder):
    """Find a `DEFERRED` module as the path finder does, its loader wrapped to run the module on first use."""

    def find_spec(self, name, path, target=None):
        if name not in DEFERRED:
            return None
        spec = importlib.machinery.PathFinder.find_spec(name, path, target)
        if spec is not None and spec.loader is not None:
            spec.loader = importlib.util.LazyLoader(spec.loader)
        return spec


def defer() -> None:
    """Defer the `DEFERRED` modules not imported yet (once a process: a second call changes nothing)."""
    if not any(isinstance(finder, _Deferring) for finder in sys.meta_path):
        sys.meta_path.insert(0, _Deferring())
