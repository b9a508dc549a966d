"""``netc batch PATH... --out DIR``: analyse many netlists in parallel, one JSON result each, plus a summary."""

from __future__ import annotations

import os
import sys

from netc.console import UsageError

__all__ = ["SUMMARY", "EXAMPLES", "OUTPUT_ON_FAILURE", "add_arguments", "run"]

SUMMARY = "analyse folders of netlists in parallel: DIR/<path>.json for each, DIR/summary.json and .csv; resumable"
EXAMPLES = [
    "netc batch labs/ --out results",
    "netc batch 'labs/**/*.cir' --out results --analyses compile,tf,ac --jobs 4",
    "netc batch labs/ --out results --resume",
    'netc batch labs/ --out results --analyses ac,tran,noise --sweep "dec 20 1 1meg" --tstop 5m',
    "netc batch labs/ --out results --scheduler tcp://10.0.0.5:8786",
]

#: the one-line summary is printed whether or not every netlist succeeded
OUTPUT_ON_FAILURE = True

STATUS_HELP = """\
each result is {"netlist", "status", "diagnostics", "<analysis>": {...}, ...}; its status is
"error" when the netlist is rejected, every requested analysis failed or its worker
died, else "ok" (an analysis that failed holds {"error": [diagnostics]});
exit status 0 when every netlist is ok, 1 when any is not, 2 on misuse"""


def add_arguments(parser) -> None:
    from netc.results import ANALYSES

    parser.epilog = f"{STATUS_HELP}\n\n{parser.epilog}"
    parser.add_argument(
        "paths",
        nargs="+",
        metavar="PATH",
        help="netlist files, folders (searched recursively for .cir .sp .net .spice, any case) or quoted globs",
    )
    parser.add_argument("--out", required=True, metavar="DIR", help="folder for the results (created when missing)")
    parser.add_argument("--jobs", type=int, metavar="N", help="worker processes (default: one per CPU)")
    parser.add_argument(
        "--analyses",
        default="compile,tf",
        metavar="LIST",
        help=f"comma-separated, from {','.join(ANALYSES)} (default: compile,tf); ac, tran, dc, noise and sens use "
        "the netlist's .ac, .tran, .dc, .noise and .sens lines (ac, tran and dc add their .meas results)",
    )
    parser.add_argument(
        "--sweep",
        metavar='"KIND POINTS FSTART FSTOP"',
        help='the frequency sweep of ac and noise, e.g. "dec 20 1 1e6", in place of each netlist\'s .ac line '
        "(and of its .noise line's sweep), so ac also runs on netlists without one",
    )
    parser.add_argument(
        "--tstop",
        metavar="T",
        help="the stop time [s] of tran in place of each .tran line's, so tran also runs on netlists without one "
        "(their time step: --tstep, else TSTOP/1000)",
    )
    parser.add_argument("--tstep", metavar="T", help="the time step [s] of tran, in place of each .tran line's")
    parser.add_argument(
        "--resume",
        action="store_true",
        help="keep the results whose netlist and the files it read (.include, .lib) are unchanged; redo the rest "
        "(and any whose worker died) and rewrite the summary",
    )
    parser.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run on the Dask cluster at tcp://HOST:PORT (needs netc[dask]; the workers must see the same files)",
    )
    sandbox = parser.add_mutually_exclusive_group()
    sandbox.add_argument(
        "--sandbox",
        metavar="DIR",
        help=".include and .lib may read only inside DIR (default: inside the folder each PATH names, or a file's own folder)",
    )
    sandbox.add_argument("--no-sandbox", action="store_true", help=".include and .lib may read any file")


def _analyses(text: str) -> tuple[str, ...]:
    from netc.results import ANALYSES

    names = tuple(name.strip().lower() for name in text.split(",") if name.strip())
    unknown = [name for name in names if name not in ANALYSES]
    if unknown or not names:
        raise UsageError(f"--analyses {text!r}: choose from {','.join(ANALYSES)}")
    return tuple(dict.fromkeys(names))


def run(args, out) -> int:
    analyses = _analyses(args.analyses)
    if args.jobs is not None and args.jobs < 1:
        raise UsageError("--jobs must be at least 1")
    if args.jobs is not None and args.scheduler:
        raise UsageError("--jobs is for local workers: with --scheduler the cluster's workers run the netlists")
    # small dense algebra in each worker: BLAS threads only contend (set before the workers load numpy)
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    from netc.batch import BatchError, run_batch

    sandbox = False if args.no_sandbox else args.sandbox or True
    options = _options(args)
    try:
        summary = run_batch(
            args.paths,
            args.out,
            analyses=analyses,
            jobs=args.jobs,
            scheduler=args.scheduler,
            resume=args.resume,
            sandbox=sandbox,
            options=options,
            progress=sys.stderr,
        )
    except BatchError as exc:
        raise UsageError(str(exc)) from None
    except OSError as exc:
        print(f"netc batch: error: {exc}", file=sys.stderr)
        return 1
    rate = f", {summary.rate:.3g}/s" if summary.rate is not None else ""
    reused = f", {summary.reused} reused" if summary.reused else ""
    out.write(
        f"{len(summary.rows)} netlists: {summary.ok} ok, {summary.error} error{reused} "
        f"in {summary.seconds:.1f} s{rate}; summary in {os.path.join(args.out, 'summary.json')}\n"
    )
    if summary.stale:
        print(f"netc batch: warning: {_stale(summary.stale)}", file=sys.stderr)
    return 0 if summary.error == 0 else 1


def _stale(stale: list[dict]) -> str:
    """The warning about the results of deleted netlists: how many, and the first few."""
    shown = ", ".join(entry["output"] for entry in stale[:3]) + (", ..." if len(stale) > 3 else "")
    return (f"{len(stale)} stale result{'s' if len(stale) > 1 else ''} of deleted netlists ({shown}): "
            "left in place, in no count; listed under \"stale\" in the summary")  # fmt: skip


def _options(args):
    """The ``--sweep``/``--tstep``/``--tstop`` of the command line, read as the single commands read them."""
    from netc.batch.options import Options

    from .ac import read_sweep
    from .tran import read_time

    sweep = read_sweep(args.sweep) if args.sweep else None
    return Options(sweep, read_time("--tstep", args.tstep), read_time("--tstop", args.tstop))
