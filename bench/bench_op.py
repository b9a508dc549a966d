"""The DC operating point of non-linear circuits: netc against ngspice, side by side.

Prints times, the agreement and the load average; asserts nothing. Run:

    python bench/bench_op.py             # the course samples, and banks of 1000 BJTs and of 1000 MOSFETs
    python bench/bench_op.py --quick     # banks of 100 transistors
    python bench/bench_op.py --chain 300 # also a chain of 300 DC-coupled stages (true gmin stepping)
    python bench/bench_op.py --phases    # also what netc's whole process on the bank is made of

Targets (issue 17): a course transistor circuit's operating point in at most
20 ms in-process (``netc.parse`` and ``netc.operating_point`` after the
imports; minimum, median and maximum of ``--repeat`` runs; with the
linearized model, `bench.bench_linearize`), and the operating point of a
circuit with 1000 transistors no slower than ngspice's ``.op``
(`transistor_bank`, `mosfet_bank`). That is compared twice, like with
like. In-process: netc's processor time (user + system, median of at least
9 runs after the imports and one warm-up) for the parse and for the build
and operating point, against what ngspice 39 itself reports with
``.options acct`` (its user processor time, ``getrusage``: the netlist's
loading, expansion and parsing, and the "Total analysis time" of the
``.op``; median of ``--repeat`` runs). Whole process: both programs'
wall time from start to exit (start-up, parsing, solving, output; median
of ``--repeat`` runs). Before timing, netc's answer on each bank is
compared with ngspice's.

netc's processes run as an installed netc does: with its modules' bytecode
written and read (``PYTHONDONTWRITEBYTECODE`` is dropped from their
environment, and one run before the timed ones writes it), and numba's
kernels from their cache (a first run compiles them, about a minute).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bench.bench_ac import load, measured, ngspice_run  # noqa: E402
from tests.nonlinear.decks import chain  # noqa: E402
from tests.support import ngspice  # noqa: E402

COURSE = ["diode_bias", "ce_amplifier", "differential_pair", "mos_common_source", "cmos_two_stage_opamp",
          "jfet_source_follower", "tank_level"]  # fmt: skip


def _bank(title: str, supply: str, stage, tie: str, model: str, count: int) -> str:
    """``count`` stages from ``stage(k)`` on one 12 V ``supply`` behind 10 ohm, neighbouring ``tie`` nodes
    joined by 100 kohm, with ``model`` and ``.op``."""
    cards = [f"A bank of {count} {title} stages on one supply", f"{supply.upper()} vin 0 12", f"RS vin {supply} 10"]
    for k in range(1, count + 1):
        cards += stage(k)
        if k > 1:
            cards.append(f"RX{k} {tie}{k - 1} {tie}{k} 100k")
    return "\n".join([*cards, model, ".op", ".end"]) + "\n"


def transistor_bank(count: int) -> str:
    """``count`` NPN common-emitter stages, each biased by its own divider, fed by one 12 V supply behind 10 ohm.

    The supply's resistance couples every stage (their equations are one
    system), and neighbouring collectors are tied by 100 kohm, so the
    Jacobian is not block diagonal; each stage's gain stays moderate, so
    plain Newton converges, as in ngspice.
    """
    stage = lambda k: [  # noqa: E731
        f"RB1{k} vcc b{k} 47k", f"RB2{k} b{k} 0 10k", f"RC{k} vcc c{k} 4.7k", f"RE{k} e{k} 0 1k", f"Q{k} c{k} b{k} e{k} qn"
    ]  # fmt: skip
    model = ".model qn NPN(IS=1f BF=120 VAF=60 RB=50 RC=2 RE=0.5 CJE=2p CJC=1p)"
    return _bank("common-emitter", "vcc", stage, "c", model, count)


def mosfet_bank(count: int) -> str:
    """``count`` NMOS common-source stages (level 1), each gate biased by its own divider, on one 12 V supply
    behind 10 ohm, neighbouring drains tied by 100 kohm: `transistor_bank` with MOSFETs."""
    stage = lambda k: [  # noqa: E731
        f"RG1{k} vdd g{k} 300k", f"RG2{k} g{k} 0 100k", f"RD{k} vdd d{k} 10k", f"RSS{k} s{k} 0 1k",
        f"M{k} d{k} g{k} s{k} 0 nm W=20u L=2u",
    ]  # fmt: skip
    model = ".model nm NMOS(LEVEL=1 VTO=0.8 KP=50u LAMBDA=0.02 GAMMA=0.4 PHI=0.65 RD=5 RS=5 CBD=5f CBS=5f)"
    return _bank("common-source", "vdd", stage, "d", model, count)


#: the environment of a timed netc process: an installed netc's, whose bytecode is written once and read after
_INSTALLED = {key: value for key, value in os.environ.items() if key != "PYTHONDONTWRITEBYTECODE"}


def netc_op(path: Path, *, repeat: int) -> tuple[float, float]:
    """The median wall seconds and peak MiB of ``netc op PATH`` in fresh processes, after one untimed run."""
    command = [sys.executable, "-m", "netc", "op", str(path)]
    subprocess.run(command, capture_output=True, check=True, cwd=ROOT, env=_INSTALLED)
    return measured(command, repeat=repeat, cwd=ROOT, env=_INSTALLED)


def in_process(text: str, *, repeat: int) -> tuple[float, float, float]:
    """Minimum, median and maximum seconds of ``netc.operating_point(netc.parse(text))``, after one warm-up."""
    import netc

    netc.operating_point(netc.parse(text))
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        netc.operating_point(netc.parse(text))
        times.append(time.perf_counter() - start)
    return min(times), statistics.median(times), max(times)


def in_process_cpu(text: str, *, repeat: int) -> tuple[float, float]:
    """Median processor seconds of ``netc.parse(text)`` and of ``netc.operating_point`` on its circuit
    (the build and the operating point), after one warm-up."""
    import netc

    netc.operating_point(netc.parse(text))
    parse, solve = [], []
    for _ in range(repeat):
        start = time.process_time()
        circuit = netc.parse(text)
        parsed = time.process_time()
        netc.operating_point(circuit)
        parse.append(parsed - start)
        solve.append(time.process_time() - parsed)
    return statistics.median(parse), statistics.median(solve)


#: ngspice's ``.options acct`` lines: the netlist's reading, and the analysis (user processor seconds)
_ACCOUNTS = {"read": ("Netlist loading time", "Subckt and Param expansion time", "Netlist parsing time"),
             "analysis": ("Total analysis time (seconds)",)}  # fmt: skip


def ngspice_accounts(path: Path, *, repeat: int) -> dict[str, float]:
    """What ngspice reports it spent on the deck at ``path`` with ``.options acct``: the median seconds of its
    netlist's reading (``read``: loading, expansion, parsing) and of its analysis (``analysis``)."""
    deck = path.with_name("acct.cir")
    deck.write_text(path.read_text().replace("\n.op\n", "\n.options acct\n.op\n"))
    found: dict[str, list[float]] = {key: [] for key in _ACCOUNTS}
    for _ in range(repeat):
        printed = subprocess.run(["ngspice", "-b", str(deck)], capture_output=True, text=True, check=True,
                                 cwd=path.parent, env={**os.environ, "HOME": str(path.parent)}).stdout  # fmt: skip
        for key, labels in _ACCOUNTS.items():
            found[key].append(sum(float(re.search(rf"^{re.escape(label)} = (\S+)", printed, re.M)[1])
                                  for label in labels))  # fmt: skip
    return {key: statistics.median(values) for key, values in found.items()}


