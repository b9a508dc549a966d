"""The non-linear transient: netc against ngspice, side by side in one run, like with like.

Prints times, the agreement and the load; asserts nothing. Run:

    python bench/bench_ntran.py            # a 50-stage CMOS inverter chain and a 100-stage diode-RC ladder
    python bench/bench_ntran.py --quick    # 10 and 20 stages
    python bench/bench_ntran.py --more     # and a BJT amplifier driven into clipping and an 11-stage ring oscillator
    python bench/bench_ntran.py --cpu      # and both whole processes' processor time (steadier under load)
    python bench/bench_ntran.py --python   # and the Newton iterations in Python, in the same run
    python bench/bench_ntran.py --python-steps   # and the step control in Python (the Newton compiled)
    python bench/bench_ntran.py --tight    # and netc at reltol 1e-6 against the tight reference

Target (issue 18): each no slower than ngspice, aiming for twice as fast.

Each circuit is compared like with like, as `bench.bench_op` does. In
process, wall time: netc's (``time.perf_counter``, medians of ``--repeat``
runs after the imports and one warm-up) of its parse (``netc.parse``), its
set-up and operating point (`netc.solvers.ntran.begin`: the system, its
charges, the sources, the sampler, the operating point at t = 0) and its
time loop with the responses on the grid
(`netc.solvers.ntran.integrate_from`), against what ngspice 39 reports
itself with ``.options acct`` (medians of ``--repeat`` runs): the
netlist's reading (loading, expansion, parsing), its operating point (the
"Total analysis time" less the "Transient analysis time") and its
transient. ngspice 39's accounting is a wall clock (on a loaded machine its
transient's time exceeds its whole process's processor time) printed to
the millisecond, so its short phases are coarse. In process, processor
time: netc's phases' ``time.process_time`` against ngspice's analysis as
the processor time of its process on the deck less that on the same deck
without the ``.tran`` (start-up, reading and exit), both medians. Whole
process: both programs' wall time from start to exit (``netc tran FILE
--output SIG --format csv`` against ``ngspice -b -r FILE.raw`` with
``.save SIG``: start-up, parse, the analysis, one signal written), medians
of ``--repeat`` runs; netc's processes run as an installed netc does, its
bytecode written once and read after (``PYTHONDONTWRITEBYTECODE`` dropped)
and numba's kernels from their cache (compiled once per installation,
about a minute; loading them is most of netc's whole process). With
``--cpu``, netc's whole process's processor time too.

Both run at netc's default step control (ngspice's tolerances and method,
trap, but trtol 0.1 where ngspice's default is 7: ngspice's decks get
``.options trtol=0.1``), so that they do the same work. The agreement is
the largest difference of the last stage's voltage on the ``tstep`` grid,
relative to its full scale (the tight run's range), against two
references: ngspice at the same settings (n-s), and a tight ngspice run
(n-t: trap, reltol 1e-6, vntol 1e-9, a step bound of tstep / 100,
`tests.support.ngspice.run_tran`), the one issue 18 judges by; s-t is
ngspice at the same settings against the tight run, d-t ngspice at its own
defaults (trtol 7). At trtol 7 both simulators place a long chain's steep
edges some picoseconds late, most of the full scale on its last stage;
``--tight`` runs netc at reltol 1e-6 too, to show that its run converges
to the tight reference. Beside them, the work each did: time
points (accepted and rejected) and Newton iterations, ngspice's from its
accounting, and each one's time loop per iteration [us] (the step control
and Newton's method do the same work, so the ratio is the cost of one
iteration).

Measured (``--repeat 7 --more --cpu``, load 4.7 to 6, four agents on two
cores), processor time of the set-up, operating point and time loop, netc
against ngspice: 89 against 55 ms (the chain), 27 against 12.5 (the
ladder), 9.3 against 2.5 (the amplifier): the target is not reached. Whole
process, netc's start-up (numpy, SciPy, numba, the kernels from their
cache: about 1.5 s of processor time) makes it 30 to 100 times slower.
With the transient's first Newton matrix loaded by `advance` (one compiled
entry point of the transient's own loaded from numba's cache instead of
seven to ten) and no linear transient imported, ``--repeat 3 --cpu`` at
load 6.7 gave whole-process processor times of 1.69 s against ngspice's
0.34 (the chain) and 1.56 s against 0.030 (the ladder); in process, after
the interpreter, the change took the ladder's process from 1.15 to 0.99 s
and the chain's from 1.55 to 1.41 s of processor time (medians of 5 runs
alternated with the commit before, load 7). See docs/design.md for where
the time goes.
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
from bench.bench_ac import load, measured  # noqa: E402
from netc.netlist.values import read_number  # noqa: E402
from netc.solvers.ntran.options import TranOptions  # noqa: E402
from tests.ntran.decks import DECKS, diode_ladder, inverter_chain  # noqa: E402
from tests.support import ngspice  # noqa: E402

#: the tight reference's and netc's tight run's tolerances (issue 18 judges against such a run)
TIGHT = {"reltol": 1e-6, "abstol": 1e-12, "vntol": 1e-9}
#: the environment of a timed netc process: an installed netc's, whose bytecode is written once and read after
_INSTALLED = {key: value for key, value in os.environ.items() if key != "PYTHONDONTWRITEBYTECODE"}
#: ngspice's ``.options acct`` lines: the netlist's reading, the whole analysis, the transient's part of it
_ACCOUNTS = {"read": ("Netlist loading time", "Subckt and Param expansion time", "Netlist parsing time"),
             "analysis": ("Total analysis time (seconds)",), "tran": ("Transient analysis time",),
             "points": ("Transient timepoints",), "iterations": ("Transient iterations",)}  # fmt: skip


def _grid(tran: str) -> tuple[float, float, float]:
    """``(tstep, tstop, tmax)`` of a ``.tran tstep tstop`` line, tmax ngspice's default."""
    step, stop = (read_number(word).value for word in tran.split()[1:3])
    return step, stop, min(step, stop / 50)


