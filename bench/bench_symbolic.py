"""Symbolic H(s) beside lcapy on the same circuits: whole process and in-process, printed, never asserted.

    python bench/bench_symbolic.py [--repeat N] [--lcapy-timeout SECONDS]

Each circuit is solved all-symbolic (every R and C a symbol). "process" is a
fresh interpreter that imports netc (or lcapy), reads the netlist and prints
H(s); "call" is the call alone, after the imports, best of ``--repeat``;
"tf text" is a fresh ``netc tf DECK --symbolic`` (the numeric report, then
H(s) in letters with tau, omega_n, zeta and Q), with the modules it loaded.
lcapy is skipped when it is not installed, and a run past ``--lcapy-timeout``
is reported as such. The ratios are lcapy's time over netc's, for the
process (wall clock and CPU) and for the call. Each circuit's targets (issue 20: a 10-section
ladder's process in 1 s, 20 sections in 10 s, a course circuit's call in
100 ms, and at least 10x lcapy's speed on every circuit both can do) are
printed beside its times, with the process's CPU time (user + system), which
a busy machine inflates less than the wall-clock time, the heavy modules the
netc process loaded, and the machine's load average.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def ladder(sections: int) -> str:
    """An RC ladder driven by V1, its output at the far end."""
    cards = [f"R{k} n{k - 1} n{k} 1k\nC{k} n{k} 0 1u" for k in range(1, sections + 1)]
    return "rc ladder\nV1 n0 0 AC 1\n" + "\n".join(cards) + f"\n.print ac v(n{sections})\n.end\n"


SALLEN_KEY = """sallen-key low-pass, unity gain
V1 in 0 AC 1
R1 in a 10k
R2 a b 10k
C1 a out 10n
C2 b 0 10n
E1 out 0 opamp b out
.print ac v(out)
.end
"""

SERIES_RLC = """series RLC, output across C
V1 1 0 AC 1
R1 1 2 3
L1 2 3 1
C1 3 0 0.5
.print ac v(3)
.end
"""

RC_PARAMS = """rc low-pass written with parameters, as a course writes it
.param R=1k C=1u
V1 in 0 AC 1
R1 in out {R}
C1 out 0 {C}
.print ac v(out)
.end
"""

#: name -> (netlist, input node, output node, lcapy netlist or None when lcapy cannot draw it)
CIRCUITS = {
    "RC .param": (RC_PARAMS, "in", "out", "V1 in 0 {v(t)}\nR1 in out R\nC1 out 0 C\n"),
    "series RLC": (SERIES_RLC, "1", "3", "V1 1 0 {v(t)}\nR1 1 2\nL1 2 3\nC1 3 0\n"),
    "Sallen-Key": (
        SALLEN_KEY,
        "in",
        "out",
        "V1 in 0 {v(t)}\nR1 in a\nR2 a b\nC1 a out\nC2 b 0\nE1 out 0 opamp b out\n",
    ),
    **{
        f"RC ladder {n}": (
            ladder(n),
            "n0",
            f"n{n}",
            "V1 n0 0 {v(t)}\n" + "".join(f"R{k} n{k - 1} n{k}\nC{k} n{k} 0\n" for k in range(1, n + 1)),
        )
        for n in (3, 6, 10, 20)
    },
}

#: name -> ("process" or "call", the most seconds issue 20 allows)
TARGETS = {
    "RC ladder 10": ("process", 1.0),
    "RC ladder 20": ("process", 10.0),
    **{name: ("call", 0.1) for name in ("RC .param", "series RLC", "Sallen-Key")},
}

#: the least lcapy-over-netc ratio issue 20 asks for, process and call alike
RATIO_TARGET = 10.0

NETC_PROCESS = """
import json, sys, netc
(h,) = netc.symbolic_transfer_functions(netc.load(sys.argv[1]))
heavy = ("sympy", "scipy", "flint", "numba", "matplotlib")
print(json.dumps({"length": len(h.expression), "loaded": [m for m in heavy if m in sys.modules]}))
"""

#: ``netc tf DECK --symbolic`` (the text report: numeric H(s), then H(s) in letters with its factors) in-process
CLI_PROCESS = """
import contextlib, io, json, runpy, sys
sys.argv = ["netc", "tf", sys.argv[1], "--symbolic"]
with contextlib.redirect_stdout(io.StringIO()):
    try:
        runpy.run_module("netc", run_name="__main__")
    except SystemExit:
        pass
heavy = ("sympy", "scipy", "flint", "numba", "matplotlib")
print(json.dumps({"loaded": [m for m in heavy if m in sys.modules]}))
"""

LCAPY_PROCESS = """
import sys
from lcapy import Circuit
with open(sys.argv[1]) as f:
    circuit = Circuit(f.read())
