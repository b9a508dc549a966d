"""The garbage collector is held off while a netlist is read, and left as it was found."""

import gc

import pytest

import netc
from netc.netlist.collector import collector_paused


def test_reading_leaves_the_collector_enabled():
    assert gc.isenabled()
    netc.parse("rc\nV1 1 0 1\nR1 1 2 1k\nC1 2 0 1u\n")
    assert gc.isenabled()


def test_an_error_leaves_the_collector_enabled():
    with pytest.raises(netc.NetlistError):
        netc.parse("bad\nR1 1 2 1k 5 6 7 8 9\n")
    assert gc.isenabled()


def test_a_collector_turned_off_stays_off():
    gc.disable()
    try:
        netc.parse("rc\nV1 1 0 1\nR1 1 0 1k\n")
        with collector_paused():
            pass
        assert not gc.isenabled()
    finally:
        gc.enable()


def test_nested_pauses_restore_the_outer_state():
    with collector_paused():
        with collector_paused():
            assert not gc.isenabled()
        assert not gc.isenabled()  # the inner block found it off and leaves it off
    assert gc.isenabled()


def test_a_big_read_ends_with_one_full_collection_and_a_small_one_does_not():
    before = gc.get_stats()[2]["collections"]
    with collector_paused():
        kept = [[k] for k in range(300_000)]  # young, tracked objects (the elements of a big read)
    assert gc.get_stats()[2]["collections"] == before + 1
    assert gc.get_count()[0] < 1000  # walked and promoted: nothing young is left to walk again
    with collector_paused():
        small = [[k] for k in range(100)]
    assert gc.get_stats()[2]["collections"] == before + 1
    assert len(kept) + len(small) == 300_100
