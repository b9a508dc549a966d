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
and the rest (small-signal circuit and compilation). The last column is
the process's CPU time of the whole (minimum and median): on a machine
whose cores other processes share, the wall-clock times measure the load
as much as netc, the CPU time what netc costs.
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


def timed(call, *, repeat: int, clock=time.perf_counter) -> tuple[float, float, float]:
    """Minimum, median and maximum seconds of ``call()`` on ``clock``, after one warm-up."""
    call()
    times = []
    for _ in range(repeat):
        start = clock()
        call()
        times.append(clock() - start)
    return min(times), statistics.median(times), max(times)


def _ms(times) -> str:
    return " / ".join(f"{1e3 * t:5.1f}" for t in times)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args(argv)
    warnings.simplefilter("ignore")
    print(f"load average {os.getloadavg()[0]:.2f}; times in ms (min / median / max of {args.repeat})")
    print(f"{'circuit':24s} {'states':>6s} {'op + model':>22s} {'op alone':>22s} {'op + model, CPU':>16s}")
    for name in COURSE:
        text = (ROOT / "samples" / "nonlinear" / f"{name}.cir").read_text()
        states = len(netc.compile(netc.parse(text)).states)
        whole = timed(lambda text=text: netc.compile(netc.parse(text)), repeat=args.repeat)
        op = timed(lambda text=text: netc.operating_point(netc.parse(text)), repeat=args.repeat)
        cpu = timed(lambda text=text: netc.compile(netc.parse(text)), repeat=args.repeat, clock=time.process_time)
        mark = "" if whole[1] <= 0.020 else "   (over 20 ms)"
        print(f"{name:24s} {states:6d} {_ms(whole):>22s} {_ms(op):>22s} {_ms(cpu[:2]):>16s}{mark}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
