"""ngspice 39's reading of a deck: whether it accepts it, which devices it builds, its op and its AC.

The deck runs as written (its circuit cards, with its own first ``.ac`` card
or :data:`DEFAULT_SWEEP`), under a control block of ``listing e``, ``op`` and
``run``; nothing of netc takes part. ``listing e`` prints the circuit as
ngspice flattened it, which decides what kind of circuit the deck is: a
resistor whose value depends on a current or an ``E ... VALUE=`` source
appear there as the B sources ngspice makes of them, POLY sources as XSPICE
models, and a subcircuit defined but never used does not appear at all.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from tests.support import ngspice

__all__ = ["DEFAULT_SWEEP", "INVALID", "LINEAR", "LINEAR_DEVICES", "NONLINEAR", "Reference", "run_reference"]

#: the AC sweep of a deck without an ``.ac`` card of its own: 1 Hz to 1 GHz
DEFAULT_SWEEP = ".ac dec 10 1 1g"

#: device letters of a lumped linear circuit: R, C, L, K, independent and linear controlled sources
LINEAR_DEVICES = frozenset("rclkviefgh")

#: kinds of deck: only lumped linear devices; other devices too; ngspice itself refuses the deck
LINEAR, NONLINEAR, INVALID = "linear", "non-linear", "ngspice refuses"

#: what the other device letters are, for the report
DEVICE_NAMES = {
    "a": "XSPICE model",
    "b": "behavioural source",
    "d": "diode",
    "j": "JFET",
    "m": "MOSFET",
    "n": "OSDI device",
    "o": "lossy line",
    "p": "coupled lines",
    "q": "BJT",
    "s": "switch",
    "t": "transmission line",
    "u": "RC line",
    "w": "switch",
    "y": "transmission line",
    "z": "MESFET",
}

_LISTED = re.compile(r"^\s*(\d+)\s*:\s*(\S+)", re.MULTILINE)
_SIGNAL = re.compile(r"^([vi])\((.+)\)$")
_EXPANDED = re.compile(r"^[a-z]\.(.+)$")  # ngspice's name of an element inside an instance: v.x1.v2


@dataclass(frozen=True)
class Reference:
    """ngspice's answers for one deck.

    Attributes
    ----------
    failure : str or None
        ngspice's error when it could not read the deck; everything else is empty then.
    devices : frozenset of str
        The device letters of the flattened circuit (``r``, ``c``, ``d``, ...).
    op_failure, ac_failure : str or None
        ngspice's error when its operating point (a singular matrix: a node
        without a DC path) or its AC analysis failed.
    op : dict
        Every node voltage ``v(n)`` and every branch current ``i(x)`` ngspice keeps
        (V, L, E, H), named as netc names them (``i(x1.v2)`` for ngspice's
        ``i(v.x1.v2)``) -> value [V or A].
    freqs : ndarray
        The AC sweep's frequencies [Hz].
    ac : dict
        The same signals -> complex response over ``freqs``.
    own_sweep : bool
        Whether the sweep is the deck's own ``.ac`` card.
    """

    failure: str | None
    devices: frozenset[str] = frozenset()
    op_failure: str | None = None
    ac_failure: str | None = None
    op: dict[str, float] = field(default_factory=dict)
    freqs: np.ndarray = field(default_factory=lambda: np.zeros(0))
    ac: dict[str, np.ndarray] = field(default_factory=dict)
    own_sweep: bool = False

    @property
    def kind(self) -> str:
        """:data:`LINEAR`, :data:`NONLINEAR` or :data:`INVALID`."""
        if self.failure is not None:
            return INVALID
        return LINEAR if self.devices <= LINEAR_DEVICES else NONLINEAR

    @property
    def other_devices(self) -> list[str]:
        """What makes the circuit more than lumped and linear, by name (``["BJT", "diode"]``)."""
        return sorted(
            {DEVICE_NAMES.get(letter, f"{letter.upper()} device") for letter in self.devices - LINEAR_DEVICES}
        )


def run_reference(path: Path, *, timeout: float) -> Reference:
    """ngspice's reading of the deck at ``path``, run in the deck's folder (for its includes).

    Two runs: ``listing e`` and ``op``; then the AC sweep under ``.options
    noopac``, which spares a linear circuit the operating point (its AC
    response does not depend on it), so that a deck whose DC equations are
    singular still has an AC reference.

    Raises
    ------
    tests.support.ngspice.NgspiceError
        When ngspice does not finish within ``timeout`` seconds.
    """
    title, cards = ngspice.deck_cards(path.read_text(errors="replace"), keep=[".ac"])
    sweep = [card for card in cards if card.strip() and card.split()[0].lower() == ".ac"]
    circuit = [card for card in cards if card not in sweep]
    first = ngspice.run_deck(title, circuit, ["op"], setup=["listing e"], timeout=timeout, cwd=path.parent)
    devices = frozenset(_devices(first.stdout))
    if not devices:
        return Reference(first.failure or "ngspice read no circuit")
    op_failure, op = _plot(first, "operating point")
    second = ngspice.run_deck(
        title, [*circuit, *(sweep or [DEFAULT_SWEEP]), ".options noopac"], ["run"], timeout=timeout, cwd=path.parent
    )
    ac_failure, ac = _plot(second, "ac analysis")
    return Reference(
        None,
        devices,
        op_failure,
        ac_failure,
        {signal: float(values[0].real) for signal, values in _signals(op).items()},
        ac["frequency"].real.copy() if "frequency" in ac else np.zeros(0),
        _signals(ac),
        bool(sweep),
    )


def _plot(run: ngspice.DeckRun, name: str) -> tuple[str | None, dict[str, np.ndarray]]:
    """(failure, vectors) of a run that should have written the one plot ``name``."""
    names = [plot.lower() for plot, _ in run.plots]
    failure = run.failure or (None if names == [name] else f"ngspice wrote the plots {names}, not {name!r}")
    return failure, ({} if failure else run.plots[0][1])


def _devices(listing: str) -> set[str]:
    """The device letters of ``listing e``'s output (line 1, the title, is not a device)."""
    return {name[0].lower() for number, name in _LISTED.findall(listing) if number != "1" and name[0].isalpha()}


def _signals(vectors: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The node voltages and branch currents of a plot, named as netc names them."""
    found = {}
    signals = [name for name in vectors if _SIGNAL.match(name)]
    if len(signals) == 2 and "v(all)" in signals and np.array_equal(*(vectors[name] for name in signals)):
        del signals[signals.index("v(all)")]  # ngspice 39's write adds a copy of a plot's only vector as v(all)
    for name in signals:
        values = vectors[name]
        match = _SIGNAL.match(name)
        if match is None:
            continue
        kind, inner = match.groups()
        if kind == "i" and (expanded := _EXPANDED.match(inner)) is not None:
            inner = expanded[1]
        found[f"{kind}({inner})"] = values
    return found