h = circuit.transfer(sys.argv[2], 0, sys.argv[3], 0)
print(len(str(h)))
"""


def _process(code: str, *args: str, timeout: float) -> tuple[float | None, float, str]:
    """(wall-clock seconds or None past ``timeout``, CPU seconds, last line printed) of a fresh interpreter
    running ``code``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    try:
        done = subprocess.run(
            [sys.executable, "-c", code, *args], check=True, capture_output=True, text=True, timeout=timeout
        )
    except subprocess.TimeoutExpired:
        return None, float("nan"), ""
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    lines = done.stdout.splitlines()
    return wall, after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime, lines[-1] if lines else ""


def _target(name: str, process: float | None, call: float, ratios: tuple[float | None, float | None]) -> str:
    """The issue's targets for this circuit and whether each is met."""
    marks = []
    if name in TARGETS:
        kind, limit = TARGETS[name]
        took = process if kind == "process" else call
        marks.append(f"{kind} <= {limit:g} s: {'met' if took is not None and took <= limit else 'MISSED'}")
    for what, ratio in zip(("process", "call"), ratios):
        if ratio is not None:
            marks.append(f"{what} >= {RATIO_TARGET:g}x: {'met' if ratio >= RATIO_TARGET else 'MISSED'}")
    return "; ".join(marks)


def _ratio(lcapy: float | None, netc: float | None) -> float | None:
    return None if lcapy is None or not netc else lcapy / netc


def _best(function, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def _fmt(seconds: float | None, timeout: float) -> str:
    return f"> {timeout:.0f} s" if seconds is None else f"{seconds:8.3f} s"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--lcapy-timeout", type=float, default=120.0)
    args = parser.parse_args()
    import netc

    try:
        import lcapy
    except ImportError:
        lcapy = None
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())} (1, 5, 15 min), {os.cpu_count()} cores")
    print(
        f"{'circuit':<14} {'netc process':>13} {'(cpu)':>8} {'netc call':>11} {'lcapy process':>14} "
        f"{'(cpu)':>8} {'lcapy call':>12} {'ratio p':>8} {'cpu':>8} {'ratio c':>8}  {'netc loaded':<18} {'tf text':>9}  "
        f"{'tf loaded':<18} targets"
    )
    with tempfile.TemporaryDirectory() as folder:
        for name, (text, source, node, drawing) in CIRCUITS.items():
            deck = Path(folder) / "deck.cir"
            deck.write_text(text)
            netc_process, netc_cpu, printed = _process(NETC_PROCESS, str(deck), timeout=600)
            loaded = ",".join(json.loads(printed)["loaded"]) if printed else "?"
            cli_process, _, printed = _process(CLI_PROCESS, str(deck), timeout=600)
            cli_loaded = ",".join(json.loads(printed)["loaded"]) if printed else "?"
            circuit = netc.parse(text)
            netc_call = _best(lambda: netc.symbolic_transfer_functions(circuit)[0].expression, args.repeat)  # noqa: B023
            lcapy_process = lcapy_call = None
            lcapy_cpu = float("nan")
            if lcapy is not None and drawing is not None:
                sketch = Path(folder) / "lcapy.net"
                sketch.write_text(drawing)
                lcapy_process, lcapy_cpu, _ = _process(
                    LCAPY_PROCESS, str(sketch), source, node, timeout=args.lcapy_timeout
                )
                if lcapy_process is not None:
                    lcapy_call = _best(lambda: str(lcapy.Circuit(drawing).transfer(source, 0, node, 0)), 1)  # noqa: B023
            ratios = (_ratio(lcapy_process, netc_process), _ratio(lcapy_call, netc_call))
            timed_out = lcapy is not None and drawing is not None and lcapy_process is None
            cpu_ratio = lcapy_cpu / netc_cpu if lcapy_process is not None and netc_cpu else None
            shown = [
                f"{r:7.1f}x" if r is not None else ("timeout" if timed_out else "")
                for r in (*ratios[:1], cpu_ratio, *ratios[1:])
            ]
            print(
                f"{name:<14} {_fmt(netc_process, 600):>13} {netc_cpu:7.2f}s {netc_call:10.3f}s "
                f"{(_fmt(lcapy_process, args.lcapy_timeout) if lcapy is not None else 'absent'):>14} {lcapy_cpu:7.2f}s "
                f"{'' if lcapy_call is None else f'{lcapy_call:10.3f}s':>12} {shown[0]:>8} {shown[1]:>8} {shown[2]:>8}  "
                f"{loaded:<18} {_fmt(cli_process, 600):>9}  {cli_loaded:<18} "
                f"{_target(name, netc_process, netc_call, ratios)}",
                flush=True,
            )


if __name__ == "__main__":
    main()
