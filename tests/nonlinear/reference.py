"""ngspice 39's operating point of a non-linear deck, node voltages and device vectors, read exactly from its rawfile.

The deck's own analyses and control blocks are dropped; ngspice runs ``op``
at tight tolerances by default (``reltol=1e-9 vntol=1e-12 abstol=1e-15``,
what DESIGN.md compares netc's answer with) and ``write``\\ s a binary
rawfile, read back as doubles. Vectors are ngspice's names in lower case
(``v(out)``, ``@q1[ic]``); a vector of a device inside a subcircuit is
``@q.x1.q1[ic]`` in ngspice. Nothing here imports netc.
"""

from __future__ import annotations

import os
import re
import subprocess
import tempfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np

__all__ = ["NgspiceFailed", "TIGHT", "operating_point"]

TIGHT = ".options reltol=1e-9 vntol=1e-12 abstol=1e-15"
_DROPPED = re.compile(
    r"^\s*\.(op|ac|tran|dc|tf|noise|pz|sens|disto|four|fourier|print|plot|probe|save|meas|measure|width|end)\b", re.I
)
_FAILURE = re.compile(r"^\s*error|singular matrix|aborted|timestep too small|simulation interrupted", re.I | re.M)


class NgspiceFailed(RuntimeError):
    """ngspice did not produce an operating point; carries its output."""


def _cards(text: str) -> list[str]:
    """The deck's lines without its analyses, outputs, control blocks and ``.end``."""
    kept, control = [], False
    for line in text.splitlines()[1:]:
        word = line.strip().split()[0].lower() if line.strip() else ""
        if word in (".control", ".endc"):
            control = word == ".control"
            continue
        if control or _DROPPED.match(line):
            continue
        kept.append(line)
    return kept


def _rawfile(data: bytes) -> dict[str, float]:
    header, _, body = data.partition(b"Binary:\n")
    names, variables = [], False
    for line in header.decode("latin-1").splitlines():
        if variables and line.startswith(("\t", " ")):
            names.append(line.split()[1].lower())
        elif line.startswith("Variables:"):
            variables = True
        elif variables:
            variables = False
    values = np.frombuffer(body, "<f8", count=len(names))
    # a device vector that is a current or a voltage is written i(@q1[ic]) or v(@...): keep its own name
    names = [name[2:-1] if re.fullmatch(r"[iv]\(@.*\)", name) else name for name in names]
    return dict(zip(names, values.tolist()))


def operating_point(text: str, vectors: Sequence[str] = (), *, options: str | None = TIGHT, cwd: str | None = None,
                    timeout: float = 120.0) -> dict[str, float]:  # fmt: skip
    """ngspice's ``op`` of the deck ``text``: every node voltage and branch current, and ``vectors`` (``@d1[id]``).

    Raises
    ------
    NgspiceFailed
        When ngspice reports an error or a singular matrix, or writes no results.
    """
    with tempfile.TemporaryDirectory(prefix="netc-op-") as tmp:
        raw = Path(tmp) / "op.raw"
        control = [
            ".control",
            "set filetype=binary",
            f"save all {' '.join(vectors)}",
            "op",
            f"write {raw}",
            "quit",
            ".endc",
        ]
        deck = [text.splitlines()[0], *_cards(text), *([options] if options else []), *control, ".end"]
        path = Path(tmp) / "deck.cir"
        path.write_text("\n".join(deck) + "\n")
        result = subprocess.run(["ngspice", "-b", str(path)], cwd=cwd or tmp, env={**os.environ, "HOME": tmp},
                                stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=timeout)  # fmt: skip
        if result.returncode != 0 or _FAILURE.search(result.stderr) or not raw.exists():
            raise NgspiceFailed(f"ngspice failed:\n{result.stdout[-2000:]}\n{result.stderr[-2000:]}")
        return _rawfile(raw.read_bytes())
