"""SPICE numbers as ngspice 39 reads them, and the warnings for its classic traps.

Two readings exist in ngspice and both are kept:

* a **card value** (``R1 1 2 4k7``, read by ngspice's ``INPevaluate``): sign,
  mantissa, exponent ``e`` or Fortran ``d``, one scale factor (T G MEG K M MIL
  U N P F, any case; ``µ`` is micro), then any letters, which are ignored.
  ``4k7`` is 4000, ``1a`` is 1 (ngspice 39 has no atto), ``1MIL`` is 25.4e-6.
* a **number inside an expression** (``{4.7k}``, read by ngspice's numparam):
  no ``d`` exponent, no MIL (``{1mil}`` is 1e-3: ``m`` then ignored letters),
  and digits after the letters (``{4k7}``) are an error.

Every value keeps what ngspice builds; `value_warnings` says when that is
probably not what the author meant.
"""

from __future__ import annotations

import re
import sys
from dataclasses import dataclass

__all__ = [
    "is_scale_or_unit",
    "Number",
    "read_number",
    "read_expression_number",
    "value_warnings",
    "range_warning",
    "out_of_range",
    "MICRO_SIGN",
    "OHM_SIGNS",
]

MICRO_SIGN = "\u00b5"
#: Greek capital omega and the ohm sign; ngspice ignores both as trailing letters
OHM_SIGNS = ("\u03a9", "\u2126")

_SCALES = {
    "t": 12, "g": 9, "meg": 6, "k": 3, "m": -3, "u": -6, MICRO_SIGN: -6,
    "n": -9, "p": -12, "f": -15,
}  # fmt: skip
_MIL = 25.4e-6

_CARD_NUMBER = re.compile(  # a Fortran exponent takes no sign: ngspice splits 1d-3 at the sign
    r"(?P<sign>[+-]?)(?P<mant>\d+\.?\d*|\.\d+)(?:[eE](?P<exp>[+-]?\d+)|[dD](?P<dexp>\d+))?(?P<rest>.*)",
    re.DOTALL,
)
_EXPR_NUMBER = re.compile(
    r"(?P<mant>\d+\.?\d*|\.\d+)(?:[eE](?P<exp>[+-]?\d+))?(?P<rest>.*)",
    re.DOTALL,
)

#: unit words ngspice ignores, by the quantity they name
_UNITS = {
    "resistance": ("ohm", "ohms", "r"),
    "capacitance": ("f", "farad", "farads"),
    "inductance": ("h", "henry", "henries", "henrys"),
    "voltage": ("v", "volt", "volts"),
    "current": ("a", "amp", "amps", "ampere", "amperes"),
    "conductance": ("s", "mho", "mhos", "siemens", "a/v"),
    "time": ("s", "sec", "second", "seconds"),
    "frequency": ("hz",),
    "ratio": ("v/v", "a/a"),
    "length": ("m", "meter", "meters", "metre", "metres"),
}
_UNIT_NAMES = {
    "resistance": "a resistance", "capacitance": "a capacitance", "inductance": "an inductance",
    "voltage": "a voltage", "current": "a current", "conductance": "a transconductance",
    "time": "a time", "frequency": "a frequency", "ratio": "a gain", "length": "a length",
}  # fmt: skip
_ALL_UNITS = {unit for units in _UNITS.values() for unit in units}


@dataclass(frozen=True)
class Number:
    """A number read from text.

    Attributes
    ----------
    value : the number ngspice builds, in SI units
    mantissa : the part before the scale factor (sign and exponent applied)
    scale : the scale factor as written, lower case (``""``, ``"k"``, ``"meg"``...)
    rest : the characters after the scale factor, which ngspice ignores
    underflow : True when non-zero digits read as 0 (``1e-400``): the
        number is below what double precision holds
    """

    value: float
    mantissa: float
    scale: str
    rest: str
    underflow: bool = False


def _split_scale(letters: str, *, mil: bool) -> tuple[str, str]:
    if letters[:1] == MICRO_SIGN:  # before lower(): the micro sign lowers to Greek mu
        return MICRO_SIGN, letters[1:]
    low = letters.lower()
    if low.startswith("meg"):
        return "meg", letters[3:]
    if mil and low.startswith("mil"):
        return "mil", letters[3:]
    if low[:1] in _SCALES:
        return low[:1], letters[1:]
    return "", letters


def _compose(mant: str, exp: str | None, scale: str, sign: str = "") -> tuple[float, float]:
    exponent = int(exp) if exp else 0
    mantissa = float(f"{sign}{mant}e{exponent}")
    if scale == "mil":
        return mantissa * _MIL, mantissa
    return float(f"{sign}{mant}e{exponent + _SCALES.get(scale, 0)}"), mantissa


def read_number(text: str) -> Number | None:
    """Read a card value the way ngspice does, or None when ``text`` is not one.

    ``+`` or ``-`` after the number (``1k-2``, ``1d-3``) make it unreadable:
    ngspice splits such a word into two numbers; and ngspice refuses
    operators (``9k*x``).

    Examples
    --------
    >>> read_number("4k7").value, read_number("1d3").value, read_number("10uF").value
    (4000.0, 1000.0, 1e-05)
    """
    match = _CARD_NUMBER.fullmatch(text)
    if match is None or any(c in match["rest"] for c in "+-*/^%"):
        return None
    scale, rest = _split_scale(match["rest"], mil=True)
    value, mantissa = _compose(match["mant"], match["exp"] or match["dexp"], scale, match["sign"])
    return Number(value, mantissa, scale, rest, _underflow(value, match["mant"]))


