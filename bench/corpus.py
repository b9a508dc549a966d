"""The corpus check: every public deck through netc and ngspice 39, one line per deck, then a summary.

    python bench/corpus.py                         # every deck of ../shared/corpus
    python bench/corpus.py --verbose               # with each deck's stages, errors and notes
    python bench/corpus.py ddd__ua741.sp 'caizj*'  # some decks (names or globs)
    python bench/corpus.py --corpus DIR --jobs 4 --timeout 120

Each line gives the deck's kind as ngspice reads it (linear, non-linear, or
``ngspice refuses``), what netc did (compiled, refused, crashed, timed out),
the worst error of each comparison with ngspice (op, AC, the model's
frequency response, the model's DC gain; tests/corpus/agreement.py defines
the error), netc's time, and the verdict of the contract the corpus tests
assert (tests/corpus/check.py). Exit status 0 when every deck meets it, 1
otherwise; this script prints what it finds and the tests hold the line.
"""

from __future__ import annotations

import argparse
import fnmatch
import os
import sys
import time
from pathlib import Path

# one BLAS thread per deck: the decks run in parallel (set before numpy is imported)
for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.corpus.check import SECONDS, violations  # noqa: E402
from tests.corpus.decks import corpus_folder, deck_paths  # noqa: E402
from tests.corpus.parallel import check_all, default_jobs  # noqa: E402
from tests.corpus.table import HEADER, details, line, summary  # noqa: E402
from tests.support import ngspice  # noqa: E402


def _selected(paths: list[Path], patterns: list[str]) -> list[Path]:
    if not patterns:
        return paths
    return [p for p in paths if any(fnmatch.fnmatch(p.name, pattern) for pattern in patterns)]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("decks", nargs="*", help="deck names or globs (default: every deck)")
    parser.add_argument("--corpus", type=Path, help="the corpus folder (default: ../shared/corpus)")
    parser.add_argument("--jobs", type=int, default=default_jobs(), help="decks at a time (default: %(default)s)")
    parser.add_argument(
        "--timeout", type=float, default=SECONDS, help="netc's processor seconds per deck (default: %(default)s)"
    )
    parser.add_argument("--verbose", action="store_true", help="each deck's stages, errors and notes")
    args = parser.parse_args(argv)
    folder = args.corpus or corpus_folder()
    if folder is None or not folder.is_dir():
        parser.exit(2, "bench/corpus.py: no corpus folder (../shared/corpus, or give --corpus)\n")
    if not ngspice.available():
        parser.exit(2, "bench/corpus.py: ngspice is not installed\n")
    paths = _selected(deck_paths(folder), args.decks)
    start, reports = time.perf_counter(), []
    for report in check_all(paths, jobs=args.jobs, netc_seconds=args.timeout):
        reports.append(report)
        if sys.stderr.isatty():
            print(f"\r{len(reports)}/{len(paths)} decks", end="", file=sys.stderr, flush=True)
    if sys.stderr.isatty():
        print(file=sys.stderr)
    reports.sort(key=lambda r: r.deck)
    print(f"corpus: {folder}  ({len(paths)} decks, {args.jobs} at a time)")
    print(HEADER)
    for report in reports:
        print(line(report))
        if args.verbose:
            print("\n".join(details(report)))
    print()
    print("\n".join(summary(reports)))
    print(f"wall time {time.perf_counter() - start:.1f} s")
    return 1 if any(violations(r) for r in reports) else 0


if __name__ == "__main__":
    sys.exit(main())
