"""Meyer's gate capacitances, as ngspice's ``DEVqmeyer`` computes them for its MOS levels 1 to 3.

Meyer's model gives the gate-source, gate-drain and gate-bulk capacitances
as functions of the bias, without a charge they derive from (so it does not
conserve charge). ngspice's ``DEVqmeyer`` returns *half* of each (the
transient integration adds the halves at the new and the previous time
point); at an operating point, and so in ``.op`` and ``.ac``, each
capacitance is twice the half plus the constant overlap capacitance.

References
----------
J. E. Meyer, "MOS models and circuit simulation", RCA Review 32, 1971.
"""

from __future__ import annotations

import numpy as np

__all__ = ["half_capacitances"]

_MAGIC_VDS = 0.025  # ngspice's floor of vdsat in the Meyer equations [V]


def half_capacitances(vgs, vgd, von, vdsat, phi, cox):
    """Half of Meyer's gate-source, gate-drain and gate-bulk capacitances [F].

    Parameters
    ----------
    vgs, vgd : ndarray
        Gate-source and gate-drain voltages [V], n-type terms, source and
        drain in the device's own orientation (swapped when vds < 0).
    von, vdsat : ndarray
        Threshold and saturation voltages at this bias [V].
    phi : ndarray
        Surface potential [V].
    cox : ndarray
        Gate oxide capacitance of the channel, ``Cox W Leff`` [F].

    Returns
    -------
    capgs, capgd, capgb : ndarray
    """
    vgst = vgs - von
    vdsat = np.maximum(vdsat, _MAGIC_VDS)
    vds = vgs - vgd
    vddif = 2.0 * vdsat - vds
    vddif1 = vdsat - vds
    vddif2 = vddif * vddif
    triode = vds < vdsat  # below saturation the charge splits between source and drain
    with np.errstate(divide="ignore", invalid="ignore"):
        split_gd = np.where(triode, 1.0 - vdsat * vdsat / vddif2, 0.0)
        split_gs = np.where(triode, 1.0 - vddif1 * vddif1 / vddif2, 1.0)
    accumulation = vgst <= -phi
    depletion = ~accumulation & (vgst <= -phi / 2)
    weak = ~accumulation & ~depletion & (vgst <= 0)
    strong = vgst > 0
    capgb = np.where(accumulation, cox / 2, np.where(depletion | weak, -vgst * cox / (2 * phi), 0.0))
    weak_gs = vgst * cox / (1.5 * phi) + cox / 3
    capgs = np.where(weak, weak_gs * split_gs, np.where(strong, cox * split_gs / 3, 0.0))
    capgd = np.where(weak, weak_gs * split_gd, np.where(strong, cox * split_gd / 3, 0.0))
    return capgs, capgd, capgb