def read_expression_number(text: str) -> Number | str:
    """Read a number inside an expression (ngspice numparam); a message when it cannot be read.

    Examples
    --------
    >>> read_expression_number("4.7k").value
    4700.0
    >>> read_expression_number("4k7")
    "cannot read '4k7' inside an expression (ngspice rejects digits after letters); write 4.7k"
    """
    match = _EXPR_NUMBER.fullmatch(text)
    if match is None:
        return f"cannot read the number {text!r}"
    rest = match["rest"]
    if any(c.isdigit() for c in rest):
        return f"cannot read {text!r} inside an expression (ngspice rejects digits after letters); {_digits_hint(text)}"
    scale, rest = _split_scale(rest, mil=False)
    value, mantissa = _compose(match["mant"], match["exp"], scale)
    return Number(value, mantissa, scale, rest, _underflow(value, match["mant"]))


def _underflow(value: float, mantissa: str) -> bool:
    return value == 0.0 and any(c in "123456789" for c in mantissa)


def out_of_range(text: str) -> str:
    """The message for a number too large for double precision (``1e309``, ``1e300meg``)."""
    return f"'{text}' is too large: double precision ends at 1.8e308"


def range_warning(number: Number, text: str) -> tuple[str, str] | None:
    """A (message, hint) pair when ``number`` is too small for double precision, else None.

    Below 2.2e-308 doubles keep fewer digits (``1e-320``), and below 5e-324
    none at all: ``1e-400`` reads as 0, as ngspice reads it.
    """
    if number.underflow:
        return f"'{text}' is too small for double precision and reads as 0", "check the exponent and the scale factor"
    if number.value != 0.0 and abs(number.value) < sys.float_info.min:
        return (f"'{text}' is below 2.2e-308, where double precision loses digits; it reads as {number.value:g}",
                "check the exponent and the scale factor")  # fmt: skip
    return None


def value_warnings(number: Number, text: str, quantity: str | None) -> list[tuple[str, str | None]]:
    """The traps ``number`` (written as ``text``) falls into, as (message, hint) pairs.

    Parameters
    ----------
    number : the number as read
    text : the word it was read from
    quantity : what the value is ("resistance", "capacitance", "inductance",
        "voltage", "current", "conductance", "time", "frequency", "ratio",
        "length"),
        or None when mixed (waveform parameters): only the traps that need
        no context are checked then
    """
    shown = f"{number.value:g}"
    rest = number.rest
    problem = range_warning(number, text)
    if problem:
        return [problem]
    if "\u03bc" in text:
        return [(f"'{text}' reads as {shown}: ngspice ignores the Greek letter mu", "write u for micro")]
    found = []
    if number.scale == MICRO_SIGN:
        found.append((f"'{text}': the micro sign is read as u (micro)", "write u instead of \u00b5"))
    if any(sign in rest for sign in OHM_SIGNS):
        found.append((f"'{text}': the ohm sign is ignored, as every unit is", "leave units out, or write ohm"))
        rest = rest.replace(OHM_SIGNS[0], "ohm").replace(OHM_SIGNS[1], "ohm")
    if any(c.isdigit() for c in rest):
        found.append((f"'{text}' reads as {shown}: ngspice ignores '{rest}'", _digits_hint(text)))
        return found
    low = rest.lower()
    mantissa = f"{number.mantissa:g}"
    if _mega_meant(number, text, quantity):
        found.append((f"'{text}' is {shown} (M means milli, not mega)", f"did you mean MEG? write {mantissa}MEG{rest}"))
    elif number.scale == "f" and quantity == "capacitance" and low in ("", "arad", "arads"):
        found.append((f"'{text}' is {shown} F: F means femto, not farad", f"for {mantissa} farad write {mantissa}"))
        return found
    if quantity is not None and low and low not in _UNITS[quantity]:
        if low in _ALL_UNITS:
            found.append(
                (f"the unit in '{text}' does not fit {_UNIT_NAMES[quantity]}; ngspice ignores it and reads {shown}",
                 "check the value and leave the unit out"))  # fmt: skip
        else:
            found.append((f"'{rest}' in '{text}' is ignored; the value is {shown}", None))
    return found


def is_scale_or_unit(word: str) -> bool:
    """Whether ``word`` (letters only) is a scale factor, a unit, or a scale factor and a unit (``uF``)."""
    number = read_number("1" + word)
    return number is not None and (not number.rest or number.rest.lower() in _ALL_UNITS)


def _mega_meant(number: Number, text: str, quantity: str | None) -> bool:
    """Whether an M (milli) reads as the mega its writer meant: a capital M (``10M``,
    ``2.2MOhm``, ``5MHz``) on a resistance or before ohm or Hz, at least 1 milli.

    A lowercase m is how milli is written (``10m``, ``10mOhm`` on a current-sense
    resistor), so it is taken at its word.
    """
    scale_at = len(text) - len(number.rest) - 1
    capital = 0 <= scale_at < len(text) and text[scale_at] == "M"
    unit = number.rest.lower() in ("ohm", "ohms", "hz")
    return number.scale == "m" and capital and number.mantissa >= 1 and (quantity == "resistance" or unit)


def _digits_hint(text: str) -> str:
    match = re.fullmatch(r"([+-]?\d+)([a-zA-Z]+)(\d+)", text)
    if match and match[2].lower() == "d":
        return f"write {match[1]}e{match[3]}"
    if match:
        return f"write {match[1]}.{match[3]}{match[2]}"
    return "write the value as one number"
