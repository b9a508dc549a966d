"""ngspice 39 as the reference for one device kind at many bias points, in one ``op``.

A deck holds one instance of the device per bias point, each with ideal
voltage sources of its own on every terminal, so ngspice needs no real
Newton solve and the instances do not interact. One ``op`` evaluates them
all (a fresh analysis per point would not do: ngspice 39 multiplies a
diode's area by its M again at every new analysis), and ``write`` appends
the asked device vectors (``@q7[gm]``, ...) to a binary rawfile, read back
as exact doubles. Many points are split into decks of 64, run side by side.

The device's own junction voltages are among the vectors to read
(``@d1[vd]``, ``@q1[vbe]``, ...): ngspice evaluates the device at those (its
last Newton iterate, which with series resistances differs from the final
node voltages by less than its tolerances), so the tests evaluate netc there too.
"""

from __future__ import annotations

import os
import re
import subprocess
import tempfile
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

__all__ = ["run_points", "parse_showmod", "unrecognized"]

_FAILURE = re.compile(r"^\s*error|singular matrix|aborted|no convergence|unrecognized parameter", re.I | re.M)
_CHUNK = 40  # vectors per write command
_POINTS_PER_DECK = 64  # ngspice looks each @device[vector] up by a linear search: small decks, run side by side


def run_points(
    element: str,
    terminals: Sequence[str],
    points: np.ndarray,
    vectors: Sequence[str],
    *,
    models: Sequence[str] = (),
    options: str = "",
    timeout: float = 120.0,
) -> dict[str, np.ndarray]:
    """ngspice's operating-point device vectors of one instance per bias point.

    Parameters
    ----------
    element : str
        The instance card with placeholders ``{n}`` (the point's number, from
        1) and one per terminal: ``"q{n} {c} {b} {e} {s} qm area=2"``.
    terminals : sequence of str
        The terminal placeholders, in the order of ``points``' columns.
    points : ndarray, shape (P, len(terminals))
        Terminal voltages [V] of each instance (ground is 0).
    vectors : sequence of str
        Device vector names without the instance (``"id"`` reads ``@d7[id]``).
    models : sequence of str
        The ``.model`` cards.
    options : str
        An ``.options`` line's settings (``temp=50``).

    Returns
    -------
    dict
        Vector name -> ndarray of shape (P,).
    """
    points = np.atleast_2d(np.asarray(points, dtype=float))
    chunks = [points[i : i + _POINTS_PER_DECK] for i in range(0, len(points), _POINTS_PER_DECK)]
    with ThreadPoolExecutor(max_workers=min(len(chunks), os.cpu_count() or 1)) as pool:
        parts = list(
            pool.map(lambda chunk: _run_deck(element, terminals, chunk, vectors, models, options, timeout), chunks)
        )
    return {vector: np.concatenate([part[vector] for part in parts]) for vector in vectors}


def _run_deck(element, terminals, points, vectors, models, options, timeout) -> dict[str, np.ndarray]:
    cards, names = [], []
    for row, values in enumerate(points, start=1):
        nodes = {terminal: f"{terminal}_{row}" for terminal in terminals}
        cards += [f"v{t}_{row} {nodes[t]} 0 {value:.17g}" for t, value in zip(terminals, values)]
        cards.append(element.format(n=row, **nodes))
        names.append(cards[-1].split()[0].lower())
    wanted = [f"@{name}[{vector}]" for name in names for vector in vectors]
    with tempfile.TemporaryDirectory(prefix="netc-devices-") as tmp:
        raw = Path(tmp) / "out.raw"
        writes = [f"write {raw} {' '.join(wanted[i : i + _CHUNK])}" for i in range(0, len(wanted), _CHUNK)]
        control = [".control", "set filetype=binary", "set appendwrite", "op", *writes, "quit", ".endc"]
        deck = ["device bias points", *cards, *models, *([f".options {options}"] if options else []), *control, ".end"]
        (Path(tmp) / "deck.cir").write_text("\n".join(deck) + "\n")
        result = _ngspice(Path(tmp) / "deck.cir", timeout)
        found = {k: v for plot in (_read(raw.read_bytes()) if raw.exists() else []) for k, v in plot.items()}
    missing = [w for w in wanted if w not in found]
    if missing:
        raise RuntimeError(f"ngspice wrote no {missing[:5]}...:\n{result.stderr[-3000:]}")
    return {vector: np.array([found[f"@{name}[{vector}]"] for name in names]) for vector in vectors}


def parse_showmod(cards: Sequence[str], instance: str, *, options: str = "") -> dict[str, str]:
    """ngspice's ``showmod`` of an instance's model: parameter name (lower case) -> printed value."""
    with tempfile.TemporaryDirectory(prefix="netc-devices-") as tmp:
        deck = ["showmod", *cards, *([f".options {options}"] if options else [])]
        deck += [".control", "op", f"showmod {instance}", "quit", ".endc", ".end"]
        (Path(tmp) / "deck.cir").write_text("\n".join(deck) + "\n")
        result = _ngspice(Path(tmp) / "deck.cir", 60.0)
    table = {}
    for line in result.stdout.splitlines():
        fields = line.split()
        if len(fields) == 2 and fields[0] not in ("model", "device"):
            table[fields[0].lower()] = fields[1]
    return table


def _ngspice(deck: Path, timeout: float) -> subprocess.CompletedProcess:
    result = subprocess.run(
        ["ngspice", "-b", str(deck)],
        cwd=deck.parent,
        env={**os.environ, "HOME": str(deck.parent)},
        stdin=subprocess.DEVNULL,
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    if result.returncode != 0 or _FAILURE.search(result.stderr) or _FAILURE.search(result.stdout):
        raise RuntimeError(f"ngspice failed:\n{result.stdout[-2000:]}\n{result.stderr[-3000:]}")
    return result


def _read(data: bytes) -> list[dict[str, float]]:
    """The plots of a binary rawfile of one-point analyses: vector name -> value (``i(...)``/``v(...)`` unwrapped)."""
    plots, position, marker = [], 0, b"Binary:\n"
    while position < len(data):
        start = data.index(marker, position) + len(marker)
        header = data[position:start].decode("latin-1")
        names = [line.split()[1].lower() for line in header.splitlines() if line.startswith("\t")]
        points = int(re.search(r"No\. Points:\s*(\d+)", header).group(1))
        values = np.frombuffer(data, "<f8", count=points * len(names), offset=start)
        plots.append({re.sub(r"^[iv]\((@.*)\)$", r"\1", n): float(v) for n, v in zip(names, values)})
        position = start + values.nbytes
    return plots


def unrecognized(cards: Sequence[str]) -> set[str]:
    """The model parameter names ngspice reports as unrecognized for these cards (lower case)."""
    with tempfile.TemporaryDirectory(prefix="netc-devices-") as tmp:
        deck = ["names", *cards, ".control", "op", "quit", ".endc", ".end"]
        (Path(tmp) / "deck.cir").write_text("\n".join(deck) + "\n")
        result = subprocess.run(
            ["ngspice", "-b", str(Path(tmp) / "deck.cir")],
            cwd=tmp,
            env={**os.environ, "HOME": tmp},
            stdin=subprocess.DEVNULL,
            capture_output=True,
            text=True,
            timeout=60,
        )
    return set(re.findall(r"unrecognized parameter \((\w+)\)", result.stdout + result.stderr, re.I))
