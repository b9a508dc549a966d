"""Directives: parameters, analyses, outputs, initial conditions, options."""

import pytest

import netc
from netc.netlist.circuit import AcSweep, DcSweep, InitialCondition, OperatingPoint, Transient
from netc.netlist.diagnostics import LimitError
from netc.netlist.limits import Limits
from netc.netlist.signals import Signal

from .ngspice_probe import device_values, needs_ngspice

RC = "V1 in 0 DC 1 AC 1\nR1 in out 1k\nC1 out 0 1u\n"


def parse(cards):
    return netc.parse("t\n" + RC + cards + "\n")


def errors(cards):
    with pytest.raises(netc.NetlistError) as caught:
        parse(cards)
    return [(d.span.line if d.span else None, d.message) for d in caught.value.errors]


# ---- .param: ngspice 39 numparam, recorded with `op` and `show r : resistance` -----

PARAM_DECK = """.param a=1k
.param b={a*2}
.param a=3k
R2 out 0 {a}
R3 out 0 {b}
R4 out 0 {c}
.param c=5"""


def test_param_last_definition_counts_everywhere_and_forward_references_work():
    # ngspice 39: R2 = 3000, R3 = 6000 (b uses the final a), R4 = 5 (c defined below)
    ckt = parse(PARAM_DECK)
    assert [ckt.element(n).resistance for n in ("R2", "R3", "R4")] == [3000.0, 6000.0, 5.0]
    assert any("defined again" in w.message and w.span.line == 7 for w in ckt.warnings)


@needs_ngspice
@pytest.mark.ngspice
def test_param_semantics_agree_with_ngspice():
    found = device_values(RC + PARAM_DECK, ["@r2[resistance]", "@r3[resistance]", "@r4[resistance]"])
    ckt = parse(PARAM_DECK)
    assert [ckt.element(n).resistance for n in ("R2", "R3", "R4")] == pytest.approx(list(found.values()))


def test_param_values_braced_quoted_bare_numbers_and_bare_expressions():
    ckt = parse(".param w=2k x={w/2} y='w*2' z=1meg q=w*3\nR2 out 0 {w+x+y+z+q}")
    assert ckt.element("R2").resistance == pytest.approx(2000 + 1000 + 4000 + 1e6 + 6000)


def test_param_names_are_case_insensitive():
    assert parse(".param Rval=2k\nR2 out 0 {rVAL}").element("R2").resistance == 2000.0


def test_param_cycle_is_an_error_naming_the_cycle():
    # ngspice 39 refuses it too ("circular parameter dependency")
    [(line, message)] = errors(".param a={b} b={c}\n.param c={a}\nR2 out 0 {a}")
    assert line == 5 and "a -> b -> c -> a" in message


def test_param_referring_to_itself_is_a_cycle():
    [(_, message)] = errors(".param a={a+1}")
    assert "a -> a" in message


def test_long_parameter_chain_is_a_limit_error():
    chain = "\n".join(f".param p{k}={{p{k + 1}+1}}" for k in range(50)) + "\n.param p50=0"
    with pytest.raises(LimitError):
        netc.parse("t\n" + RC + chain, limits=Limits(max_param_depth=20))
    assert netc.parse("t\n" + RC + chain + "\nR2 out 0 {p0}").element("R2").resistance == 50.0


def test_undefined_parameter_is_an_error_at_its_position():
    [(line, message)] = errors("R2 out 0 {2*nope}")
    assert line == 5 and message == "R2: undefined parameter 'nope' in {2*nope}"


def test_parameters_are_evaluated_even_when_unused():
    [(line, message)] = errors(".param broken={1/0}")
    assert line == 5 and "division by zero" in message


# ---- analyses ----------------------------------------------------------------------


def test_tran_forms():
    assert parse(".tran 1u 1m").analyses == (Transient(1e-6, 1e-3),)
    assert parse(".tran 1u 1m 0.1m 2u uic").analyses == (Transient(1e-6, 1e-3, 1e-4, 2e-6, True),)
    assert parse(".tran 1us 1ms UIC").analyses == (Transient(1e-6, 1e-3, uic=True),)


@pytest.mark.parametrize("card", [".tran 0 1m", ".tran 1u 0", ".tran 1u 1m 2m", ".tran 1u 1m -1"])
def test_tran_with_impossible_times_is_an_error(card):
    [(line, message)] = errors(card)
    assert line == 5 and message.startswith(".tran:")


def test_ac_forms():
    assert parse(".ac dec 10 1 1meg").analyses == (AcSweep("dec", 10, 1.0, 1e6),)
    assert parse(".AC OCT 3 10 1k").analyses == (AcSweep("oct", 3, 10.0, 1e3),)
    assert parse(".ac lin 101 0 100").analyses == (AcSweep("lin", 101, 0.0, 100.0),)


@pytest.mark.parametrize("card", [".ac dec 0 1 1k", ".ac dec 2.5 1 1k", ".ac dec 10 0 1k", ".ac lin 10 1k 1"])
def test_ac_with_an_impossible_sweep_is_an_error(card):
    [(line, _)] = errors(card)
    assert line == 5


