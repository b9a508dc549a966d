"""Whole-process times of small commands, where start-up is most of the answer: netc beside ngspice.

Prints, for each command, the median wall time and the median CPU time
(user + system, the figure a busy machine disturbs least) of ``--repeat``
fresh processes, ngspice's ``-b`` run of the same deck where ngspice answers
the same question (``.op``, ``.ac``), their ratios (netc / ngspice), and the load average;
asserts nothing. Run:

    python bench/bench_startup.py             # every case, median of 5
    python bench/bench_startup.py --quick     # the bank has 100 transistors, median of 3
    python bench/bench_startup.py --only tf   # the cases whose label contains "tf"
    python bench/bench_startup.py --bytecode  # with netc's compiled bytecode kept, as a regular install has
    python bench/bench_startup.py --numba     # also numba's share of a non-linear op: import, target, kernels

Where ``PYTHONDONTWRITEBYTECODE`` is set and netc is installed editable, no
``.pyc`` of netc's own modules exists and every process compiles them from
source; ``--bytecode`` unsets it and keeps the bytecode in a temporary
``PYTHONPYCACHEPREFIX`` (written by one untimed run of each command, so the
source tree stays clean), which is what ``pip install`` (it compiles) gives.

Targets: issue 20, a course circuit's ``--symbolic`` answer in 100 ms and a
10-section RC ladder's in 1 s, whole process; issue 17, the operating point
of 1000 transistors no slower than ngspice's; issue 22, start-up a small
part of a 50 x 50 RC mesh's AC run. The command classes are a linear
circuit's ``compile``, ``tf``, ``op``, ``ac`` and ``tran`` (the RC low-pass:
numpy and SciPy, never numba) and a non-linear one's ``op`` and ``tran`` (a
course transistor amplifier, the bank, a half-wave rectifier, and issue
18's 100-stage diode-RC ladder, `tests.ntran.decks.diode_ladder`: numba and
its cached kernels too). The first cases are the floor the
commands stand on, each including the one before: the interpreter and its
site, numpy, scipy's modules that the numeric commands import (SciPy 1.17's
``scipy._lib._array_api`` imports numpy's lazy submodules, f2py and testing
among them, so scipy costs more than its own modules), ``import netc`` and
reading a netlist (``netc.load``). The decks are written to a temporary
folder; none is kept.

Measured (``--repeat 3 --numba``, load 6.7 to 11, so high: ratios more than
times), processor time of netc against ngspice: the RC low-pass's ``op``,
``ac`` and ``tran`` 0.43 to 0.50 s against 0.01 (the interpreter, numpy and
the modules of SciPy it imports are 0.47 s of it); the course amplifier's ``op`` 1.17 s against 0.009, the
bank's 1.57 against 0.13, the rectifier's ``tran`` 1.72 against 0.012, the
ladder's ``op`` 1.34 and ``tran`` 1.51 against 0.010 and 0.021; the bank's
``op`` loads 5 kernels (93 ms), numba's import and target 0.66 s. In
alternated A/B runs the transient's start-up change (one entry point,
`advance`) took 0.14 to 0.17 s of processor time off a ``tran``
(docs/design.md, "Start-up").
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bench.bench_op import transistor_bank  # noqa: E402
from bench.ladders import rc_ladder  # noqa: E402
from bench.shapes import rc_mesh  # noqa: E402
from tests.ntran.decks import diode_ladder  # noqa: E402
from tests.support import ngspice  # noqa: E402

RC = "rc low-pass\nV1 1 0 DC 1 AC 1\nR1 1 2 1k\nC1 2 0 1u\n"
#: the floor's imports: the scipy modules are those every numeric command imports (MNA assembly, solvers)
FLOOR = {
    "import numpy": "import numpy",
    "import scipy": "import numpy, scipy.sparse, scipy.linalg, scipy.sparse.linalg, scipy.sparse.csgraph",
    "import netc": "import netc",
}
COURSE_TRANSISTOR = ROOT / "samples" / "nonlinear" / "ce_amplifier.cir"
COURSE_RECTIFIER = ROOT / "samples" / "nonlinear" / "rectifier_smoothing.cir"


@dataclass(frozen=True)
class Case:
    """One command: its label, the deck it reads (a name in the decks folder) and netc's arguments after it."""

    label: str
    deck: str
    arguments: tuple[str, ...] = ()
    ngspice_deck: str | None = None  # the deck ngspice runs for the same answer; None where it has none


