"""Where the public corpus is, and its decks in the order the check runs them."""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["ROOT", "corpus_folder", "deck_paths"]

#: the repository's root folder
ROOT = Path(__file__).resolve().parents[2]

#: netlist suffixes of the corpus (SOURCES.md and any other file are not decks)
SUFFIXES = (".cir", ".sp", ".ckt", ".sch", ".net", ".spice")


def corpus_folder() -> Path | None:
    """The corpus folder, or None when there is none.

    ``NETC_CORPUS`` names it when set (an empty value turns the check off);
    otherwise it is ``shared/corpus`` beside the repository's root, or beside
    one of its parent folders (a worktree in ``/work/wt/NAME`` finds
    ``/work/shared/corpus`` as ``/work/main`` finds ``../shared/corpus``).
    """
    if "NETC_CORPUS" in os.environ:
        given = os.environ["NETC_CORPUS"]
        return Path(given) if given and Path(given).is_dir() else None
    for folder in ROOT.parents:
        candidate = folder / "shared" / "corpus"
        if candidate.is_dir():
            return candidate
    return None


def deck_paths(folder: Path | None = None) -> list[Path]:
    """Every deck of the corpus by name, or [] when there is no corpus."""
    folder = corpus_folder() if folder is None else folder
    if folder is None:
        return []
    return sorted(p for p in folder.iterdir() if p.is_file() and p.suffix.lower() in SUFFIXES)
