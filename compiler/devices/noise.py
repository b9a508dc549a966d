"""The noise generators of diodes, BJTs, MOSFETs and JFETs at their operating point, with ngspice 39's equations.

Each device's generators are current sources between two of its nodes
(internal ones where its series resistances make them), uncorrelated, with
the one-sided densities of ngspice's ``dionoise.c``, ``bjtnoise.c``,
``mos1noi.c`` and ``jfetnoi.c`` (q the electron charge, k Boltzmann's
constant, T the circuit temperature, M the multiplier):

- diode, between ``#a`` and the cathode: shot noise 2 q |Id| and flicker
  noise M KF (|Id| / M)^AF / f, Id the junction current (ngspice's ``id``,
  gmin's share included, as ngspice's state holds it); between the anode and
  ``#a`` the thermal noise of RS, 4 k T g AREA M^2, g the series conductance
  of the equations (AREA M / RS): ngspice 39 scales the area and the
  multiplier in again, so its RS noise is that much above 4 k T / (RS / (AREA M));
- BJT: shot noise 2 q |Ic| between ``#c`` and ``#e`` and 2 q |Ib| between
  ``#b`` and ``#e``; flicker noise M KF (|Ib| / M)^AF / f between ``#b`` and
  ``#e``; the thermal noise 4 k T gx of the base resistance between ``b`` and
  ``#b``, gx its bias-dependent conductance (ngspice's ``gx``: IRB and RBM
  make it depend on the base current);
- MOSFET level 1, between ``#d`` and ``#s``: the channel's thermal noise
  4 k T (2/3) |gm| and flicker noise KF |Id|^AF / (f W M Leff Cox^2),
  Leff = L - 2 LD, Cox = 3.9 eps0 / TOX (TOX = 1e-7 m when the model has none,
  as ngspice assumes for its noise);
- JFET, between ``#d`` and ``#s``: thermal noise 4 k T (2/3) |gm| and flicker
  noise M KF (|Id| / M)^AF / f.

- the other series resistances (RC and RE of a BJT, RD and RS of a MOSFET or
  JFET): 4 k T g, g their conductance in the equations.

The series resistances are resistors of the small-signal circuit
(`series_resistors`); their noise is their device's, under its name, in
place of the resistors'. The operating-point values are read from the
devices' evaluation at the point (ngspice's device vectors ``id``, ``ic``,
``ib``, ``gx``, ``gm``, which include M); nothing here evaluates a device.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from netc.compiler.mna.noise import BOLTZMANN, KELVIN, NoiseSources, between
from netc.compiler.mna.unknowns import GROUND_INDEX, Unknowns
from netc.compiler.nonlinear.models import resolve_models

from .temperature import CHARGE, EPS0

__all__ = ["device_noise", "series_resistors", "DEVICE_NOISE"]

#: the oxide thickness ngspice assumes for MOSFET flicker noise when the model has no oxide capacitance [m]
_TOX_NOISE = 1e-7
#: the series resistances of the small-signal circuit, by element kind (``D1.rs`` belongs to D1)
_SERIES = {"diode": ("rs",), "bjt": ("rc", "re"), "mosfet": ("rd", "rs"), "jfet": ("rd", "rs")}


class _Group:
    """One device group at the operating point, as the noise equations read it."""

    def __init__(self, group, evaluation, devices, models, index: Unknowns, unknowns: Sequence[str], temperature):
        self.group = group
        self.names = group.names
        self.roles = group.topology.nodes
        self.rows = np.array([[_row(index, unknowns, int(i)) for i in nodes] for nodes in group.nodes], dtype=int)
        self.vectors = evaluation.vectors
        self.devices, self.models = devices, models
        self.m = np.array([d.m for d in devices], dtype=float)
        self.thermal = 4.0 * BOLTZMANN * (temperature + KELVIN)

    def between(self, index: Unknowns, plus: str, minus: str):
        """The injection pattern of one generator per device between roles ``plus`` and ``minus``."""
        return between(index, self.rows[:, self.roles.index(plus)], self.rows[:, self.roles.index(minus)])

    def series(self, index: Unknowns, attribute: str, terminal: str, scale=1.0) -> NoiseSources:
        """The thermal noise 4 k T g ``scale`` of the series conductance ``attribute`` between ``terminal`` and its inner node."""
        g = np.asarray(getattr(self.group.parameters, attribute), dtype=float)
        return self.sources(index, terminal, f"#{terminal}", "thermal", self.thermal * g * scale)

    def model(self, name: str) -> np.ndarray:
        return np.array([model[name] for model in self.models], dtype=float)

    def flicker(self, current: np.ndarray, scale: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
        """f -> KF |current|^AF / f times ``scale``, ngspice's floor of 1e-38 on |current|."""
        level = self.model("KF") * np.exp(self.model("AF") * np.log(np.maximum(np.abs(current), 1e-38))) * scale
        return lambda f: level[:, None] / np.asarray(f, dtype=float)[None, :]

    def sources(self, index: Unknowns, plus: str, minus: str, kind: str, density) -> NoiseSources:
        if not callable(density):
            level = np.asarray(density, dtype=float)
            density = lambda f: np.broadcast_to(level[:, None], (level.size, np.size(f)))  # noqa: E731 - white noise
        return NoiseSources(tuple(self.names), kind, self.between(index, plus, minus), density)