def in_process(text: str, tran: str, signal: str, *, repeat: int, options: str = "", compiled: bool = True,
               compiled_steps: bool = True) -> dict:  # fmt: skip
    """netc's medians of wall and processor seconds (``"parse wall"``, ``"start cpu"``...) of the parse, `begin`
    and `integrate_from` after one warm-up (``first``: its wall seconds, in a fresh process the kernels'
    loading), the last run's response, points and iterations.
    ``options`` is an ``.options`` card added; ``compiled`` and ``compiled_steps`` as `simulate`'s."""
    from netc.solvers.ntran import begin, integrate_from
    from netc.solvers.timegrid import output_grid

    step, stop, tmax = _grid(tran)
    deck = text + options + tran + "\n"
    found = {f"{phase} {clock}": [] for clock in ("wall", "cpu") for phase in ("parse", "start", "run")}
    for k in range(repeat + 1):
        marks = [(time.perf_counter(), time.process_time())]
        circuit = netc.parse(deck)
        marks.append((time.perf_counter(), time.process_time()))
        begun = begin(circuit, grid=output_grid(step, stop, 0.0), tstep=step, tstop=stop, uic=False, outputs=[signal])
        marks.append((time.perf_counter(), time.process_time()))
        _, response, trajectory = integrate_from(begun, tstep=step, tstop=stop, tmax=tmax, compiled=compiled,
                                                 compiled_steps=compiled_steps)  # fmt: skip
        marks.append((time.perf_counter(), time.process_time()))
        if k == 0:
            first = marks[-1][0] - marks[0][0]
            continue
        for c, clock in enumerate(("wall", "cpu")):
            for phase, before, after in zip(("parse", "start", "run"), marks, marks[1:]):
                found[f"{phase} {clock}"].append(after[c] - before[c])
    medians = {key: statistics.median(values) for key, values in found.items()}
    points = len(trajectory.times) - 1 + trajectory.rejected + trajectory.failed
    return {**medians, "first": first, "y": response[signal], "points": points, "iterations": trajectory.iterations}


def ngspice_accounts(text: str, tran: str, folder: Path, *, repeat: int) -> dict[str, float]:
    """ngspice's own accounting of the deck with ``.options acct`` (`_ACCOUNTS`), medians of ``repeat`` runs:
    ``read``, ``op`` (the analysis less the transient), ``tran`` [s], its ``points`` and ``iterations``."""
    path = folder / "acct.cir"
    path.write_text(text + ".options acct\n" + tran + "\n.end\n")
    found: dict[str, list[float]] = {key: [] for key in _ACCOUNTS}
    for _ in range(repeat):
        printed = subprocess.run(["ngspice", "-b", "-r", str(folder / "acct.raw"), str(path)], capture_output=True,
                                 text=True, check=True, cwd=folder, env={**os.environ, "HOME": str(folder)}).stdout  # fmt: skip
        for key, labels in _ACCOUNTS.items():
            found[key].append(sum(float(re.search(rf"^{re.escape(label)}\s*=\s*(\S+)", printed, re.M)[1])
                                  for label in labels))  # fmt: skip
    medians = {key: statistics.median(values) for key, values in found.items()}
    medians["op"] = medians.pop("analysis") - medians["tran"]
    return medians


