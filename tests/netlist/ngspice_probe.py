"""Ask ngspice 39 what it builds: device parameters and operating-point voltages of a deck.

``device_values(cards, queries)`` runs ``ngspice -b`` on a deck made of a
title, ``cards`` and a ``.control`` block that runs ``op`` and prints each
query (``@r1[resistance]``, ``v(2)``...), and returns the printed numbers
(7 significant digits). Tests that use it are marked ``ngspice`` and skip
when ngspice is not installed.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile

import pytest

__all__ = ["needs_ngspice", "device_values"]

needs_ngspice = pytest.mark.skipif(shutil.which("ngspice") is None, reason="ngspice is not installed")

_LINE = re.compile(r"^(\S+) = ([-+0-9.eE]+)", re.MULTILINE)


def device_values(cards: str, queries: list[str], *, title: str = "netc probe") -> dict[str, float]:
    """The values ngspice prints for ``queries`` after an operating point of ``cards``."""
    deck = f"{title}\n{cards}\n.control\nop\nprint {' '.join(queries)}\n.endc\n.end\n"
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "deck.cir")
        with open(path, "w", encoding="utf-8") as handle:
            handle.write(deck)
        run = subprocess.run(["ngspice", "-b", path], capture_output=True, text=True, timeout=60,
                             cwd=folder, env={**os.environ, "HOME": folder})  # fmt: skip
    found = {name.lower(): float(value) for name, value in _LINE.findall(run.stdout)}
    missing = [q for q in queries if q.lower() not in found]
    if missing:
        raise AssertionError(f"ngspice printed no value for {missing}:\n{run.stdout}\n{run.stderr}")
    return {q: found[q.lower()] for q in queries}
