"""Meyer's gate capacitances, as ngspice's ``DEVqmeyer`` computes them for its MOS levels 1 to 3.

Meyer's model gives the gate-source, gate-drain and gate-bulk capacitances
as functions of the bias, without a charge they derive from (so it does not
conserve charge). ngspice's ``DEVqmeyer`` returns *half* of each (the
transient integration adds the halves at the new and the previous time
point); at an operating point, and so in ``.op`` and ``.ac``, each
capacitance is twice the half plus the constant overlap capacitance.

`half_capacitances` is a compiled scalar kernel
(`netc.compiler.devices.compiled`) that a MOSFET kernel calls per instance.

References
----------
J. E. Meyer, "MOS models and circuit simulation", RCA Review 32, 1971.
"""

from __future__ import annotations

from .compiled import kernel

__all__ = ["half_capacitances"]

_MAGIC_VDS = 0.025  # ngspice's floor of vdsat in the Meyer equations [V]


@kernel
def half_capacitances(vgs, vgd, von, vdsat, phi, cox):
    """Half of Meyer's gate-source, gate-drain and gate-bulk capacitances [F] of one MOSFET.

    Parameters
    ----------
    vgs, vgd : float
        Gate-source and gate-drain voltages [V], n-type terms, source and
        drain in the device's own orientation (swapped when vds < 0).
    von, vdsat : float
        Threshold and saturation voltages at this bias [V].
    phi : float
        Surface potential [V].
    cox : float
        Gate oxide capacitance of the channel, ``Cox W Leff`` [F].

    Returns
    -------
    capgs, capgd, capgb : float
        In accumulation (``vgs - von <= -phi``) all the oxide faces the bulk;
        through depletion and weak inversion (up to ``vgs - von = 0``) it
        moves to the channel, which splits it between source and drain in
        the triode region (``vds < vdsat``) and gives it all to the source
        in saturation.
    """
    vgst = vgs - von
    if vdsat < _MAGIC_VDS:
        vdsat = _MAGIC_VDS
    vds = vgs - vgd
    split_gs, split_gd = 1.0, 0.0  # saturated: the channel's charge belongs to the source
    if vds < vdsat:
        vddif = 2.0 * vdsat - vds
        vddif1 = vdsat - vds
        vddif2 = vddif * vddif
        split_gd = 1.0 - vdsat * vdsat / vddif2
        split_gs = 1.0 - vddif1 * vddif1 / vddif2
    if vgst <= -phi:  # accumulation
        return 0.0, 0.0, cox / 2
    if vgst <= -phi / 2:  # depletion
        return 0.0, 0.0, -vgst * cox / (2 * phi)
    if vgst <= 0:  # weak inversion
        weak = vgst * cox / (1.5 * phi) + cox / 3
        return weak * split_gs, weak * split_gd, -vgst * cox / (2 * phi)
    if vgst > 0:  # strong inversion
        return cox * split_gs / 3, cox * split_gd / 3, 0.0
    return 0.0, 0.0, 0.0  # a NaN bias: no region
