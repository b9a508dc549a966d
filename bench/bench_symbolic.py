"""Symbolic H(s) beside lcapy on the same circuits: whole process and in-process, printed, never asserted.

    python bench/bench_symbolic.py [--repeat N] [--lcapy-timeout SECONDS]

Each circuit is solved all-symbolic (every R and C a symbol). "process" is a
fresh interpreter that imports netc (or lcapy), reads the netlist and prints
H(s); "in-process" is the call alone, after the imports, best of ``--repeat``.
lcapy is skipped when it is not installed, and a run past ``--lcapy-timeout``
is reported as such.
"""

from __future__ import annotations

import argparse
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

#: name -> (netlist, input node, output node, lcapy netlist or None when lcapy cannot draw it)
CIRCUITS = {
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

NETC_PROCESS = """
import sys, netc
(h,) = netc.symbolic_transfer_functions(netc.load(sys.argv[1]))
print(len(h.expression))
"""

LCAPY_PROCESS = """
import sys
from lcapy import Circuit
with open(sys.argv[1]) as f:
    circuit = Circuit(f.read())
h = circuit.transfer(sys.argv[2], 0, sys.argv[3], 0)
print(len(str(h)))
"""


def _process(code: str, *args: str, timeout: float) -> float | None:
    start = time.perf_counter()
    try:
        subprocess.run([sys.executable, "-c", code, *args], check=True, capture_output=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    return time.perf_counter() - start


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
    print(
        f"{'circuit':<14} {'netc process':>13} {'netc call':>11} {'lcapy process':>14} {'lcapy call':>12} {'ratio':>8}"
    )
    with tempfile.TemporaryDirectory() as folder:
        for name, (text, source, node, drawing) in CIRCUITS.items():
            deck = Path(folder) / "deck.cir"
            deck.write_text(text)
            netc_process = _process(NETC_PROCESS, str(deck), timeout=600)
            circuit = netc.parse(text)
            netc_call = _best(lambda: netc.symbolic_transfer_functions(circuit)[0].expression, args.repeat)  # noqa: B023
            lcapy_process = lcapy_call = None
            if lcapy is not None and drawing is not None:
                sketch = Path(folder) / "lcapy.net"
                sketch.write_text(drawing)
                lcapy_process = _process(LCAPY_PROCESS, str(sketch), source, node, timeout=args.lcapy_timeout)
                if lcapy_process is not None:
                    lcapy_call = _best(lambda: str(lcapy.Circuit(drawing).transfer(source, 0, node, 0)), 1)  # noqa: B023
            ratio = "" if lcapy_process is None else f"{lcapy_process / netc_process:7.1f}x"
            timed_out = lcapy is not None and lcapy_process is None
            print(
                f"{name:<14} {_fmt(netc_process, 600):>13} {netc_call:10.3f}s "
                f"{(_fmt(lcapy_process, args.lcapy_timeout) if lcapy is not None else 'absent'):>14} "
                f"{'' if lcapy_call is None else f'{lcapy_call:10.3f}s':>12} {ratio or ('timeout' if timed_out else ''):>8}",
                flush=True,
            )


if __name__ == "__main__":
    main()
