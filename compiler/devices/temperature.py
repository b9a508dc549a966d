"""Physical constants and the temperature laws ngspice 39 applies to every junction.

The constants are ngspice's own (``const.h``, CODATA 2014), so that thermal
voltages and temperature adjustments agree with it to the last digits.
Temperatures are in kelvin here; the cards and the public entry points speak
degrees Celsius (``.temp``, ``TNOM``) and convert with :data:`KELVIN`.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "BOLTZMANN",
    "CHARGE",
    "KELVIN",
    "REFTEMP",
    "K_OVER_Q",
    "EPS0",
    "EPS_OXIDE",
    "EPS_SILICON",
    "thermal_voltage",
    "silicon_gap",
    "potential_shift",
    "junction_at",
    "saturation_current_at",
]

BOLTZMANN = 1.38064852e-23  #: J/K
CHARGE = 1.6021766208e-19  #: C
KELVIN = 273.15  #: 0 °C in K
REFTEMP = 300.15  #: 27 °C in K, ngspice's reference temperature
K_OVER_Q = BOLTZMANN / CHARGE  #: V/K
EPS0 = 8.854214871e-12  #: F/m, as ngspice writes it in the MOS level-1 defaults
EPS_OXIDE = 3.9 * EPS0  #: F/m, SiO2
EPS_SILICON = 11.7 * EPS0  #: F/m
_GAP_AT_REFTEMP = 1.1150877  # eV, ngspice's band gap of silicon at 300.15 K


def thermal_voltage(temp):
    """kT/q [V] at ``temp`` [K]."""
    return K_OVER_Q * temp


def silicon_gap(temp):
    """Band gap of silicon [eV] at ``temp`` [K] (Varshni's fit, as ngspice uses it)."""
    return 1.16 - (7.02e-4 * temp * temp) / (temp + 1108)


def potential_shift(temp):
    """ngspice's ``pbfact`` [V]: the band-gap term of a built-in potential at ``temp`` [K].

    A junction potential ``pb`` measured at ``tnom`` becomes
    ``(temp/REFTEMP) * pbo + potential_shift(temp)`` with
    ``pbo = (pb - potential_shift(tnom)) / (tnom/REFTEMP)``.
    """
    arg = -silicon_gap(temp) / (2 * BOLTZMANN * temp) + _GAP_AT_REFTEMP / (BOLTZMANN * (REFTEMP + REFTEMP))
    return -2 * thermal_voltage(temp) * (1.5 * np.log(temp / REFTEMP) + CHARGE * arg)


def junction_at(potential, capacitance, grading, *, tnom, temp):
    """A depletion junction's potential [V] and zero-bias capacitance [F] at ``temp``.

    ngspice's law for diodes, BJT and FET junctions: the potential follows the
    band gap (:func:`potential_shift`) and the capacitance scales by
    ``1 + grading * (4e-4 (T - REFTEMP) - (pb(T) - pbo) / pbo)``, first undone
    at ``tnom`` and then applied at ``temp``. At ``temp == tnom`` both come back
    unchanged (to rounding).

    Parameters
    ----------
    potential : float or ndarray
        Built-in potential at ``tnom`` [V] (VJ, PB, VJE, ...).
    capacitance : float or ndarray
        Zero-bias capacitance (or capacitance per area) at ``tnom``.
    grading : float or ndarray
        Grading coefficient (M, MJ, MJE, ...).
    tnom, temp : float or ndarray
        Measurement and device temperatures [K].

    Returns
    -------
    potential, capacitance : ndarray
        At ``temp``, in the units given.
    """
    fact1, fact2 = tnom / REFTEMP, temp / REFTEMP
    pbo = (potential - potential_shift(tnom)) / fact1
    gmaold = (potential - pbo) / pbo
    capacitance = capacitance / (1 + grading * (4e-4 * (tnom - REFTEMP) - gmaold))
    potential_t = fact2 * pbo + potential_shift(temp)
    gmanew = (potential_t - pbo) / pbo
    return potential_t, capacitance * (1 + grading * (4e-4 * (temp - REFTEMP) - gmanew))


def saturation_current_at(saturation, emission, gap, exponent, *, tnom, temp):
    """A junction's saturation current [A] at ``temp`` [K] (diode IS; BJT IS, ISE, ISC):

    ``IS * exp(((T/TNOM - 1) EG / vt + XTI ln(T/TNOM)) / N)`` with ``vt`` at ``temp``
    (a BJT's IS takes ``N = 1``; its ISE and ISC take NE and NC).
    """
    factlog = (temp / tnom - 1) * gap / thermal_voltage(temp) + exponent * np.log(temp / tnom)
    return saturation * np.exp(factlog / emission)
