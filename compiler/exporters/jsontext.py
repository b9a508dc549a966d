"""JSON text as netc writes it: objects indented, arrays of plain values on one line.

The data are those of ``json.dumps(value, indent=2)``; only the layout and
the speed differ. ``json.dump`` with an indent runs Python's pure-Python
encoder and puts every number of an array on a line of its own, so a
response of a million points became a million lines written at Python's
pace. Here objects, and arrays that hold objects or arrays, are laid out by
two-space indentation, and an array of numbers, strings, booleans and nulls
is one line encoded by the C encoder. JSON has no NaN or infinity: they are
written as null, so the text is strict JSON.

A 1-D numpy array of floats, integers or booleans is such an array too,
written as its list would be; it is encoded by orjson, whose shortest
round-trip numbers are Python's numbers, written
much faster than Python's own repr (some spelled differently: ``2.5e-7``
where Python writes ``2.5e-07``). The analyses whose output holds millions
of numbers (``NoiseSpectrum.to_json(arrays=True)``) hand over their arrays.
"""

from __future__ import annotations

import json
import math

import numpy as np
import orjson

__all__ = ["json_text", "write_json_text"]

_ENCODER = json.JSONEncoder(allow_nan=False)
_NESTED = (dict, list, tuple)


def json_text(value) -> str:
    """``value`` (dicts, lists, tuples, str, numbers, bools, None) as strict, indented JSON and a newline.

    Examples
    --------
    >>> print(json_text({"time": [0.0, 0.5, float("nan")], "outputs": {"v(2)": [1, 2]}}), end="")
    {
      "time": [0.0, 0.5, null],
      "outputs": {
        "v(2)": [1, 2]
      }
    }
    """
    parts: list[str] = []
    write_json_text(value, parts.append)
    return "".join(parts)


def write_json_text(value, write) -> None:
    """`json_text` of ``value``, handed piece by piece to ``write`` (a stream's ``write``): a response of
    tens of millions of numbers is never held as one string."""
    _write(value, 0, write)
    write("\n")


def _write(value, level: int, emit) -> None:
    if isinstance(value, np.ndarray):
        if value.ndim == 1 and value.dtype.isnative and value.dtype.kind in "fiub":
            emit(_array(value))
            return
        value = value.tolist()
    if isinstance(value, dict):
        items = [(_key(key), item) for key, item in value.items()]
    elif isinstance(value, (list, tuple)) and any(isinstance(item, _NESTED) for item in value):
        items = [(None, item) for item in value]
    else:
        emit(_plain(value))
        return
    opening, closing = ("{", "}") if isinstance(value, dict) else ("[", "]")
    if not items:
        emit(opening + closing)
        return
    inner = "\n" + "  " * (level + 1)
    emit(opening)
    for index, (key, item) in enumerate(items):
        emit(("," if index else "") + inner + ("" if key is None else _ENCODER.encode(key) + ": "))
        _write(item, level + 1, emit)
    emit("\n" + "  " * level + closing)


def _plain(value) -> str:
    """A scalar or an array of scalars on one line; NaN and infinities as null."""
    if isinstance(value, float) and math.isfinite(value):  # the encoder's own spelling, without its call
        return float.__repr__(value)
    try:
        return _ENCODER.encode(value)
    except ValueError:  # a NaN or an infinity
        if isinstance(value, (list, tuple)):
            return _ENCODER.encode([_finite(item) for item in value])
        return _ENCODER.encode(_finite(value))


def _array(value: np.ndarray) -> str:
    """A 1-D array of numbers or booleans on one line, by orjson (NaN and infinities as null).

    Floats are written as float64, as Python writes them (orjson writes a float32 with float32's digits).
    """
    if value.dtype.kind == "f" and value.dtype != np.float64:
        value = value.astype(np.float64)
    text = orjson.dumps(np.ascontiguousarray(value), option=orjson.OPT_SERIALIZE_NUMPY)
    return text.replace(b",", b", ").decode()  # the C encoder's separator; numbers hold no comma


def _finite(value):
    return None if isinstance(value, float) and not math.isfinite(value) else value


def _key(key) -> str:
    """An object key as JSON writes it: strings as they are, other scalars as their JSON text."""
    if isinstance(key, str):
        return key
    if isinstance(key, float) and not math.isfinite(key):
        raise ValueError(f"the key {key!r} has no JSON form")
    return _ENCODER.encode(key)
