"""The MNA descriptor of a deck whose plain cards stay columns is the descriptor of its element objects.

`netc.compiler.mna.assemble` stamps a block of plain R, C, L, V and I cards
from its columns (`netc.netlist.element_store.Selection`), making objects
only for the sources. Compared here, array for array: the descriptor of a
circuit read with blocks, then of the same circuit once every element is
made (the object path), on random circuits (`tests.support.circuits`),
bench ladders, lines and meshes, and decks that mix plain cards with
subcircuits, devices, K couplings and controlled sources; and a big plain
deck's `netc.ac` that makes no element object but its source.
"""

from __future__ import annotations

from contextlib import contextmanager

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import netc
from bench.ladders import rc_ladder, rlc_ladder
from bench.shapes import busy_line, random_network, rc_mesh
from netc.compiler import build_descriptor
from netc.netlist import bulk
from netc.netlist.circuit import stored_elements
from netc.netlist.diagnostics import NetcError
from netc.netlist.element_store import Elements
from tests.support.circuits import circuits

_MATRICES = ("E", "A", "B", "C", "F", "D")


@contextmanager
def _blocks():
    """Every deck read with blocks of plain cards, however short."""
    saved, bulk.MIN_LINES = bulk.MIN_LINES, 0
    try:
        yield
    finally:
        bulk.MIN_LINES = saved


def _arrays(matrix) -> tuple:
    """A matrix as exact arrays: CSR's index arrays and data, or the dense array."""
    if hasattr(matrix, "indptr"):
        return matrix.shape, matrix.dtype, matrix.indptr, matrix.indices, matrix.data
    return (np.asarray(matrix),)


def _compiled(circuit, outputs):
    """The descriptor of ``circuit``, or the text of the error that refuses it."""
    try:
        return build_descriptor(circuit, outputs)
    except NetcError as exc:
        return [str(d) for d in exc.diagnostics]


def assert_same_descriptor(text: str, outputs=None, *, read=lambda text: netc.parse(text, "deck.cir")) -> bool:
    """The column path's descriptor (or error) of ``text`` is the object path's; whether the deck had blocks.

    ``read`` makes the circuit of ``text`` (`netc.load` reads a file's name).
    """
    with _blocks():
        circuit = read(text)
    stored = stored_elements(circuit)
    columns = _compiled(circuit, outputs)
    circuit.elements  # (every element made: from here on the assembly reads objects)  # noqa: B018
    objects = _compiled(circuit, outputs)
    if isinstance(objects, list):
        assert columns == objects
    else:
        for name in _MATRICES:
            found, expected = _arrays(getattr(columns, name)), _arrays(getattr(objects, name))
            assert len(found) == len(expected) and all(map(np.array_equal, found, expected)), name
        assert (columns.unknowns, columns.inputs, columns.outputs) == (
            objects.unknowns,
            objects.inputs,
            objects.outputs,
        )
        assert len(columns.sources) == len(objects.sources)
        assert all(map(lambda a, b: a is b, columns.sources, objects.sources))  # (the objects made once)
    return type(stored) is Elements


_MIXED = """mixed deck
.subckt rcx a b
R1 a m 1k
C1 m b 1n
.ends
V1 in 0 DC 1 AC 1
R1 in n1 100
C1 n1 0 1n
L1 n1 n2 1u
L2 n2 0 2u
K1 L1 L2 0.5
X1 n2 n3 rcx
E1 n4 0 n3 0 2
R2 n4 n5 1k
H1 n6 0 V1 10
R3 n6 0 1k
G1 n5 0 n1 0 1m
F1 n5 0 V1 2
I1 0 n5 AC 1m
R4 n5 0 2k
C2 n5 0 1p
D1 n5 0 dmod
.model dmod d is=1e-14
V2 n7 0 5
R5 n7 0 1e3
"""
#: the mixed deck without its subcircuit (whose directives keep every card of a deck out of blocks)
_FLAT = _MIXED.replace(".subckt rcx a b\nR1 a m 1k\nC1 m b 1n\n.ends\n", "").replace("X1 n2 n3 rcx", "R9 n2 n3 1k")


@pytest.mark.parametrize(
    "text",
    [
        rc_ladder(300),
        rlc_ladder(200),
        busy_line(150, source="DC 0 AC 1"),
        rc_mesh(12, source="DC 0 AC 1"),
        random_network(80, source="DC 0 AC 1"),
        _MIXED,
        _MIXED.replace("D1 n5 0 dmod\n", ""),
        _FLAT,
        _FLAT.replace("D1 n5 0 dmod\n", ""),
        "zero\nV1 1 0 1\nR1 1 2 0\nR2 2 0 1k\nC1 2 0 1n\nR3 2 0 0\n",
    ],
    ids=[
        "rc ladder",
        "rlc ladder",
        "line",
        "mesh",
        "random network",
        "mixed",
        "mixed linear",
        "flat",
        "flat linear",
        "bad",
    ],
)
def test_a_deck_compiles_the_same_from_columns_and_from_objects(text):
    assert assert_same_descriptor(text) == (".subckt" not in text)


@settings(deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(circuits(max_nodes=8), st.booleans())
def test_a_random_circuit_compiles_the_same_from_columns_and_from_objects(circuit, every_node):
    outputs = [f"v({node})" for node in circuit.nodes] if every_node else None
    assert assert_same_descriptor(circuit.text, outputs)


def test_a_big_plain_deck_s_ac_makes_no_element_object_but_its_source(monkeypatch):
    cards = ["V2 x 0 5", "Rx x n3000 1k", ".ac dec 5 1 1e6", ".save v(n3000)"]  # (V2: a plain card, a source)
    circuit = netc.parse(rc_ladder(3000, analyses=cards), "ladder.cir")
    stored = stored_elements(circuit)

    def refused(self):
        raise AssertionError("the elements were made")

    monkeypatch.setattr(Elements, "materialized", refused)
    freqs, responses = netc.ac(circuit)
    monkeypatch.undo()
    assert type(stored) is Elements and stored._made is None and list(stored._rows) == [6001]  # V2 alone was made
    # the object path's answer (a direct solve of the same MNA, elements made)
    circuit.elements  # noqa: B018
    _, expected = netc.ac(circuit)
    assert np.array_equal(responses["v(n3000)"], expected["v(n3000)"])
    assert len(freqs) == 31
