"""The noise sources of a circuit: where each injects its current into the MNA equations, and its spectrum.

A noise source is a current generator between two nodes (or any pattern of
MNA rows), uncorrelated with every other one, with a one-sided power
spectral density S(f) [A^2/Hz]; the generators of one element kind come as
one `NoiseSources`, a column per generator, so that a circuit of 10^4
resistors costs a few array operations. ngspice's models (``resnoise.c``,
``nevalsrc.c``): a resistor R at temperature T has thermal noise 4 k T / R,
T being the circuit's temperature plus the resistor's ``dtemp=``; a
resistor with ``noisy=0`` and every ideal source is noiseless. Each element
kind with noise has one function in `NOISE_MODELS`: each returns (element
names, injection pattern, PSD(f)). The devices of a non-linear circuit,
whose small-signal circuit holds no device, bring theirs from their
operating point (`netc.compiler.devices.noise`) in the same form.
"""

from __future__ import annotations

from collections.abc import Callable, Collection
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from netc.netlist import elements as el

from .unknowns import GROUND_INDEX, Unknowns

__all__ = ["BOLTZMANN", "KELVIN", "NoiseSources", "NOISE_MODELS", "between", "noise_sources"]

#: Boltzmann's constant [J/K], ngspice's value
BOLTZMANN = 1.38064852e-23
#: 0 degrees C in kelvin
KELVIN = 273.15


@dataclass(frozen=True)
class NoiseSources:
    """Uncorrelated noise generators of one element kind and noise kind, column by column.

    Attributes
    ----------
    elements : the element each generator belongs to (contributions are summed per element)
    kind : what noise they are (``"thermal"``, ``"shot"``, ``"flicker"``)
    pattern : (N, k) sparse; column j holds the current each MNA row receives per unit of generator j's
    density : f [Hz] (1-D) -> (k, f.size) array of each generator's one-sided PSD [A^2/Hz] (read only:
        a white spectrum may be a broadcast view)
    """

    elements: tuple[str, ...]
    kind: str
    pattern: sp.csc_array
    density: Callable[[np.ndarray], np.ndarray]

    def without(self, names: Collection[str]) -> NoiseSources | None:
        """These generators less those of the elements ``names``; None when none is left."""
        keep = np.array([name not in names for name in self.elements], dtype=bool)
        if keep.all():
            return self
        if not keep.any():
            return None
        density = self.density
        return NoiseSources(tuple(n for n, k in zip(self.elements, keep) if k), self.kind,
                            sp.csc_array(self.pattern[:, np.flatnonzero(keep)]), lambda f: density(f)[keep])  # fmt: skip


def between(index: Unknowns, a: np.ndarray, b: np.ndarray) -> sp.csc_array:
    """Columns of currents leaving nodes ``a`` and entering nodes ``b`` (ground rows dropped)."""
    k = np.arange(a.size)
    rows, cols, values = (
        np.concatenate([a, b]),
        np.concatenate([k, k]),
        np.concatenate([-np.ones(a.size), np.ones(b.size)]),
    )
    keep = rows != GROUND_INDEX
    return sp.csc_array((values[keep], (rows[keep], cols[keep])), shape=(index.size, a.size))


def _resistor_noise(resistors: list[el.Resistor], index: Unknowns, temperature: float) -> list[NoiseSources]:
    resistors = [r for r in resistors if r.noisy is not False]
    if not resistors:
        return []
    celsius = np.array([temperature if r.noise_temperature is None else r.noise_temperature for r in resistors])
    level = 4.0 * BOLTZMANN * (celsius + KELVIN) / np.abs(np.array([r.resistance for r in resistors]))
    pattern = between(index, index.nodes(resistors, "n_pos"), index.nodes(resistors, "n_neg"))
    density = lambda f: np.broadcast_to(level[:, None], (level.size, np.size(f)))  # noqa: E731 - white noise
    return [NoiseSources(tuple(r.name for r in resistors), "thermal", pattern, density)]


#: element class -> its noise generators, called with (its elements, unknowns, circuit temperature [degrees C])
NOISE_MODELS: dict[type, Callable[[list, Unknowns, float], list[NoiseSources]]] = {
    el.Resistor: _resistor_noise,
}


def noise_sources(index: Unknowns, *, temperature: float = 27.0) -> list[NoiseSources]:
    """Every noise generator of the circuit behind ``index``, grouped by element kind.

    Parameters
    ----------
    index : the numbering of the circuit's MNA unknowns
    temperature : the circuit's temperature [degrees C] (``.temp``)

    Examples
    --------
    >>> import netc
    >>> ckt = netc.parse("r\\nI1 0 1 AC 1\\nR1 1 0 1k\\nR2 1 0 1k noisy=0\\n")
    >>> [(g.elements, g.kind, f"{g.density(np.ones(1))[0, 0]:.4e}") for g in noise_sources(Unknowns(ckt))]
    [(('R1',), 'thermal', '1.6576e-23')]
    """
    found = []
    for cls, model in NOISE_MODELS.items():
        elements = index.of(cls)
        if elements:
            found.extend(model(elements, index, temperature))
    return found
