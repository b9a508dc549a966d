"""What the ``netc`` command and its subcommands share: exit statuses, `UsageError`, diagnostics on standard error.

The CLI (`netc.cli`) and the commands (`netc.commands`) both import this
module and never each other, so that ``netc``, ``python -m netc`` and a test
calling ``netc.cli.main`` all see one `UsageError` class and give one exit
status for one mistake.
"""

from __future__ import annotations

import sys

__all__ = ["DONE", "REJECTED", "MISUSE", "INTERRUPTED", "UsageError", "print_diagnostics", "print_argument_error"]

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


def print_argument_error(exc, option: str | None, stream=None) -> None:
    """An error about a command-line argument, at the argument: ``netc: --output v(9): there is no node '9'``.

    ``exc`` is a ``netc.ArgumentError``; ``option`` the option or positional
    that was given its value (None when the value came from elsewhere).
    """
    stream = stream or sys.stderr
    value = str(exc.value)
    for diagnostic in exc.diagnostics:
        message = diagnostic.message
        if message.startswith(f"{value}: "):
            message = message[len(value) + 2 :]
        where = f"{option} {value}" if option else value
        print(f"netc: {where}: {message}", file=stream)
        if diagnostic.hint:
            print(f"    hint: {diagnostic.hint}", file=stream)
