"""1000 ``.step`` points of a course circuit's AC sweep, in process, the MNA structure reused (printed; asserts nothing).

The Sallen-Key low-pass of ``samples/opamp_sallen_key_lowpass.cir`` with R1
(a ``.param``) stepped over 1000 values at the netlist's own ``.ac`` sweep:
read once, each step builds its circuit again with the parameter (`netc.deck`)
and is solved by ``netc.ac_steps`` on the restamped MNA equations. Run: ``python bench/bench_step.py``.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np

import netc
from netc.solvers import sweep_frequencies

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    text = (ROOT / "samples" / "opamp_sallen_key_lowpass.cir").read_text()
    text = text.replace("R1 in a 10k", ".param r1=10k\nR1 in a {r1}")
    deck = netc.deck(text=text)
    points = [{"r1": value} for value in np.linspace(1e3, 100e3, 1000)]
    card = deck.base.analyses[0]
    freqs = sweep_frequencies(card.variation, card.points, card.fstart, card.fstop)
    netc.ac_steps(deck, points[:5], freqs=freqs, outputs=["v(out)"])  # warm up
    start, cpu = time.perf_counter(), time.process_time()
    _, steps = netc.ac_steps(deck, points, freqs=freqs, outputs=["v(out)"])
    elapsed, cpu = time.perf_counter() - start, time.process_time() - cpu
    load = os.getloadavg()[0]
    print(
        f"bench_step: {len(steps)} .step points x {freqs.size} frequencies: {elapsed:.3f} s wall, "
        f"{cpu:.3f} s CPU, load {load:.1f} (target <= 1 s)"
    )


if __name__ == "__main__":
    main()