#: a fresh process's steps of ``netc op FILE``, each timed (processor seconds): what the whole process is made of
_PHASES = """
import json, sys, time
marks, clock = [], time.process_time
def mark(name):
    marks.append((name, clock()))
mark("start")
import netc, netc.cli, netc.unused_numpy
netc.unused_numpy.defer()  # as netc.cli.main does before its command imports numpy and SciPy
mark("import netc and its command line")
import scipy.sparse, scipy.sparse.linalg
mark("import scipy.sparse")
import netc.solvers, netc.compiler.nonlinear
mark("import the solvers and the devices (numba)")
circuit = netc.load(sys.argv[1])
mark("parse (with lark and its grammar if a card needs them)")
from netc.compiler.nonlinear import build_system
from netc.solvers.newton import operating_point
system = build_system(circuit)
mark("build the non-linear system")
values = operating_point(system)
mark("operating point (numba's start-up and the kernels from its cache)")
from netc.commands.op import _text
_text(values)
mark("text output")
operating_point(build_system(circuit))
mark("again: build and operating point, warm")
print(json.dumps([(name, after - before) for (_, before), (name, after) in zip(marks, marks[1:])]))
"""


def phases(path: Path) -> list[tuple[str, float]]:
    """The processor seconds of each step of ``netc op`` on ``path`` in a fresh process (`_PHASES`)."""
    found = subprocess.run([sys.executable, "-c", _PHASES, str(path)], capture_output=True, text=True, check=True,
                           cwd=ROOT, env=_INSTALLED)  # fmt: skip
    return json.loads(found.stdout.splitlines()[-1])


