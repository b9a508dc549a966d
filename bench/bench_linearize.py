"""The small-signal model of course transistor circuits: operating point, linearization and compiled model, timed.

Prints times and the load average; asserts nothing. Run:

    python bench/bench_linearize.py            # the course samples, 20 runs each
    python bench/bench_linearize.py --repeat 5

Target (issue 17): a course transistor circuit's operating point and
linearized model in at most 20 ms in-process: ``netc.compile(netc.parse(text))``
after the imports, which finds the operating point by Newton's method,
builds the small-signal circuit and compiles its state-space model; minimum,
median and maximum of ``--repeat`` runs after one warm-up. The columns
beside it split that time into the operating point (``netc.operating_point``)
and the rest (small-signal circuit and compilation).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import netc  # noqa: E402

COURSE = ["diode_bias", "ce_amplifier", "differential_pair", "mos_common_source", "cmos_two_stage_opamp",
          "jfet_source_follower"]  # fmt: skip


def timed(call, *, repeat: int) -> tuple[float, float, float]:
    """Minimum, median and maximum seconds of ``call()``, after one warm-up."""
    call()
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return min(times), statistics.median(times), max(times)


def _ms(times) -> str:
    return " / ".join(f"{1e3 * t:5.1f}" for t in times)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args(argv)
    warnings.simplefilter("ignore")
    print(f"load average {os.getloadavg()[0]:.2f}; times in ms (min / median / max of {args.repeat})")
    print(f"{'circuit':24s} {'states':>6s} {'op + model':>22s} {'op alone':>22s}")
    for name in COURSE:
        text = (ROOT / "samples" / "nonlinear" / f"{name}.cir").read_text()
        states = len(netc.compile(netc.parse(text)).states)
        whole = timed(lambda text=text: netc.compile(netc.parse(text)), repeat=args.repeat)
        op = timed(lambda text=text: netc.operating_point(netc.parse(text)), repeat=args.repeat)
        mark = "" if whole[1] <= 0.020 else "   (over 20 ms)"
        print(f"{name:24s} {states:6d} {_ms(whole):>22s} {_ms(op):>22s}{mark}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
