"""The noise sources of a circuit: where each injects its current into the MNA equations, and its spectrum.

A noise source is a current generator between two nodes (or any pattern of
MNA rows), uncorrelated with every other one, with a one-sided power
spectral density S(f) [A^2/Hz]. ngspice's models (``resnoise.c``,
``nevalsrc.c``): a resistor R at temperature T has thermal noise 4 k T / R,
T being the circuit's temperature plus the resistor's ``dtemp=``; a
resistor with ``noisy=0`` and every ideal source is noiseless. Each element
kind with noise has one function in `NOISE_MODELS`, so device noise (shot
noise 2 q |I|, flicker noise KF I^AF / f) plugs in as more entries.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from netc.netlist import elements as el

from .unknowns import GROUND_INDEX, Unknowns

__all__ = ["BOLTZMANN", "KELVIN", "NoiseSource", "NOISE_MODELS", "noise_sources"]

#: Boltzmann's constant [J/K], ngspice's value
BOLTZMANN = 1.38064852e-23
#: 0 degrees C in kelvin
KELVIN = 273.15


@dataclass(frozen=True)
class NoiseSource:
    """One uncorrelated noise generator.

    Attributes
    ----------
    element : the element it belongs to (contributions are summed per element)
    kind : what noise it is (``"thermal"``, ``"shot"``, ``"flicker"``)
    rows : MNA rows its current enters (ground rows are dropped)
    weights : the current entering each row per unit of the generator's current
    density : S(f) [A^2/Hz] of the generator's current, vectorised over frequencies [Hz]
    """

    element: str
    kind: str
    rows: np.ndarray
    weights: np.ndarray
    density: Callable[[np.ndarray], np.ndarray]


def _between(a: int, b: int) -> tuple[np.ndarray, np.ndarray]:
    """Rows and weights of a current leaving node ``a`` and entering node ``b``."""
    pairs = [(row, weight) for row, weight in ((a, -1.0), (b, 1.0)) if row != GROUND_INDEX]
    return np.array([p[0] for p in pairs], dtype=np.int64), np.array([p[1] for p in pairs])


def _resistor_noise(resistor: el.Resistor, index: Unknowns, temperature: float) -> list[NoiseSource]:
    if resistor.noisy is False:
        return []
    celsius = temperature if resistor.noise_temperature is None else resistor.noise_temperature
    level = 4.0 * BOLTZMANN * (celsius + KELVIN) / abs(resistor.resistance)
    rows, weights = _between(index.node(resistor.n_pos), index.node(resistor.n_neg))
    return [NoiseSource(resistor.name, "thermal", rows, weights, lambda f, level=level: np.full(np.shape(f), level))]


#: element class -> its noise generators, called with (element, unknowns, circuit temperature [degrees C])
NOISE_MODELS: dict[type, Callable[[el.Element, Unknowns, float], list[NoiseSource]]] = {
    el.Resistor: _resistor_noise,
}


def noise_sources(index: Unknowns, *, temperature: float = 27.0) -> list[NoiseSource]:
    """Every noise generator of the circuit behind ``index``, in netlist order.

    Parameters
    ----------
    index : the numbering of the circuit's MNA unknowns
    temperature : the circuit's temperature [degrees C] (``.temp``)

    Examples
    --------
    >>> import netc
    >>> ckt = netc.parse("r\\nI1 0 1 AC 1\\nR1 1 0 1k\\nR2 1 0 1k noisy=0\\n")
    >>> [(s.element, s.kind, f"{s.density(1.0):.4e}") for s in noise_sources(Unknowns(ckt))]
    [('R1', 'thermal', '1.6576e-23')]
    """
    found = []
    for element in index.circuit.elements:
        model = NOISE_MODELS.get(type(element))
        if model is not None:
            found.extend(model(element, index, temperature))
    return found
