"""Every docstring example of the installed ``netc`` package runs and prints what it shows.

The modules are found by walking the package as Python imports it (the
repository's ``netlist/``, ``compiler/`` and ``solvers/`` folders are
``netc.netlist``, ``netc.compiler`` and ``netc.solvers``), so each example
runs against the one copy of each module the rest of the suite uses.
"""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import netc
import netc.compiler
import netc.netlist
import netc.solvers

# walked stage by stage: an editable install maps each stage's folder on its own
_PACKAGES = (netc, netc.netlist, netc.compiler, netc.solvers)
MODULES = sorted(
    {p.__name__ for p in _PACKAGES}
    | {info.name for p in _PACKAGES for info in pkgutil.walk_packages(p.__path__, p.__name__ + ".")}
    - {"netc.__main__"}  # runs the command line when imported
)
FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def test_every_stage_is_walked():
    for stage in ("netc.netlist.frontend", "netc.compiler.mna.stamps", "netc.solvers.transient", "netc.cli"):
        assert stage in MODULES


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    finder = doctest.DocTestFinder(exclude_empty=True)
    runner = doctest.DocTestRunner(optionflags=FLAGS)
    for test in finder.find(module, name):
        runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"