def test_mhz_on_an_ac_sweep_is_milli_and_warned():
    ckt = parse(".ac dec 10 0.1m 1MHz")
    assert ckt.analyses[0].fstop == pytest.approx(1e-3)
    assert "milli" in ckt.warnings[0].message


def test_dc_sweep_of_a_source():
    assert parse(".dc v1 0 5 0.5").analyses == (DcSweep("V1", 0.0, 5.0, 0.5),)


def test_nested_dc_sweep_keeps_both_the_second_outside():
    ckt = parse("I2 out 0 1m\n.dc V1 0 5 1 I2 0 1m 1u")
    assert ckt.analyses == (DcSweep("V1", 0.0, 5.0, 1.0, sweep2=DcSweep("I2", 0.0, 1e-3, 1e-6)),)
    assert not ckt.warnings


@pytest.mark.parametrize("card", [".dc R1 0 5 1", ".dc nothing 0 5 1", ".dc V1 0 5 0", ".dc V1 0 5 -1"])
def test_dc_sweep_of_anything_but_a_source_or_with_a_bad_step_is_an_error(card):
    [(line, _)] = errors(card)
    assert line == 5


def test_op_and_several_analyses_keep_their_order():
    ckt = parse(".op\n.tran 1u 1m\n.op")
    assert ckt.analyses == (OperatingPoint(), Transient(1e-6, 1e-3), OperatingPoint())
    assert ckt.analysis(OperatingPoint) is ckt.analyses[2]


def test_analysis_values_may_use_parameters():
    assert parse(".param tstop=2m\n.tran {tstop/100} {tstop}").analyses == (Transient(2e-5, 2e-3),)


# ---- outputs, initial conditions, options ---------------------------------------------


def test_print_probe_and_save_keep_v_and_i_signals_in_order_without_repeats():
    ckt = parse(".print tran v(out) v(in,out) i(V1)\n.probe V(OUT) i(r1)\n.save v(in)")
    assert ckt.outputs == (
        Signal("v", "out"),
        Signal("v", "in", "out"),
        Signal("i", "V1"),
        Signal("i", "R1"),
        Signal("v", "in"),
    )


def test_print_ground_and_gnd_read_as_node_zero():
    assert parse(".print v(out,gnd)").outputs == (Signal("v", "out", "0"),)


@pytest.mark.parametrize("item, form", [("vdb(out)", "db"), ("vm(out)", "m"), ("VP(out)", "p")])
def test_vector_forms_are_kept_with_their_form(item, form):
    ckt = parse(f".print ac {item}")
    assert ckt.outputs == (Signal("v", "out", None, None, form),) and not ckt.warnings


@pytest.mark.parametrize("item", ["all", "@r1[i]", "vx(out)"])
def test_other_output_forms_are_warned_and_ignored(item):
    ckt = parse(f".print ac {item}")
    assert ckt.outputs == () and "ignored" in ckt.warnings[0].message and ckt.warnings[0].span.column == 11


@pytest.mark.parametrize("card", [".print v(nowhere)", ".print i(R99)", ".save i(V1) v(in,x)"])
def test_outputs_naming_unknown_nodes_or_elements_are_errors(card):
    [(line, _)] = errors(card)
    assert line == 5


def test_initial_conditions_take_the_node_spelling():
    ckt = parse(".ic v(OUT)=0.5 v(in)=1")
    assert ckt.initial_conditions == (InitialCondition("out", 0.5), InitialCondition("in", 1.0))


def test_initial_condition_on_an_unknown_node_is_warned_and_dropped():
    ckt = parse(".ic v(zz)=1")
    assert ckt.initial_conditions == () and ckt.warnings[0].span.line == 5


def test_options_and_temp_are_kept_and_unknown_options_warned():
    ckt = parse(".options reltol=1e-4 method=gear noacct\n.option foo=3\n.temp 50")
    assert ckt.options == (("reltol", 1e-4), ("method", "gear"), ("noacct", True), ("foo", 3.0), ("temp", 50.0))
    [warning] = ckt.warnings
    assert (warning.span.line, warning.span.column) == (6, 9) and "unknown option 'foo'" in warning.message


def test_global_nodes_are_not_renamed_inside_subcircuits():
    ckt = parse(".global vdd\n.subckt s a\nR1 a vdd 1k\n.ends\nV2 vdd 0 5\nX1 out s")
    assert ckt.element("X1.R1").nodes == ("out", "vdd")


@pytest.mark.parametrize("card", [".tran 1u 1m", ".print v(a)", ".options reltol=1", ".ic v(a)=1", ".op"])
def test_analyses_outputs_and_options_inside_a_subcircuit_are_errors(card):
    [(line, message)] = errors(f".subckt s a\nR1 a 0 1\n{card}\n.ends\nX1 out s")
    assert line == 7 and "top level" in message


def test_a_vector_form_of_a_missing_node_is_warned_and_dropped():
    # such forms were dropped with every vector form before netc read them; a corpus deck prints one
    ckt = parse(".print ac vdb(out) vdb(nowhere) im(R99)")
    assert ckt.outputs == (Signal("v", "out", None, None, "db"),)
    assert [w.span.column for w in ckt.warnings] == [20, 33] and "no such node" in ckt.warnings[0].message
