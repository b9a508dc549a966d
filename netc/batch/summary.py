"""The summary of a batch: one row per netlist (`COLUMNS`), the counts, ``summary.json`` and ``summary.csv``.

A row says what a reader scanning a class's or a lab's netlists wants first:
the title and order (from ``compile``), the poles, DC gains and stability
(from ``tf``: the distinct poles of all its transfer functions, each H(0) as
``OUTPUT/INPUT=value``, ``inf`` for a pole at s = 0; the stability of the
model's modes, the eigenvalues of ``compile``'s A, else of those poles), the
number of the netlist's warnings and the first error. A column whose analysis was not run
(or failed) is empty. Text from a netlist (its name, title, messages) has
its control characters written as ``\\xNN``, so no raw byte of a netlist
reaches a terminal or a spreadsheet through the summary.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import re
from collections.abc import Sequence

__all__ = ["COLUMNS", "Summary", "row", "summary_csv"]

#: summary.csv's columns, the keys of every summary row
COLUMNS = ("netlist", "status", "output", "error", "seconds", "failed", "title", "order", "poles", "dc_gain",
           "stability", "warnings")  # fmt: skip

#: the C0 and C1 control characters (and DEL), which a summary writes as ``\xNN``
_CONTROL = re.compile("[\x00-\x1f\x7f-\x9f]")


@dataclasses.dataclass(frozen=True)
class Summary:
    """A finished batch: one row per netlist in `COLUMNS`, the counts, and how many results were reused.

    ``seconds`` is the whole run; ``analysing`` the part spent analysing the
    netlists whose results were not reused (the rate is theirs, `rate`);
    ``stale`` the results of netlists deleted since they were written
    (`netc.batch.stale`), which are in no row or count.
    """

    rows: list[dict]
    reused: int
    seconds: float
    analysing: float = 0.0
    stale: list[dict] = dataclasses.field(default_factory=list)

    @property
    def analysed(self) -> int:
        """The netlists this run analysed (not reused)."""
        return len(self.rows) - self.reused

    @property
    def rate(self) -> float | None:
        """Netlists analysed per second of analysing them; None when none was, or too fast to time."""
        return self.analysed / self.analysing if self.analysed and self.analysing > 0 else None

    @property
    def ok(self) -> int:
        return sum(row["status"] == "ok" for row in self.rows)

    @property
    def error(self) -> int:
        return len(self.rows) - self.ok

    def to_json(self, analyses: Sequence[str]) -> dict:
        """``summary.json``: counts at the top level (``rate``: netlists analysed per second), the stale results, the rows."""
        return {"ok": self.ok, "error": self.error, "total": len(self.rows), "reused": self.reused,
                "analyses": list(analyses), "seconds": round(self.seconds, 3),
                "rate": None if self.rate is None else round(self.rate, 3), "stale": self.stale,
                "netlists": self.rows}  # fmt: skip


def row(document: dict, output: str) -> dict:
    """The summary row of a result document (`COLUMNS`)."""
    failed = [name for name in document["analyses"] if set(document.get(name) or ()) == {"error"}]
    errors = [d for d in document["diagnostics"] if d["severity"] == "error"]
    errors += [d for name in failed for d in document[name]["error"]]
    message = errors[0]["message"] if errors and document["status"] == "error" else None
    compiled = _result(document, "compile")
    functions = (_result(document, "tf") or {}).get("transfer_functions")
    warnings = sum(d["severity"] == "warning" for d in document["diagnostics"])
    return {"netlist": sanitized(document["netlist"]), "status": document["status"], "output": output,
            "error": sanitized(message), "seconds": document["seconds"], "failed": failed,
            "title": sanitized(compiled["title"]) if compiled else None,
            "order": len(compiled["states"]) if compiled else None,
            **_dynamics(compiled, functions), "warnings": warnings}  # fmt: skip


def sanitized(text: str | None) -> str | None:
    r"""``text`` with each control character written ``\xNN``: ``"a\x1b[2Jb"`` -> ``"a\\x1b[2Jb"``."""
    return None if text is None else _CONTROL.sub(lambda m: f"\\x{ord(m.group()):02x}", text)


def _result(document: dict, name: str) -> dict | None:
    """The JSON of analysis ``name`` when it ran and did not fail."""
    result = document.get(name)
    return result if result and set(result) != {"error"} else None


def _dynamics(compiled: dict | None, functions: list | None) -> dict:
    """``poles``, ``dc_gain`` and ``stability`` of the row (None where ``tf`` gave nothing)."""
    import numpy as np

    from netc.compiler.lti.transfer import TransferFunction
    from netc.compiler.report import complex_number, number

    if not functions:
        return {"poles": None, "dc_gain": None, "stability": None}
    poles = [complex(re, im) for h in functions for re, im in h["poles"]]
    shown = " ".join(dict.fromkeys(complex_number(p) for p in poles))
    gains = []
    for h in functions:
        num, den = h["num"], h["den"]
        gains.append(number(num[-1] / den[-1]) if den[-1] != 0 else "inf")
    dc_gain = gains[0] if len(functions) == 1 else "; ".join(
        f"{h['output']}/{h['input']}={g}" for h, g in zip(functions, gains))  # fmt: skip
    modes = poles
    if compiled and compiled["states"] and isinstance(compiled["A"], list):
        modes = list(np.linalg.eigvals(np.asarray(compiled["A"], dtype=float)))
    stability = TransferFunction([], poles, 1.0, modes=modes).stability()["asymptotic"]
    return {"poles": shown, "dc_gain": dc_gain, "stability": stability}


def summary_csv(rows: list[dict]) -> str:
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows({**entry, "failed": " ".join(entry["failed"])} for entry in rows)
    return text.getvalue()
