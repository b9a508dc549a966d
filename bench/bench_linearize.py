"""The small-signal model of course transistor circuits: operating point, linearization and compiled model, timed.

Prints times and the load average; asserts nothing. Run:

    python bench/bench_linearize.py            # the course samples, 20 runs each
    python bench/bench_linearize.py --repeat 5
    python bench/bench_linearize.py --phases   # also each step's CPU time, circuit by circuit

Target (issue 17): a course transistor circuit's operating point and
linearized model in at most 20 ms in-process: ``netc.compile(netc.parse(text))``
after the imports, which finds the operating point by Newton's method,
builds the small-signal circuit and compiles its state-space model; minimum,
median and maximum of ``--repeat`` runs after one warm-up. The columns
beside it split that time into the operating point (``netc.operating_point``)
and the rest (small-signal circuit and compilation). The last column is
the process's CPU time of the whole (minimum and median): on a machine
whose cores other processes share, the wall-clock times measure the load
as much as netc, the CPU time what netc costs. ``--phases`` splits that CPU
time into its steps: parsing, the non-linear system, the operating point
(its strategy, Newton iterations and time per iteration), the small-signal
circuit and the compilation of its model.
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


def phases(text: str, *, repeat: int) -> str:
    """Each step of ``netc.compile(netc.parse(text))``, its minimum CPU time over ``repeat`` runs, as one line."""
    from netc.compiler import Compilation
    from netc.compiler.linearize import linearization_at
    from netc.compiler.nonlinear import build_system
    from netc.solvers.newton import operating_point

    circuit = netc.parse(text)
    point = operating_point(build_system(circuit))
    system = build_system(circuit)
    held = linearization_at(system, point)
    steps = {
        "parse": lambda: netc.parse(text),
        "system": lambda: build_system(circuit),
        "op": lambda: operating_point(build_system(circuit)),
        "small-signal": lambda: linearization_at(system, point),
        "compile": lambda: netc.compile(Compilation(held.circuit, linearization=held)),
    }
    cpu = {name: timed(step, repeat=repeat, clock=time.process_time)[0] for name, step in steps.items()}
    cpu["op"] -= cpu["system"]  # the operating point's own time, its system built afresh each run as netc does
    per = cpu["op"] / max(point.iterations, 1)
    return (" ".join(f"{name} {1e3 * seconds:5.2f}" for name, seconds in cpu.items())
            + f"  ({point.strategy}, {point.iterations} iterations, {1e6 * per:.0f} us each)")  # fmt: skip


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=20)
    parser.add_argument("--phases", action="store_true", help="also each step's CPU time, circuit by circuit")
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
    if args.phases:
        print(f"steps, minimum CPU time of {args.repeat} in ms; the op's per-iteration time includes its set-up")
        for name in COURSE:
            text = (ROOT / "samples" / "nonlinear" / f"{name}.cir").read_text()
            print(f"{name:24s} {phases(text, repeat=args.repeat)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
