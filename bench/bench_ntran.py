"""The non-linear transient: netc against ngspice, side by side in one run.

Prints times and the agreement; asserts nothing. Run:

    python bench/bench_ntran.py            # a 50-stage CMOS inverter chain and a 100-stage diode-RC ladder
    python bench/bench_ntran.py --quick    # 10 and 20 stages
    python bench/bench_ntran.py --python   # and the Newton iterations in Python, in the same run
    python bench/bench_ntran.py --python-steps   # and the step control in Python (the Newton compiled)
    python bench/bench_ntran.py --tight    # and netc at reltol 1e-6 against the tight reference
    python bench/bench_ntran.py --cpu      # and CPU seconds of both (steadier on a loaded machine)
    python bench/bench_ntran.py --more     # and a BJT amplifier driven into clipping (another shape)

Target (issue 18): each no slower than ngspice, aiming for twice as fast.
Measured (``--repeat 7 --cpu --more``, load 2.5, four jobs on two cores): CPU
seconds 0.058 against 0.051 (the chain), 0.021 against 0.018 (the ladder), 0.009
against 0.008 (the amplifier), 1.1 times ngspice's each; wall seconds,
ngspice's start-up included, 0.101 against 0.104 and 0.035 against 0.037: the
target reached in wall time, not in CPU time.
The line "ngspice its own analysis time" sets netc's in-process wall time
beside the "Total analysis time" ngspice's ``rusage all`` prints (its
operating point and transient, without its parse and start-up; netc's
includes its parse): a wall clock, as loaded as the machine, and coarse on
the short runs (the amplifier's reads 0.001 s to 0.009 s from one run to
the next), so a guide, not a measurement.
netc's time is in-process (``netc.parse`` and ``netc.transient``'s `simulate` after the
imports), ngspice's the whole process (``ngspice -b``, start-up included:
a few milliseconds), medians of ``--repeat`` runs; both at ngspice's default
tolerances and method (trap). The agreement is the largest difference of
the last stage's voltage on the ``tstep`` grid, relative to its full scale
(the tight run's range), against two references: ngspice at the same
defaults, and a tight ngspice run (trap, reltol 1e-6, vntol 1e-9, a step
bound of tstep / 100: `tests.support.ngspice.run_tran`), the one issue 18
judges by; the third column is ngspice's own defaults against the tight
run. At the defaults both simulators place the chain's steep edges some
picoseconds late, a few tenths of the full scale on the last stage of a long
chain, and about equally; ``--tight`` runs netc at reltol 1e-6 too, to show
that its run converges to the tight reference.
The first run of a process loads netc's compiled kernels from numba's
cache (compiled once per installation, on the first run after a change:
about a minute); the times are of the runs after it. The machine's load
(``os.getloadavg``, as ``uptime`` prints it) is printed before and after; on
a loaded machine the CPU seconds (``--cpu``: netc's ``time.process_time``,
ngspice's ``RUSAGE_CHILDREN``, medians of ``--repeat`` runs) are the steadier
comparison. Beside the times, the work each simulator did: time points (accepted and
rejected) and Newton iterations, ngspice's from its ``rusage`` accounting,
and each one's time per iteration [µs]: the integrators' step control and
Newton's method do the same amount of work, so the ratio is the cost of one
iteration.
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import netc  # noqa: E402
from netc.netlist.values import read_number  # noqa: E402
from tests.ntran.decks import DECKS, diode_ladder, inverter_chain  # noqa: E402
from tests.support import ngspice  # noqa: E402

#: the tight reference's and netc's tight run's tolerances (issue 18 judges against such a run)
TIGHT = {"reltol": 1e-6, "abstol": 1e-12, "vntol": 1e-9}


def netc_seconds(text: str, tran: str, signal: str, *, repeat: int, compiled: bool = True,
                 compiled_steps: bool = True, options: str = ""):  # fmt: skip
    """Median seconds of netc.parse + the transient after a first run, the last run's response, and the
    first run's seconds (in a fresh process: loading the compiled kernels); ``compiled=False`` times the
    Newton iterations in Python (`netc.solvers.ntran.point.solve_point`) instead, ``compiled_steps=False``
    the step control in Python (`netc.solvers.ntran.stepping`); ``options`` is an ``.options`` card added."""
    from netc.solvers.ntran import simulate
    from netc.solvers.timegrid import output_grid

    step, stop = (read_number(word).value for word in tran.split()[1:3])
    seconds, response = [], None
    for _ in range(repeat + 1):
        start = time.perf_counter()
        _, response, _ = simulate(netc.parse(text + options + tran + "\n"), grid=output_grid(step, stop, 0.0),
                                  tstep=step, tstop=stop, tmax=min(step, stop / 50), uic=False, outputs=[signal],
                                  compiled=compiled, compiled_steps=compiled_steps)  # fmt: skip
        seconds.append(time.perf_counter() - start)
    return statistics.median(seconds[1:]), response[signal], seconds[0]


def cpu_seconds(text: str, tran: str, signal: str, *, repeat: int) -> tuple[float, float]:
    """Median CPU seconds of netc (parse and transient, in process) and of ``ngspice -b`` (its whole
    process, writing a rawfile as `ngspice.timed` has it) on the deck."""
    from netc.solvers.ntran import simulate
    from netc.solvers.timegrid import output_grid

    step, stop = (read_number(word).value for word in tran.split()[1:3])
    ours, theirs = [], []
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "deck.cir"
        path.write_text(text + tran + "\n.end\n")
        for _ in range(repeat):
            start = time.process_time()
            simulate(netc.parse(text + tran + "\n"), grid=output_grid(step, stop, 0.0), tstep=step, tstop=stop,
                     tmax=min(step, stop / 50), uic=False, outputs=[signal])  # fmt: skip
            ours.append(time.process_time() - start)
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            subprocess.run(["ngspice", "-b", "-r", str(Path(tmp) / "out.raw"), str(path)], capture_output=True,
                           timeout=600, check=True)  # fmt: skip
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            theirs.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return statistics.median(ours), statistics.median(theirs)


def _load() -> str:
    return "load average " + " ".join(f"{value:.2f}" for value in os.getloadavg())


def netc_work(text: str, tran: str) -> tuple[int, int]:
    """netc's time points (accepted and rejected, Newton failures among them) and Newton iterations."""
    from netc.solvers.ntran import simulate
    from netc.solvers.timegrid import output_grid

    step, stop = (read_number(word).value for word in tran.split()[1:3])
    circuit = netc.parse(text + tran + "\n")
    _, _, trajectory = simulate(circuit, grid=output_grid(step, stop, 0.0), tstep=step, tstop=stop,
                                tmax=min(step, stop / 50), uic=False)  # fmt: skip
    points = len(trajectory.times) - 1 + trajectory.rejected + trajectory.failed
    return points, trajectory.iterations