def whole_processes(text: str, tran: str, signal: str, folder: Path, *, repeat: int, cpu: bool) -> dict:
    """Both programs' whole-process wall seconds on the deck (medians of ``repeat``, after one untimed run of
    netc that writes its bytecode), ngspice's processor seconds on it and on the deck without its analysis
    (``"ngspice idle cpu"``), and with ``cpu`` netc's processor seconds too (medians)."""
    deck, spice = folder / "deck.cir", folder / "spice.cir"
    deck.write_text(text + tran + "\n.end\n")
    spice.write_text(text + f".save {signal}\n" + tran + "\n.end\n")
    commands = {"netc": [sys.executable, "-m", "netc", "tran", str(deck), "--output", signal, "--format", "csv"],
                "ngspice": ["ngspice", "-b", "-r", str(folder / "out.raw"), str(spice)]}  # fmt: skip
    environments = {"netc": _INSTALLED, "ngspice": {**os.environ, "HOME": str(folder)}}
    subprocess.run(commands["netc"], capture_output=True, check=True, cwd=ROOT, env=_INSTALLED)
    found = {name: measured(command, repeat=repeat, cwd=ROOT if name == "netc" else folder, env=environments[name])[0]
             for name, command in commands.items()}  # fmt: skip
    idle = folder / "idle.cir"  # the same deck without its analysis: ngspice's start-up, reading and exit
    idle.write_text(text + ".end\n")
    commands["ngspice idle"] = ["ngspice", "-b", str(idle)]
    environments["ngspice idle"] = environments["ngspice"]
    for name, command in commands.items():
        if name != "netc" or cpu:
            seconds = []
            for _ in range(repeat):
                before = resource.getrusage(resource.RUSAGE_CHILDREN)
                subprocess.run(command, capture_output=True, check=name != "ngspice idle",  # (no analysis: status 1)
                               cwd=ROOT if name == "netc" else folder, env=environments[name])  # fmt: skip
                after = resource.getrusage(resource.RUSAGE_CHILDREN)
                seconds.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
            found[name + " cpu"] = statistics.median(seconds)
    return found


def _deck(name: str) -> tuple[str, str, str]:
    """A deck of `tests.ntran.decks.DECKS` as the bench's cases are: (netlist, its .tran line, its first signal)."""
    text, signals = DECKS[name]
    lines = text.splitlines()
    tran = next(line for line in lines if line.lower().startswith(".tran"))
    return "\n".join(line for line in lines if line != tran) + "\n", tran, signals[0]


def ring_oscillator(stages: int) -> tuple[str, str, str]:
    """An odd number of ``stages`` of `inverter_chain`'s CMOS inverters closed into a ring, node n1 held at 0 V
    by ``.ic`` while the operating point is found (so that it starts off its balance and oscillates):
    (netlist, .tran line, n1)."""
    cards = [f"A ring of {stages} CMOS inverters", "VDD vdd 0 3.3"]
    for k in range(1, stages + 1):
        before = k - 1 if k > 1 else stages
        cards += [f"MN{k} n{k} n{before} 0 0 nch W=2u L=1u", f"MP{k} n{k} n{before} vdd vdd pch W=5u L=1u",
                  f"C{k} n{k} 0 5e-15"]  # fmt: skip
    models = [line for line in inverter_chain(1)[0].splitlines() if line.startswith(".model")]
    return "\n".join([*cards, *models, ".ic v(n1)=0"]) + "\n", ".tran 0.05n 30n", "v(n1)"


def _row(label: str, ours: float, theirs: float, unit: float = 1e3) -> str:
    """One comparison line: netc's and ngspice's value (times ``unit``) and ngspice / netc."""
    return f"  {label:40s} netc {unit * ours:8.1f}  ngspice {unit * theirs:8.1f}  ngspice / netc = {theirs / ours:5.2f}"


