"""The examples in the solvers' docstrings run and give what they show."""

import doctest
import importlib
import pkgutil

import pytest

import solvers

MODULES = ["solvers"] + [f"solvers.{m.name}" for m in pkgutil.iter_modules(solvers.__path__)]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_hold(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0
