"""Every kind at any voltage a diverging Newton iterate may bring: no warning, no exception, and finite
results wherever the currents themselves are finite in double precision."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from netc.compiler.devices import bjt, diode, jfet, mos1
from netc.compiler.devices.models import resolve_model

KINDS = {
    "D": (diode, resolve_model("D", {"BV": 5.0, "CJO": 1e-12, "TT": 1e-9, "RS": 1.0}), 1),
    "NPN": (
        bjt,
        resolve_model("NPN", {"IKF": 0.1, "VAF": 50, "IRB": 1e-4, "RB": 10, "TF": 1e-9, "XTF": 2, "VTF": 1}),
        6,
    ),
    "PNP": (bjt, resolve_model("PNP", {"ISS": 1e-16, "CJS": 1e-12, "NKF": 0.7, "IKR": 0.1}), 6),
    "NMOS": (mos1, resolve_model("NMOS", {"TOX": 2e-8, "CJ": 1e-4, "GAMMA": 0.4, "LAMBDA": 0.02}), 3),
    "PJF": (jfet, resolve_model("PJF", {"CGS": 1e-12, "B": 0.8, "LAMBDA": 0.01}), 2),
}
voltages = st.lists(st.floats(-1e3, 1e3, allow_nan=False), min_size=6, max_size=6)


@pytest.mark.parametrize("name", KINDS)
@given(st.lists(voltages, min_size=1, max_size=8))
def test_any_bias_evaluates_quietly(name, rows):
    kind, card, controls = KINDS[name]
    v = np.array(rows)[:, :controls]
    devices = kind.build([card] * len(v))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ev = kind.evaluate(devices, v)
        options = {"von": ev.vectors["von"]} if kind is mos1 else {}
        limited, _ = kind.limit(devices, v, kind.initial(devices), **options)
    assert np.isfinite(limited).all()
    moderate = (np.abs(v) < 15).all(axis=1)  # below exp's overflow at a junction
    for array in (ev.current, ev.conductance, ev.charge, ev.capacitance):
        assert np.isfinite(array[moderate]).all()