def decks(folder: Path, *, bank: int) -> None:
    """Write every deck the cases read into ``folder``; the ``*.sp`` ones carry the analysis ngspice runs."""
    files = {
        "rc.cir": RC + ".end\n",
        "rc_op.sp": RC + ".op\n.end\n",
        "rc_ac.sp": RC + ".ac dec 10 1 1e6\n.end\n",
        "rc_tran.sp": RC + ".tran 10u 5m\n.end\n",
        "ce.cir": COURSE_TRANSISTOR.read_text(),  # carries its .op card
        "rectifier.cir": COURSE_RECTIFIER.read_text(),  # carries its .tran card
        "ladder10.cir": rc_ladder(10),
        "bank.cir": transistor_bank(bank),
        "mesh.cir": rc_mesh(50, source="DC 0 AC 1", analyses=[".ac dec 20 1e3 1e8"]),
        "ladder100.cir": _with_card(*diode_ladder(100)[:2]),
        "ladder100_op.sp": _with_card(diode_ladder(100)[0], ".op"),
    }
    for name, text in files.items():
        (folder / name).write_text(text)


def _with_card(netlist: str, card: str) -> str:
    """``netlist`` with its analysis ``card`` and an ``.end``."""
    return f"{netlist.rstrip()}\n{card}\n.end\n"


def cases() -> list[Case]:
    """The commands timed, in the order printed."""
    return [
        Case("python -c pass", ""),
        Case("import numpy", ""),
        Case("import scipy", ""),
        Case("import netc", ""),
        Case("netc.load rc", "rc.cir"),
        Case("netc --help", ""),
        Case("netc --version", ""),
        Case("check rc", "rc.cir"),
        Case("tf rc", "rc.cir"),
        Case("compile rc", "rc.cir"),
        Case("op rc", "rc.cir", ngspice_deck="rc_op.sp"),
        Case("ac rc", "rc.cir", ("--sweep", "dec 10 1 1e6"), ngspice_deck="rc_ac.sp"),
        Case("tran rc", "rc.cir", ("--tstep", "10u", "--tstop", "5m"), ngspice_deck="rc_tran.sp"),
        Case("tf rc --symbolic", "rc.cir", ("--symbolic",)),
        Case("tf ladder10 --symbolic", "ladder10.cir", ("--symbolic", "--output", "v(n10)")),
        Case("tf ce_amplifier", "ce.cir", ("--output", "v(out)")),
        Case("op ce_amplifier", "ce.cir", ngspice_deck="ce.cir"),
        Case("op bank", "bank.cir", ngspice_deck="bank.cir"),
        Case("tran rectifier", "rectifier.cir", ngspice_deck="rectifier.cir"),
        Case("op diode ladder100", "ladder100.cir", ngspice_deck="ladder100_op.sp"),
        Case(
            "tran diode ladder100",
            "ladder100.cir",
            ("--output", "v(n100)", "--format", "csv"),
            ngspice_deck="ladder100.cir",
        ),  # fmt: skip
        Case("ac mesh 50x50", "mesh.cir", ("--output", "v(x49_49)"), ngspice_deck="mesh.cir"),
    ]


def command(case: Case, folder: Path) -> list[str]:
    """The process a case runs."""
    if case.label == "python -c pass":
        return [sys.executable, "-c", "pass"]
    if case.label in FLOOR:
        return [sys.executable, "-c", FLOOR[case.label]]
    if case.label == "netc.load rc":
        return [sys.executable, "-c", f"import netc; netc.load({str(folder / case.deck)!r})"]
    if case.label.startswith("netc --"):
        return [sys.executable, "-m", "netc", case.label.split()[1]]
    verb = case.label.split()[0]
    return [sys.executable, "-m", "netc", verb, str(folder / case.deck), *case.arguments]


def timed(argv: list[str], *, repeat: int, cwd: Path, env=None, warm: bool = False) -> tuple[float, float]:
    """Median wall time and median CPU time (user + system of the child) [s] of ``repeat`` fresh runs.

    ``warm``: one untimed run first (it writes the bytecode the timed runs read).
    """
    if warm:
        subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=cwd, env=env, check=True)
    walls, cpus = [], []
    for _ in range(repeat):
        start = time.perf_counter()
        child = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, cwd=cwd, env=env)
        _, status, usage = os.wait4(child.pid, 0)
        walls.append(time.perf_counter() - start)
        cpus.append(usage.ru_utime + usage.ru_stime)
        if os.waitstatus_to_exitcode(status) != 0:
            raise RuntimeError(f"{' '.join(argv)} failed: {child.stderr.read().decode()[-2000:]}")
        child.stderr.close()
    return statistics.median(walls), statistics.median(cpus)


def ngspice_timed(deck: Path, *, repeat: int) -> tuple[float, float]:
    """``timed`` for ``ngspice -b`` on ``deck`` (no ``~/.spiceinit``: HOME is the decks folder)."""
    if not ngspice.available():
        return float("nan"), float("nan")
    argv = ["ngspice", "-b", "-r", str(deck.with_suffix(".raw")), str(deck)]
    return timed(argv, repeat=repeat, cwd=deck.parent, env={**os.environ, "HOME": str(deck.parent)})


