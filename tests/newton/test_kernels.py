"""The pieces of the compiled Newton iteration against their definitions: the stamp's scatter targets and a
transient's MOSFET evaluation (which leaves out what no time point reads)."""

import numpy as np
import pytest

import netc
from netc.compiler.devices import mos1
from netc.compiler.nonlinear import build_system
from netc.solvers.newton import kernels
from netc.solvers.newton.compiled import group_tuple, outputs

from .test_compiled import random_circuit

#: MOSFETs of both polarities, with and without the internal drain and source, a junction capacitance and a
#: grounded source or bulk
MOSFETS = """mosfets
VDD vdd 0 3.3
M1 d1 g 0 0 nm w=10u l=1u ad=20p as=20p pd=24u ps=24u
M2 d2 g vdd vdd pm w=20u l=1u
M3 d1 d2 s3 0 nm w=5u l=1u
R1 d1 vdd 10k
R2 d2 0 10k
R3 s3 0 1k
VG g 0 1.2
.model nm NMOS(LEVEL=1 VTO=0.7 KP=110u LAMBDA=0.04 GAMMA=0.45 PHI=0.7 RD=10 RS=10 CJ=0.4m CJSW=0.2n MJ=0.4
+ TOX=10n CGSO=0.3n CGDO=0.3n)
.model pm PMOS(LEVEL=1 VTO=-0.8 KP=40u LAMBDA=0.05 GAMMA=0.5 PHI=0.75 TOX=10n CGBO=0.1n)
"""


def _tuples(system):
    return [(group, group_tuple(group, slots, np.zeros(len(group.topology.charges), dtype=bool)))
            for group, slots in zip(system.groups, system.group_slots)]  # fmt: skip


@pytest.mark.parametrize("text", [MOSFETS] + [random_circuit(seed) for seed in range(4)])
def test_the_stamp_targets_are_the_slots_of_each_entrys_four_node_pairs(text):
    # entry (n, b, k) goes to (plus of b, plus of k), (plus, minus), (minus, plus), (minus, minus) of instance n
    system = build_system(netc.parse(text))
    grounded = []
    for group, arrays in _tuples(system):
        slots, controls = arrays[8], group.control_ends
        for ends, found in ((group.current_ends, arrays[15]), (group.charge_ends, arrays[16])):
            n = np.arange(len(group))[:, None, None]
            b, k = np.arange(ends.shape[1])[None, :, None], np.arange(controls.shape[1])[None, None, :]
            expected = np.stack([slots[n, ends[0][b], controls[0][k]], slots[n, ends[0][b], controls[1][k]],
                                 slots[n, ends[1][b], controls[0][k]], slots[n, ends[1][b], controls[1][k]]], axis=-1)  # fmt: skip
            assert found.shape == (len(group), ends.shape[1], controls.shape[1], 4), group.kind
            np.testing.assert_array_equal(found, expected, err_msg=group.kind)
        assert (arrays[15] >= 0).any(), group.kind
        grounded.append((arrays[15] < 0).any())
    assert any(grounded) or text != MOSFETS  # the grounded sources and bulks: -1, which the stamp skips


def test_a_transients_mosfet_evaluation_is_the_full_one_but_for_what_a_time_point_does_not_read():
    # the same limited controls, currents, charges and derivatives, bit for bit, and von; no small-signal
    # Jacobian and no other .op vector (their arrays keep what they held)
    system = build_system(netc.parse(MOSFETS))
    (group, arrays), *_ = [(g, a) for g, a in _tuples(system) if g.kind == "mosfet"]
    rng = np.random.default_rng(7)
    von_row = mos1._VECTORS.index("von")
    for trial in range(20):
        old = rng.uniform(-4, 4, size=(len(group), 3))
        new = old + rng.uniform(-3, 3, size=old.shape) * (trial % 4 != 0)
        previous = group.evaluate(old, 1e-12)
        v, limited, full = group.limit_and_evaluate(new, old, previous, 1e-12)
        out = outputs(group)
        for array in out[2:8]:
            array[...] = 1.5  # a marker: what the kernel does not write keeps it
        out[8][:] = new
        kernels.limit_and_evaluate(arrays, (old.copy(), previous.vectors["von"].copy()), out, 1e-12)
        np.testing.assert_array_equal(out[0], v)
        np.testing.assert_array_equal(out[1], limited)
        for found, expected in zip((out[2], out[3], out[5], out[6]),
                                   (full.current, full.conductance, full.charge, full.capacitance)):  # fmt: skip
            np.testing.assert_array_equal(found, expected)
        np.testing.assert_array_equal(out[7][von_row], full.vectors["von"])
        assert np.all(out[4] == 1.5) and np.all(np.delete(out[7], von_row, axis=0) == 1.5)
        assert not np.array_equal(full.vectors["id"], out[7][0])  # the full evaluation does write them
