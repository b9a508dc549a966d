"""The examples in the front end's docstrings run and give what they show."""

import doctest
import importlib

import pytest

MODULES = ["netlist", "netlist.frontend", "netlist.values", "netlist.topology", "netlist.expressions"]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_hold(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0