def ngspice_work(text: str, tran: str, folder: Path, *, repeat: int) -> tuple[int, int, float]:
    """ngspice's transient time points and iterations, and the median of ``repeat`` runs' own analysis time
    [s] (the operating point and the transient, in process: ``rusage all`` after the run)."""
    path = folder / "acct.cir"
    path.write_text(text + tran + "\n.control\nrun\nrusage all\n.endc\n.end\n")
    seconds = []
    for _ in range(repeat):
        log = subprocess.run(["ngspice", "-b", str(path)], capture_output=True, text=True, timeout=600).stdout
        found = re.search(r"Total analysis time \(seconds\)\s*=\s*([0-9.eE+-]+)", log)
        seconds.append(float(found.group(1)) if found else np.nan)
    found = [re.search(rf"{label}\s*=\s*(\d+)", log) for label in ("Transient timepoints", "Transient iterations")]
    points, iterations = (int(m.group(1)) if m else -1 for m in found)
    return points, iterations, statistics.median(seconds)


def _deck(name: str) -> tuple[str, str, str]:
    """A deck of `tests.ntran.decks.DECKS` as the bench's cases are: (netlist, its .tran line, its first signal)."""
    text, signals = DECKS[name]
    lines = text.splitlines()
    tran = next(line for line in lines if line.lower().startswith(".tran"))
    return "\n".join(line for line in lines if line != tran) + "\n", tran, signals[0]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="10 inverters and 20 ladder stages")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--python", action="store_true", help="also time the Newton iterations in Python")
    parser.add_argument("--python-steps", action="store_true", help="also time the step control in Python")
    parser.add_argument("--tight", action="store_true", help="also run netc at reltol 1e-6 (against the tight run)")
    parser.add_argument("--cpu", action="store_true", help="also compare CPU seconds (steadier under load)")
    parser.add_argument("--more", action="store_true", help="also a BJT amplifier driven into clipping")
    args = parser.parse_args()
    print(_load())
    cases = [inverter_chain(10 if args.quick else 50), diode_ladder(20 if args.quick else 100)]
    if args.more:
        cases.append(_deck("ce_amplifier"))
    print(
        "max diff / FS: netc against ngspice at the defaults, netc against the tight run, ngspice's defaults"
        " against the tight run"
    )
    print(f"{'circuit':40s} {'netc [s]':>9s} {'ngspice [s]':>12s} {'ratio':>7s} {'max diff / FS n-d n-t d-t':>26s}"
          f" {'points n/s':>11s} {'iterations n/s':>15s} {'us/iteration n/s':>17s} {'first run [s]':>14s}")  # fmt: skip
    for text, tran, signal in cases:
        ours, y, first = netc_seconds(text, tran, signal, repeat=args.repeat)
        step, stop = (read_number(word).value for word in tran.split()[1:3])
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "deck.cir"
            path.write_text(text + ".end\n")
            theirs = ngspice.timed(path, [tran], repeat=args.repeat)
            their_points, their_iterations, analysis = ngspice_work(text, tran, Path(tmp), repeat=args.repeat)
        _, default = ngspice.run_tran(text, [signal], step, stop, reltol=1e-3, vntol=1e-6, method="trap",
                                      tmax=min(step, stop / 50))  # fmt: skip
        _, tight = ngspice.run_tran(text, [signal], step, stop, method="trap", tmax=step / 100, **TIGHT)
        scale = np.ptp(tight[signal])
        diffs = [float(np.max(np.abs(a - b)) / scale) for a, b in
                 ((y, default[signal]), (y, tight[signal]), (default[signal], tight[signal]))]  # fmt: skip
        our_points, our_iterations = netc_work(text, tran)
        per = f"{1e6 * ours / max(our_iterations, 1):.0f}/{1e6 * theirs / max(their_iterations, 1):.0f}"
        agreement = " ".join(f"{d:8.2e}" for d in diffs)
        print(f"{text.splitlines()[0]:40s} {ours:9.3f} {theirs:12.3f} {ours / theirs:7.1f} {agreement:>26s}"
              f" {our_points:>5d}/{their_points:<5d} {our_iterations:>7d}/{their_iterations:<7d} {per:>17s}"
              f" {first:14.3f}")  # fmt: skip
        print(f"{'  ngspice its own analysis time':40s} {ours:9.3f} {analysis:12.3f} {ours / analysis:7.1f}")
        if args.cpu:
            our_cpu, their_cpu = cpu_seconds(text, tran, signal, repeat=args.repeat)
            print(f"{'  CPU seconds':40s} {our_cpu:9.3f} {their_cpu:12.3f} {our_cpu / their_cpu:7.1f}")

        if args.tight:
            options = ".options " + " ".join(f"{name}={value:g}" for name, value in TIGHT.items()) + "\n"
            slow, y_tight, _ = netc_seconds(text, tran, signal, repeat=1, options=options)
            diff = float(np.max(np.abs(y_tight - tight[signal])) / scale)
            print(f"{'  the same, netc at reltol 1e-6':40s} {slow:9.3f} {'':12s} {'':7s} {'':8s} {diff:8.2e}")
        if args.python:
            slow, _, _ = netc_seconds(text, tran, signal, repeat=args.repeat, compiled=False)
            print(f"{'  the same, Newton in Python':40s} {slow:9.3f} {theirs:12.3f} {slow / theirs:7.1f}")
        if args.python_steps:
            slow, _, _ = netc_seconds(text, tran, signal, repeat=args.repeat, compiled_steps=False)
            print(f"{'  the same, step control in Python':40s} {slow:9.3f} {theirs:12.3f} {slow / theirs:7.1f}")


if __name__ == "__main__":
    main()
    print(_load())
