"""The summary of a batch: one row per netlist (`COLUMNS`), the counts, ``summary.json`` and ``summary.csv``."""

from __future__ import annotations

import csv
import dataclasses
import io
from collections.abc import Sequence

__all__ = ["COLUMNS", "Summary", "row", "summary_csv"]

#: summary.csv's columns, the keys of every summary row
COLUMNS = ("netlist", "status", "output", "error", "seconds", "failed")


@dataclasses.dataclass(frozen=True)
class Summary:
    """A finished batch: one row per netlist in `COLUMNS`, the counts, and how many results were reused."""

    rows: list[dict]
    reused: int
    seconds: float

    @property
    def ok(self) -> int:
        return sum(row["status"] == "ok" for row in self.rows)

    @property
    def error(self) -> int:
        return len(self.rows) - self.ok

    def to_json(self, analyses: Sequence[str]) -> dict:
        """``summary.json``: counts at the top level, then the rows."""
        return {"ok": self.ok, "error": self.error, "total": len(self.rows), "reused": self.reused,
                "analyses": list(analyses), "seconds": round(self.seconds, 3), "netlists": self.rows}  # fmt: skip


def row(document: dict, output: str) -> dict:
    """The summary row of a result document (`COLUMNS`)."""
    failed = [name for name in document["analyses"] if set(document.get(name) or ()) == {"error"}]
    errors = [d for d in document["diagnostics"] if d["severity"] == "error"]
    errors += [d for name in failed for d in document[name]["error"]]
    message = errors[0]["message"] if errors and document["status"] == "error" else None
    return {"netlist": document["netlist"], "status": document["status"], "output": output,
            "error": message, "seconds": document["seconds"], "failed": failed}  # fmt: skip


def summary_csv(rows: list[dict]) -> str:
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows({**entry, "failed": " ".join(entry["failed"])} for entry in rows)
    return text.getvalue()
