"""Device tests: the worst disagreement with ngspice per device, card and vector, printed after the run."""

from __future__ import annotations

import pytest

_WORST = pytest.StashKey[dict]()


@pytest.fixture(scope="session")
def worst(request) -> dict:
    """(device, card, vector) -> largest relative error against ngspice seen in this run."""
    return request.config.stash.setdefault(_WORST, {})


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    table = config.stash.get(_WORST, {})
    if not table:
        return
    terminalreporter.section("worst relative error against ngspice 39, per device vector")
    for (device, card, vector), error in sorted(table.items()):
        terminalreporter.write_line(f"{device:6} {card:22} {vector:6} {error:9.2e}")