def _row(index: Unknowns, unknowns: Sequence[str], i: int) -> int:
    """The small-signal circuit's row of the non-linear system's node unknown ``i`` (-1: ground)."""
    return GROUND_INDEX if i < 0 else index.node(unknowns[i][2:-1])


def _shot(current: np.ndarray) -> np.ndarray:
    return 2.0 * CHARGE * np.abs(current)


def _diode(g: _Group, index: Unknowns) -> list[NoiseSources]:
    current = g.vectors["id"]
    area = np.array([d.area if d.area is not None else model["AREA"] for d, model in zip(g.devices, g.models)])
    return [
        g.series(index, "series_conductance", "a", area * g.m**2),
        g.sources(index, "#a", "k", "shot", _shot(current)),
        g.sources(index, "#a", "k", "flicker", g.flicker(current / g.m, g.m)),
    ]


def _bjt(g: _Group, index: Unknowns) -> list[NoiseSources]:
    ic, ib = g.vectors["ic"], g.vectors["ib"]
    return [
        g.series(index, "collector_conductance", "c"),
        g.sources(index, "b", "#b", "thermal", g.thermal * g.vectors["gx"]),
        g.series(index, "emitter_conductance", "e"),
        g.sources(index, "#c", "#e", "shot", _shot(ic)),
        g.sources(index, "#b", "#e", "shot", _shot(ib)),
        g.sources(index, "#b", "#e", "flicker", g.flicker(ib / g.m, g.m)),
    ]


def _mosfet(g: _Group, index: Unknowns) -> list[NoiseSources]:
    tox = g.model("TOX")
    cox = 3.9 * EPS0 / np.where(tox != 0.0, tox, _TOX_NOISE)
    width = np.array([d.width for d in g.devices], dtype=float)
    length = np.array([d.length for d in g.devices], dtype=float) - 2.0 * g.model("LD")
    return [
        g.series(index, "drain_conductance", "d"),
        g.series(index, "source_conductance", "s"),
        g.sources(index, "#d", "#s", "thermal", g.thermal * 2.0 / 3.0 * np.abs(g.vectors["gm"])),
        g.sources(index, "#d", "#s", "flicker", g.flicker(g.vectors["id"], 1.0 / (width * g.m * length * cox**2))),
    ]


def _jfet(g: _Group, index: Unknowns) -> list[NoiseSources]:
    return [
        g.series(index, "drain_conductance", "d"),
        g.series(index, "source_conductance", "s"),
        g.sources(index, "#d", "#s", "thermal", g.thermal * 2.0 / 3.0 * np.abs(g.vectors["gm"])),
        g.sources(index, "#d", "#s", "flicker", g.flicker(g.vectors["id"] / g.m, g.m)),
    ]


#: device kind -> its generators at the operating point (the series resistances' are the resistors')
DEVICE_NOISE: dict[str, Callable[[_Group, Unknowns], list[NoiseSources]]] = {
    "diode": _diode,
    "bjt": _bjt,
    "mosfet": _mosfet,
    "jfet": _jfet,
}


def device_noise(linearization, index: Unknowns, *, temperature: float) -> list[NoiseSources]:
    """The noise generators of every device of a linearized circuit, at its point.

    Parameters
    ----------
    linearization : netc.compiler.linearize.Linearization
        The non-linear circuit, its system and the point.
    index : Unknowns
        The numbering of the small-signal circuit's MNA unknowns (the rows the generators inject into).
    temperature : float
        The circuit's temperature [degrees C] (``.temp``).
    """
    system, x = linearization.system, linearization.x
    circuit = system.circuit
    found: list[NoiseSources] = []
    for group, evaluation in zip(system.groups, system.evaluations(x)):
        devices = [circuit.element(name) for name in group.names]
        models, _ = resolve_models(circuit, devices, system.options)
        g = _Group(group, evaluation, devices, models, index, system.unknowns, temperature)
        found.extend(DEVICE_NOISE[group.kind](g, index))
    return found


def series_resistors(linearization) -> frozenset[str]:
    """The resistors of the small-signal circuit that are devices' series resistances (``D1.rs``, ``Q1.rc``).

    Their noise is their device's (`device_noise`), with ngspice's scaling; the resistors' own is left out.
    """
    return frozenset(
        f"{name}.{suffix}"
        for group in linearization.system.groups
        for name in group.names
        for suffix in _SERIES[group.kind]
    )