def compare(text: str, tran: str, signal: str, args) -> None:
    """Print one circuit's agreement, work, in-process and whole-process times (and the optional runs)."""
    step, stop, tmax = _grid(tran)
    alike = text + f".options trtol={TranOptions().trtol:g}\n"  # ngspice at netc's step control
    ours = in_process(text, tran, signal, repeat=args.repeat)
    with tempfile.TemporaryDirectory() as folder:
        theirs = ngspice_accounts(alike, tran, Path(folder), repeat=args.repeat)
        whole = whole_processes(alike, tran, signal, Path(folder), repeat=args.repeat, cpu=args.cpu)
    spice = {"reltol": 1e-3, "vntol": 1e-6, "method": "trap", "tmax": tmax}
    _, same = ngspice.run_tran(alike, [signal], step, stop, **spice)
    _, default = ngspice.run_tran(text, [signal], step, stop, **spice)
    _, tight = ngspice.run_tran(text, [signal], step, stop, method="trap", tmax=step / 100, **TIGHT)
    scale = np.ptp(tight[signal])
    diffs = [float(np.max(np.abs(a - b)) / scale) for a, b in
             ((ours["y"], same[signal]), (ours["y"], tight[signal]), (same[signal], tight[signal]),
              (default[signal], tight[signal]))]  # fmt: skip
    print(f"{text.splitlines()[0]}  (load {load()})")
    print(f"  max diff / FS: n-s {diffs[0]:.2e}  n-t {diffs[1]:.2e}  s-t {diffs[2]:.2e}  d-t {diffs[3]:.2e};  time points netc "
          f"{ours['points']} ngspice {theirs['points']:.0f};  iterations netc {ours['iterations']} ngspice "
          f"{theirs['iterations']:.0f};  netc's first run {ours['first']:.3f} s")  # fmt: skip
    print(f"  in-process, wall [ms] (netc's perf_counter, ngspice's .options acct, medians of {args.repeat})")
    rows = (("parse / read the netlist", "parse", "read"), ("set-up + operating point / op", "start", "op"),
            ("time loop / transient", "run", "tran"))  # fmt: skip
    for label, mine, its in rows:
        print(_row(label, ours[f"{mine} wall"], theirs[its]))
    print(_row("together", sum(ours[f"{mine} wall"] for _, mine, _ in rows), sum(theirs[its] for _, _, its in rows)))
    print(_row("time loop per iteration [us]", ours["run wall"] / max(ours["iterations"], 1),
               theirs["tran"] / max(theirs["iterations"], 1), unit=1e6))  # fmt: skip
    print("  in-process, processor [ms] (netc's process_time; ngspice's process with the analysis less without it)")
    analysis = whole["ngspice cpu"] - whole["ngspice idle cpu"]
    print(_row("set-up + op + time loop / op + transient", ours["start cpu"] + ours["run cpu"], analysis))
    print(_row("and the parse", ours["parse cpu"] + ours["start cpu"] + ours["run cpu"], analysis))
    print(f"  whole process [ms], medians of {args.repeat} (netc tran / ngspice -b)")
    print(_row("wall", whole["netc"], whole["ngspice"]))
    if args.cpu:
        print(_row("processor", whole["netc cpu"], whole["ngspice cpu"]))
    if args.tight:
        options = ".options " + " ".join(f"{name}={value:g}" for name, value in TIGHT.items()) + "\n"
        slow = in_process(text, tran, signal, repeat=1, options=options)
        diff = float(np.max(np.abs(slow["y"] - tight[signal])) / scale)
        print(
            f"  netc at reltol 1e-6: n-t {diff:.2e}, {1e3 * (slow['start wall'] + slow['run wall']):.1f} ms set-up and loop"
        )
    for flag, label, kwargs in ((args.python, "Newton in Python", {"compiled": False}),
                                (args.python_steps, "step control in Python", {"compiled_steps": False})):  # fmt: skip
        if flag:
            slow = in_process(text, tran, signal, repeat=args.repeat, **kwargs)
            print(_row(f"the time loop, {label} (wall)", slow["run wall"], theirs["tran"]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="10 inverters and 20 ladder stages")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--python", action="store_true", help="also time the Newton iterations in Python")
    parser.add_argument("--python-steps", action="store_true", help="also time the step control in Python")
    parser.add_argument("--tight", action="store_true", help="also run netc at reltol 1e-6 (against the tight run)")
    parser.add_argument("--cpu", action="store_true", help="also netc's whole process's processor time")
    parser.add_argument("--more", action="store_true", help="also a BJT amplifier and an 11-stage ring oscillator")
    args = parser.parse_args()
    print(f"load {load()}")
    cases = [inverter_chain(10 if args.quick else 50), diode_ladder(20 if args.quick else 100)]
    if args.more:
        cases += [_deck("ce_amplifier"), ring_oscillator(11)]
    for text, tran, signal in cases:
        compare(text, tran, signal, args)
    print(f"load {load()}")


if __name__ == "__main__":
    main()