def startup(*, repeat: int) -> float:
    """The median wall seconds of a bare ``python -c pass``: the interpreter's own start-up."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", "pass"], check=True)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def agreement(text: str) -> float:
    """The largest difference [V] between netc's and ngspice's node voltages of ``text``."""
    import netc

    ours = netc.operating_point(netc.parse(text))
    nodes = [key for key in ours if key.startswith("v(") and "#" not in key]
    theirs = ngspice.run_op(text, nodes)
    return max(abs(ours[key] - float(theirs[key])) for key in nodes)


def _time_bank(name: str, text: str, *, repeat: int, steps: bool) -> None:
    """Print netc's agreement with ngspice on a bank, both programs' own times in-process and whole, and,
    with ``steps``, netc's phases."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "bank.cir"
        path.write_text(text)
        if ngspice.available():
            print(f"{name}: largest node difference from ngspice {agreement(text):.2e} V")
        netc_time, netc_peak = netc_op(path, repeat=repeat)
        spice_time, spice_peak = ngspice_run(path, repeat=repeat)
        nan = float("nan")
        accounts = ngspice_accounts(path, repeat=repeat) if ngspice.available() else {"read": nan, "analysis": nan}
        found = phases(path) if steps else []
    runs = max(repeat, 9)
    parse, solve = in_process_cpu(text, repeat=runs)
    print(f"{name}, in-process, processor time (netc median of {runs}, ngspice's .options acct median of {repeat}), "
          f"load {load()}")  # fmt: skip
    spice_read, spice_op = accounts["read"], accounts["analysis"]
    for label, ours, theirs in (("parse / read the netlist", parse, spice_read), ("build + op / .op analysis", solve,
                                spice_op), ("together", parse + solve, spice_read + spice_op)):  # fmt: skip
        print(f"  {label:26s} netc {1e3 * ours:7.1f} ms  ngspice {1e3 * theirs:7.1f} ms  "
              f"ngspice / netc = {theirs / ours:.2f}")  # fmt: skip
    print(f"{name}, whole process (wall), median of {repeat}, load {load()}")
    print(f"  netc op      {netc_time:7.3f} s  {netc_peak:6.0f} MiB")
    print(f"  ngspice .op  {spice_time:7.3f} s  {spice_peak:6.0f} MiB")
    print(f"  ngspice / netc = {spice_time / netc_time:.2f}")
    if found:
        print(f"netc op on the {name}, step by step in a fresh process (processor time), load {load()}")
        print(f"  {'python -c pass (the interpreter, wall)':66s} {1e3 * startup(repeat=repeat):7.1f} ms")
        for step, seconds in found:
            print(f"  {step:66s} {1e3 * seconds:7.1f} ms")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="banks of 100 transistors")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--chain", type=int, default=0, help="also time a chain of this many stages (one run each)")
    parser.add_argument("--phases", action="store_true", help="also what netc's whole process on each bank is made of")
    args = parser.parse_args()
    print(f"in-process operating point (min / median / max of {max(args.repeat, 20)}), load {load()}")
    for name in COURSE:
        text = (ROOT / "samples" / "nonlinear" / f"{name}.cir").read_text()
        low, middle, high = in_process(text, repeat=max(args.repeat, 20))
        print(f"  {name:24s} {1e3 * low:7.2f} / {1e3 * middle:7.2f} / {1e3 * high:7.2f} ms")
    count = 100 if args.quick else 1000
    for kind, bank in (("BJTs", transistor_bank), ("MOSFETs", mosfet_bank)):
        _time_bank(f"bank of {count} {kind}", bank(count), repeat=args.repeat, steps=args.phases)
    if args.chain:
        with tempfile.TemporaryDirectory() as folder:
            path = Path(folder) / "chain.cir"
            path.write_text(chain(args.chain))
            netc_time, _ = netc_op(path, repeat=1)
            spice_time, _ = ngspice_run(path, repeat=1)
        print(f"chain of {args.chain} stages, whole process, load {load()}")
        print(
            f"  netc op {netc_time:7.3f} s   ngspice .op {spice_time:7.3f} s   ngspice / netc = {spice_time / netc_time:.2f}"
        )


if __name__ == "__main__":
    main()
