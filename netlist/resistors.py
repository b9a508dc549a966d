"""ngspice's resistor instance parameters: ``ac=``, ``m=``, ``scale=``, ``tc1=`` (``tc=``), ``tc2=``, ``tce=``, ``temp=``, ``dtemp=``.

``Rname n+ n- [R] [model] [l=L] [w=W] [ac=Rac] [m=M] [scale=S] [tc1=T1] [tc2=T2] [tce=TE] [temp=T | dtemp=D] [noisy=0]``,
read as ngspice 39 reads it (``restemp.c``; each rule checked with
``ngspice -b``, the tests record the decks)::

    dT     = (T if temp= is given, else the circuit's temperature + D) - tnom   [degrees C]
    factor = 1.01 ** (TE dT) when tce= is given, else 1 + T1 dT + T2 dT**2
    DC resistance = R factor S / M,   AC resistance = Rac factor S / M  (Rac defaults to R)

The circuit's temperature is the last ``.temp`` or ``.options temp=`` (27 by
default) and tnom the model's ``TNOM``, else the last ``.options tnom=`` (27).
A ``.model R`` card (`netc.netlist.resistor_models`) gives R when the card
does not, and T1, T2 and TE when the card gives none of them; TE given on
either wins over T1 and T2. ``temp=`` makes ngspice
ignore ``dtemp=``. The element keeps the two resistances, as ngspice does:
``resistance`` for the operating point, DC sweeps and the transient,
``ac_resistance`` for the small-signal analyses (`for_ac`): the AC and noise
analyses, and the models compiled from the circuit (state space, transfer
functions, impedances), which are small-signal models and agree with the AC
analysis. A time response computed through a model starts from `for_dc`.
A resistance of its own for AC is warned about at the card.

For the noise analysis (ngspice's ``resnoise.c``, checked with ``ngspice -b``)
``noisy=0`` makes the resistor noiseless (``noisy``), and its thermal noise
is that of the circuit's temperature plus ``dtemp=`` (``noise_temperature``,
None when that is the circuit's own): ``temp=`` sets the resistance's
temperature but not the noise's, as in ngspice.
"""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

from .diagnostics import Diagnostic, NetlistError, Span, warning
from .resistor_models import geometric_resistance

__all__ = ["Conditions", "NOMINAL_TEMPERATURE", "resistor_values", "for_ac", "for_dc"]

#: ngspice's nominal temperature [degrees C]
NOMINAL_TEMPERATURE = 27.0


class Conditions(NamedTuple):
    """The circuit's temperature and the nominal one (``.temp``, ``.options temp= tnom=``), in degrees C."""

    temperature: float = NOMINAL_TEMPERATURE
    nominal: float = NOMINAL_TEMPERATURE


