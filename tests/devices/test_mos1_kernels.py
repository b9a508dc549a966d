"""The level-1 MOSFET's compiled scalar kernels against closed forms at the exact edges of their regions (and,
where the two sides' formulas differ, on the side mos1load.c puts an equality), and the array wrappers' refusal
of controls of the wrong shape."""

from __future__ import annotations

import math

import numpy as np
import pytest

from netc.compiler.devices import mos1
from netc.compiler.devices.meyer import half_capacitances
from netc.compiler.devices.models import resolve_model

COX, PHI = 2e-14, 0.5  # [F], [V]


@pytest.mark.parametrize(
    ("vgst", "expected"),
    [
        (-0.5, (0.0, 0.0, COX / 2)),  # vgst = -phi: still accumulation
        (-0.25, (0.0, 0.0, 0.25 * COX / (2 * PHI))),  # vgst = -phi/2: still depletion, -vgst Cox / 2 phi
        (-0.125, (COX / 6, 0.0, 0.125 * COX / (2 * PHI))),  # weak inversion, saturated: Cox (vgst/1.5 phi + 1/3)
        (0.0, (COX / 3, 0.0, 0.0)),  # vgst = 0: still weak inversion, Cox/3 on the source, none on the bulk
        (1.0, (COX / 3, 0.0, 0.0)),  # strong inversion, saturated
    ],
)
def test_meyer_regions_at_their_edges(vgst, expected):
    """Meyer's capacitances are continuous across these edges: each value is both sides' closed form."""
    von = 0.5  # every vgs - von below is exact
    vgs = von + vgst
    got = half_capacitances(vgs, vgs - 2.0, von, max(vgst, 0.0), PHI, COX)  # vds = 2 V: saturated
    np.testing.assert_allclose(got, expected, rtol=1e-15, atol=0)


def test_meyer_triode_split_and_its_edge():
    von, vdsat = 0.5, 1.0
    vgs = von + vdsat
    # vds = vdsat: saturated (the split applies below it only)
    assert half_capacitances(vgs, vgs - vdsat, von, vdsat, PHI, COX) == (COX / 3, 0.0, 0.0)
    # vds = vdsat/2: (1 - (vdsat - vds)^2 / (2 vdsat - vds)^2) Cox/3 and (1 - vdsat^2 / (2 vdsat - vds)^2) Cox/3
    gs, gd, gb = half_capacitances(vgs, vgs - 0.5, von, vdsat, PHI, COX)
    assert gs == pytest.approx((1 - 0.25 / 2.25) * COX / 3, rel=1e-15)
    assert gd == pytest.approx((1 - 1 / 2.25) * COX / 3, rel=1e-15) and gb == 0.0
    # vdsat below 25 mV is raised to it: at vds = 0 the halves are equal, Cox/4 each
    gs, gd, _ = half_capacitances(vgs, vgs, von, 1e-6, PHI, COX)
    assert gs == pytest.approx(COX / 4, rel=1e-15) and gd == pytest.approx(COX / 4, rel=1e-15)


def test_bulk_diode_at_minus_three_vt_is_the_constant_tail():
    vt, saturation, gmin = 0.025, 1e-14, 1e-12
    assert mos1.bulk_diode(-3 * vt, saturation, vt, gmin) == (gmin * -3 * vt - saturation, gmin)
    current, conductance = mos1.bulk_diode(0.5, saturation, vt, gmin)
    assert current == pytest.approx(saturation * (math.exp(20.0) - 1) + gmin * 0.5, rel=1e-15)
    assert conductance == pytest.approx(saturation * math.exp(20.0) / vt + gmin, rel=1e-15)
    assert mos1.bulk_diode(1e4, saturation, vt, gmin)[0] == pytest.approx(saturation * math.exp(709.0), rel=1e-15)


def test_bulk_charge_at_depcap_is_the_linearised_one():
    bottom, side, pb, fc, mj, mjsw = 1e-12, 2e-13, 0.8, 0.5, 0.5, 0.33
    depcap = fc * pb
    f2, f3 = 3e-12, 4e-12  # any line: the branch taken at depcap is f2 + f3 v
    assert mos1.bulk_charge(depcap, bottom, side, f2, f3, 1e-13, pb, depcap, mj, mjsw) == (
        1e-13 + depcap * (f2 + depcap * (f3 / 2)),
        f2 + f3 * depcap,
    )
    q, c = mos1.bulk_charge(-1.0, bottom, side, f2, f3, 0.0, pb, depcap, mj, mjsw)
    arg = 1 + 1 / pb
    assert c == pytest.approx(bottom * arg**-mj + side * arg**-mjsw, rel=1e-14)
    assert q == pytest.approx(
        pb * (bottom * (1 - arg ** (1 - mj)) / (1 - mj) + side * (1 - arg ** (1 - mjsw)) / (1 - mjsw)), rel=1e-14
    )
    assert mos1.bulk_charge(0.7, 0.0, 0.0, f2, f3, 1.0, pb, depcap, mj, mjsw) == (0.0, 0.0)  # no junction


def _devices(n):
    return mos1.build([resolve_model("NMOS", {"TOX": 2e-8, "CJ": 1e-4, "GAMMA": 0.4})] * n, area_drain=1e-11)


@pytest.mark.parametrize("shape", [(2, 3), (3, 2), (4, 3), (3, 3, 1)])
def test_controls_of_the_wrong_shape_are_refused(shape):
    """The kernels read row k of the controls for instance k: a short array must not be read past its end."""
    d = _devices(3)
    with pytest.raises(ValueError):
        mos1.evaluate(d, np.ones(shape))
    with pytest.raises(ValueError):
        mos1.limit(d, np.ones(shape), np.zeros((3, 3)), von=np.zeros(3))
    with pytest.raises(ValueError):
        mos1.limit(d, np.ones((3, 3)), np.zeros((3, 3)), von=np.zeros(2))


def test_one_row_of_controls_serves_every_instance():
    d = _devices(3)
    row = np.array([[2.0, -1.5, 0.2]])
    one, every = mos1.evaluate(d, row), mos1.evaluate(d, np.repeat(row, 3, axis=0))
    np.testing.assert_array_equal(one.current, every.current)
    np.testing.assert_array_equal(one.capacitance, every.capacitance)
    assert one.vectors.keys() == every.vectors.keys()
