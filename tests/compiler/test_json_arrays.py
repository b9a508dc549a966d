"""``json_text`` writes numpy arrays as the lists they hold: the same numbers, the same layout, NaN as null."""

from __future__ import annotations

import json

import numpy as np

from netc.compiler.exporters.jsontext import json_text

VALUES = [1e16, 1e-5, 123.0, 0.1, -0.0, 5e-324, 1.7976931348623157e308, 2.5e-7, 1.6576e-23, 1 / 3]


def test_an_array_is_written_as_its_list_with_every_number_exact():
    values = np.array(VALUES + [float("nan"), float("inf")])
    document = {"x": values, "every other": values[::2], "n": np.arange(3), "flags": np.array([True, False])}
    text = json_text(document)
    data = json.loads(text)
    assert data["x"] == VALUES + [None, None]  # equal floats, bit for bit, as json reads them back
    assert data["every other"] == (VALUES + [None, None])[::2]
    assert data["n"] == [0, 1, 2] and data["flags"] == [True, False]
    listed = json_text(
        {"x": values.tolist(), "every other": values[::2].tolist(), "n": [0, 1, 2], "flags": [True, False]}
    )
    assert [line.split(":")[0] for line in text.splitlines()] == [line.split(":")[0] for line in listed.splitlines()]
    assert '"n": [0, 1, 2]' in text  # the C encoder's separators


def test_float32_is_written_as_python_writes_it_and_2d_arrays_nest():
    assert json.loads(json_text(np.array([0.1], dtype=np.float32))) == [float(np.float32(0.1))]
    text = json_text({"m": np.array([[1.0, 2.0], [3.0, float("nan")]])})
    assert json.loads(text) == {"m": [[1.0, 2.0], [3.0, None]]}
    assert text == json_text({"m": [[1.0, 2.0], [3.0, float("nan")]]})


def test_scalar_floats_are_written_as_json_dumps_writes_them():
    """A mapping of many scalars (an operating point's device vectors) takes a fast path: same text as json's."""
    document = {f"v{k}": value for k, value in enumerate(VALUES + [np.float64(0.1), 7, True, None, "s"])}
    expected = json.dumps({key: float(v) if isinstance(v, float) else v for key, v in document.items()}, indent=2)
    assert json_text(document) == expected + "\n"
    assert json.loads(json_text({"x": float("nan"), "y": -float("inf")})) == {"x": None, "y": None}