#: a fresh process's share of numba in ``netc op FILE`` (processor seconds): its import (first, so that it is
#: numba's own), the one-time initialisation of its CPU target (numba's lowering registries, SciPy's BLAS)
#: and each kernel loaded from its cache; the loads are timed by wrapping numba's cache loader
_NUMBA = """
import json, runpy, sys, time
clock = time.process_time
start = clock()
import numba
from numba.core import caching
numba_imported = clock()
loads, load_overload = [], caching.Cache.load_overload
def timed_load(cache, signature, context):
    before = clock()
    context.refresh()  # the target's one-time initialisation happens in the first refresh
    refreshed = clock()
    found = load_overload(cache, signature, context)
    loads.append((cache._name.split(" ")[1], refreshed - before, clock() - refreshed))
    return found
caching.Cache.load_overload = timed_load
sys.argv = ["netc", "op", sys.argv[1]]
try:
    runpy.run_module("netc", run_name="__main__")
except SystemExit:
    pass
print(json.dumps({"import numba": numba_imported - start, "loads": loads, "total": clock() - start}))
"""


def numba_share(deck: Path) -> None:
    """Print what numba costs ``netc op deck`` in a fresh process (`_NUMBA`)."""
    found = subprocess.run([sys.executable, "-c", _NUMBA, str(deck)], capture_output=True, text=True, check=True,
                           cwd=ROOT)  # fmt: skip
    share = json.loads(found.stdout.splitlines()[-1])
    target = sum(refresh for _, refresh, _ in share["loads"])
    kernels = sum(load for _, _, load in share["loads"])
    print(f"numba in netc op {deck.name}, one fresh process, processor time, load {os.getloadavg()[0]:.1f}")
    rest = share["total"] - share["import numba"] - target - kernels
    print(f"  {'the whole process after the interpreter':44s} {1e3 * share['total']:7.1f} ms")
    print(f"  {'import numba (and numpy, which it imports)':44s} {1e3 * share['import numba']:7.1f} ms")
    print(f"  {'numba CPU target initialisation (once)':44s} {1e3 * target:7.1f} ms")
    label = f"{len(share['loads'])} kernels loaded from the cache"
    print(f"  {label:44s} {1e3 * kernels:7.1f} ms")
    for name, _, seconds in share["loads"]:
        print(f"    {name:40s} {1e3 * seconds:7.1f} ms")
    print(f"  {'the rest: netc, numpy, scipy, the work':44s} {1e3 * rest:7.1f} ms")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a bank of 100 transistors, median of 3")
    parser.add_argument("--repeat", type=int, default=None, help="runs per command (default 5, --quick 3)")
    parser.add_argument("--only", default="", help="only the cases whose label contains this text")
    parser.add_argument("--bytecode", action="store_true", help="keep compiled bytecode (in a temporary folder)")
    parser.add_argument("--numba", action="store_true", help="also numba's share of the bank's op, step by step")
    args = parser.parse_args()
    repeat = args.repeat or (3 if args.quick else 5)
    print(f"whole process, median of {repeat}; load {os.getloadavg()[0]:.1f} (2 cores)")
    unwritten = os.environ.get("PYTHONDONTWRITEBYTECODE") and not args.bytecode
    print(
        "bytecode: "
        + ("not written (PYTHONDONTWRITEBYTECODE), netc's modules compile in every run" if unwritten else "kept")
    )
    print(
        f"{'case':26s} {'netc wall':>10s} {'cpu':>8s} {'ngspice wall':>13s} {'cpu':>8s} {'ratio wall':>11s} {'cpu':>7s}"
    )
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        decks(folder, bank=100 if args.quick else 1000)
        env = None
        if args.bytecode:
            env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
            env["PYTHONPYCACHEPREFIX"] = str(folder / "pycache")
        for case in cases():
            if args.only not in case.label:
                continue
            wall, cpu = timed(command(case, folder), repeat=repeat, cwd=ROOT, env=env, warm=args.bytecode)
            line = f"{case.label:26s} {wall:9.3f}s {cpu:7.3f}s"
            if case.ngspice_deck:
                reference, reference_cpu = ngspice_timed(folder / case.ngspice_deck, repeat=repeat)
                line += (
                    f" {reference:12.3f}s {reference_cpu:7.3f}s {wall / reference:10.2f}x {cpu / reference_cpu:6.2f}x"
                )
            print(line, flush=True)
        if args.numba:
            numba_share(folder / "bank.cir")
    print(f"load {os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    main()
