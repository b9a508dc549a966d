"""Run ``netc`` in-process as the shell would, and capture what it prints."""

from __future__ import annotations

import io
import sys

from netc.cli import main

__all__ = ["run"]


def run(capsys, *argv, stdin: str | None = None, monkeypatch=None) -> tuple[int, str, str]:
    """``netc ARGV...`` (paths may be ``Path``s) -> (exit status, stdout, stderr); ``stdin`` needs ``monkeypatch``."""
    if stdin is not None:
        monkeypatch.setattr(sys, "stdin", io.StringIO(stdin))
    status = main([str(a) for a in argv])
    captured = capsys.readouterr()
    return status, captured.out, captured.err