def resistor_values(
    values: dict, conditions: Conditions, what: str, span: Span | None
) -> tuple[dict, list[Diagnostic]]:
    """The resistor's fields (``resistance``, ``ac_resistance``) from its card's values, and warnings.

    ``values`` holds the evaluated card: ``resistance`` (absent when a model
    gives it) and any of ``ac_resistance``, ``m``, ``scale``, ``tc1``, ``tc2``,
    ``tce``, ``temp``, ``dtemp``, ``noisy``, ``length``, ``width`` and ``model``
    (the parameters of its ``.model R`` card, `netc.netlist.resistor_models`).
    ``what`` names the element in messages (``"X1.R1: "``).

    Raises
    ------
    NetlistError
        At ``span`` when ``m=`` is not positive or ``scale=`` is zero (no resistance follows), or
        when neither the card nor its model gives a resistance.

    Examples
    --------
    >>> resistor_values({"resistance": 1e4, "m": 2.0, "scale": 3.0, "tc1": 0.01, "dtemp": 100.0}, Conditions(), "R1: ", None)
    ({'resistance': 30000.0, 'noise_temperature': 127.0}, [])
    >>> found, _ = resistor_values({"model": {"rsh": 100.0, "tc1": 0.01}, "length": 20e-6, "width": 5e-6}, Conditions(37.0), "R1: ", None)
    >>> round(found["resistance"], 9)  # RSH L / W at 10 degrees above TNOM
    440.0
    """
    found = dict(values)
    model = found.pop("model", None) or {}
    length, width = found.pop("length", None), found.pop("width", None)
    notes = []
    if "resistance" not in found:
        if not model:
            raise NetlistError.at(span, f"{what}no resistance given", "give a value, r=, or a model with RSH or R=")
        found["resistance"], notes = geometric_resistance(model, length, width, what, span)
    if "noisy" in found:
        found["noisy"] = found["noisy"] != 0
    if "dtemp" in found and "temp" not in found:
        found["noise_temperature"] = conditions.temperature + found["dtemp"]
    extras = {key: found.pop(key) for key in ("m", "scale", "tc1", "tc2", "tce", "temp", "dtemp") if key in found}
    coefficients = {key: model[key] for key in ("tc1", "tc2", "tce") if key in model} | {
        key: extras[key] for key in ("tc1", "tc2", "tce") if key in extras
    }
    if not extras and not coefficients and "ac_resistance" not in found:
        return found, notes
    m, scale = extras.get("m", 1.0), extras.get("scale", 1.0)
    if not m > 0:
        raise NetlistError.at(span, f"{what}m={m:g}: the number of resistors in parallel must be positive")
    if scale == 0:
        raise NetlistError.at(span, f"{what}scale=0 leaves no resistance", "scale= multiplies the resistance")
    if "temp" in extras and "dtemp" in extras:
        notes.append(warning(span, f"{what}temp= is given, so dtemp= is ignored, as ngspice ignores it"))
    if not coefficients and ("temp" in extras or "dtemp" in extras):
        notes.append(warning(span, f"{what}temp= and dtemp= change nothing without tc1=, tc2= or tce=",
                             "the resistance is the same at every temperature"))  # fmt: skip
    nominal = model.get("tnom", conditions.nominal)
    if "temp" in extras:
        difference = extras["temp"] - nominal
    else:
        difference = conditions.temperature + extras.get("dtemp", 0.0) - nominal
    if "tce" in coefficients:
        factor = 1.01 ** (coefficients["tce"] * difference)
    else:
        factor = 1.0 + coefficients.get("tc1", 0.0) * difference + coefficients.get("tc2", 0.0) * difference**2
    scaled = factor * scale / m
    found["resistance"] *= scaled
    if "ac_resistance" in found:
        found["ac_resistance"] *= scaled
        if found["ac_resistance"] != found["resistance"]:
            notes.append(warning(span, f"{what}the AC resistance ac= ({found['ac_resistance']:g} ohm) is used by the AC "
                                 f"and noise analyses and by the small-signal models (compile, tf, impedance); the "
                                 f"operating point, DC sweeps and the transient use {found['resistance']:g} ohm, "
                                 f"as in ngspice"))  # fmt: skip
        else:
            del found["ac_resistance"]
    return found, notes


def for_ac(circuit):
    """``circuit`` as its AC analysis sees it: every resistor at its ``ac=`` resistance.

    The same circuit when no resistor has one of its own.
    """
    if not circuit.ac_resistances:
        return circuit
    elements = circuit.elements
    swapped = tuple(
        dataclasses.replace(e, resistance=e.ac_resistance, ac_resistance=None)
        if getattr(e, "ac_resistance", None) is not None
        else e
        for e in elements
    )
    return dataclasses.replace(circuit, elements=swapped)


def for_dc(circuit):
    """``circuit`` as its operating point and transient see it: every resistor at its DC resistance only.

    The same circuit when no resistor has an ``ac=`` resistance of its own;
    a model compiled from the result uses R where `for_ac` would use ac=.
    """
    if not circuit.ac_resistances:
        return circuit
    dropped = tuple(
        dataclasses.replace(e, ac_resistance=None) if getattr(e, "ac_resistance", None) is not None else e
        for e in circuit.elements
    )
    return dataclasses.replace(circuit, elements=dropped)
