"""What the ``netc`` command and its subcommands share: exit statuses, `UsageError`, diagnostics on standard error.

The CLI (`netc.cli`) and the commands (`netc.commands`) both import this
module and never each other, so that ``netc``, ``python -m netc`` and a test
calling ``netc.cli.main`` all see one `UsageError` class and give one exit
status for one mistake.
"""

from __future__ import annotations

import sys

__all__ = ["DONE", "REJECTED", "MISUSE", "INTERRUPTED", "UsageError", "print_diagnostics"]

#: exit status: the command did what was asked
DONE = 0
#: exit status: the netlist or circuit was rejected (diagnostics on standard error, nothing on standard output)
REJECTED = 1
#: exit status: command-line misuse (argparse's own status for a bad option)
MISUSE = 2
#: exit status: interrupted by Ctrl-C (128 + SIGINT, as a shell reports it)
INTERRUPTED = 130


class UsageError(Exception):
    """Command-line misuse found after parsing: the CLI prints ``netc COMMAND: error: MESSAGE`` and exits with `MISUSE`."""


def print_diagnostics(diagnostics, stream=None) -> None:
    """Write diagnostics to ``stream`` (standard error), one ``FILE:LINE:COL: severity: ...`` each."""
    stream = stream or sys.stderr
    for diagnostic in diagnostics:
        print(diagnostic.format(), file=stream)
