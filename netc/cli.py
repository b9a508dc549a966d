"""The ``netc`` command: a thin shell over the library, one module per command.

Each module in ``netc.commands`` defines ``SUMMARY``, ``EXAMPLES``,
``add_arguments(parser)`` and ``run(args, out) -> int`` (text for standard
output goes to ``out``, which is written only when the command succeeds,
unless the module sets ``OUTPUT_ON_FAILURE``); this module builds
the parser, prints diagnostics to standard error and maps errors to the exit
codes of DESIGN.md (0 done, 1 netlist or circuit rejected, 2 misuse; see
`netc.console`, which the commands import instead of this module). A reader
that stops reading early (``netc ... | head``) is not an error: the rest of
the output is dropped and the status stays. Heavy imports (numpy, scipy)
happen inside ``run``, so ``--help`` stays fast, and a run imports and
builds only its own command's parser (`build_parser`). ``netc`` and ``python -m
netc`` both call `main`.
"""

from __future__ import annotations

import argparse
import gc
import importlib
import io
import os
import sys
import traceback
import warnings

from . import unused_numpy
from .console import DONE, INTERRUPTED, MISUSE, REJECTED, UsageError, print_argument_error, print_diagnostics

__all__ = ["main", "build_parser", "COMMANDS"]

#: command name -> module in netc.commands, in the order ``--help`` lists them
COMMANDS = {
    "check": "check",
    "compile": "compile",
    "tf": "tf",
    "impedance": "impedance",
    "twoport": "twoport",
    "thevenin": "thevenin",
    "op": "op",
    "ac": "ac",
    "tran": "tran",
    "dc": "dc",
    "noise": "noise",
    "sens": "sens",
    "discretize": "discretize",
    "ode": "ode",
    "realize": "realize",
    "reduce": "reduce",
    "batch": "batch",
}

EPILOG = """\
examples:
  netc check samples/course_first_order_step_rc.cir
  netc compile samples/course_series_rlc_ic_vc.cir --format json
  netc tf samples/course_series_rlc_ic_vc.cir --output "v(3)"
  netc ac samples/course_first_order_step_rc.cir --sweep "dec 20 1 1e6"
  cat samples/course_first_order_step_rc.cir | netc op -

exit status: 0 done, 1 the netlist or circuit was rejected, 2 command-line misuse
"""


def _available_commands(names):
    for name in names:
        module = COMMANDS[name]
        try:
            yield name, importlib.import_module(f"netc.commands.{module}")
        except ModuleNotFoundError as exc:
            if exc.name != f"netc.commands.{module}":
                raise


def build_parser(*, command: str | None = None) -> argparse.ArgumentParser:
    """The ``netc`` parser; with ``command``, only that command's (the only command module imported).

    A run of one command needs only its own sub-parser: importing the other
    command modules and building their options would be start-up spent on
    nothing. ``--help``, an unknown command and a missing one get the parser
    of every command, so that their messages list them all.
    """
    from . import __version__

    parser = argparse.ArgumentParser(
        prog="netc",
        description="Compile SPICE netlists of linear circuits into state-space models, "
        "transfer functions and responses.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"netc {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name, module in _available_commands(COMMANDS if command is None else [command]):
        command = sub.add_parser(
            name,
            help=module.SUMMARY,
            description=module.SUMMARY,
            epilog="examples:\n" + "\n".join(f"  {line}" for line in module.EXAMPLES),
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        module.add_arguments(command)
        command.set_defaults(_module=module, _parser=command)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    unused_numpy.defer()  # before SciPy is imported: numpy's submodules it only looks at are not run
    # netc's dense algebra is small or banded: on a busy machine BLAS threads only contend
    # with each other (an eigenvalue problem of size 500 ran 20 times slower). A user's setting wins.
    for variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(variable, "1")
    # A command builds many small objects and frees them at exit: collecting
    # rarely saves about a third of the time on large netlists.
    thresholds = gc.get_threshold()
    gc.set_threshold(200_000, 50, 100)
    try:
        return _main(argv)
    finally:
        gc.set_threshold(*thresholds)


def _main(argv: list[str] | None) -> int:
    given = sys.argv[1:] if argv is None else argv
    parser = build_parser(command=given[0] if given and given[0] in COMMANDS else None)
    args, unknown = parser.parse_known_args(argv)
    if unknown:  # said by the command's own parser, with its usage line, like every other misuse of it
        args._parser.error(f"unrecognized arguments: {' '.join(unknown)}")
    out = io.StringIO()
    try:
        with warnings.catch_warnings():  # the commands print netc's warnings as diagnostics themselves
            from .warning import NetcWarning

            warnings.simplefilter("ignore", NetcWarning)
            status = args._module.run(args, out)
    except KeyboardInterrupt:
        print("netc: interrupted", file=sys.stderr)
        return INTERRUPTED
    except BrokenPipeError:
        _drop_standard_output()
        return DONE
    except Exception as exc:  # noqa: BLE001 - the CLI never shows a traceback for bad input
        from netc.netlist.diagnostics import NetcError

        from .arguments import ArgumentError

        if isinstance(exc, ArgumentError):
            print_argument_error(exc, _given_as(args._parser, args, exc.value))
            return REJECTED
        if isinstance(exc, NetcError):
            print_diagnostics(exc.diagnostics)
            return REJECTED
        if isinstance(exc, UsageError):
            parser.exit(MISUSE, f"netc {args.command}: error: {exc}\n")
        print(f"netc: internal error: {type(exc).__name__}: {exc}", file=sys.stderr)
        if os.environ.get("NETC_DEBUG"):
            traceback.print_exc()
        else:
            print("    (set NETC_DEBUG=1 to see the traceback, and please report it)", file=sys.stderr)
        return REJECTED
    if status == DONE or getattr(args._module, "OUTPUT_ON_FAILURE", False):
        try:
            sys.stdout.write(out.getvalue())
            sys.stdout.flush()
        except BrokenPipeError:
            _drop_standard_output()
    return status


def _given_as(parser, args, value: str) -> str | None:
    """The option (``--output``) or positional (``NODE``) that was given ``value`` on this command line."""
    for action in parser._actions:
        given = getattr(args, action.dest, None)
        values = given if isinstance(given, (list, tuple)) else [given]
        if any(v is not None and str(v).lower() == str(value).lower() for v in values):
            if action.option_strings:
                return action.option_strings[0]
            return action.metavar if isinstance(action.metavar, str) else action.dest.upper()
    return None


def _drop_standard_output() -> None:
    """The reader of standard output has gone: send what is still buffered nowhere, so exit does not fail on it."""
    try:
        descriptor = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # not a real file (a test's capture): nothing is buffered for exit
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, descriptor)
    os.close(devnull)
