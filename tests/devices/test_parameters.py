"""Model cards -> parameter sets: names, aliases, issues by name, levels, polarity and derived defaults."""

from __future__ import annotations

import math

import pytest

from netc.compiler.devices.models import MODEL_TYPES, resolve_model
from netc.compiler.devices.parameters import Parameter, ParameterTable, Support
from netc.compiler.devices.temperature import KELVIN


def _issues(card):
    return {(issue.name, issue.severity) for issue in card.issues}


def test_names_are_case_insensitive_and_aliases_reach_the_canonical_name():
    card = resolve_model("d", {"is": 3e-15, "Cj0": 2e-12, "PB": 0.8, "mj": 0.4})
    assert (card["IS"], card["CJO"], card["VJ"], card["M"]) == (3e-15, 2e-12, 0.8, 0.4)
    assert card.given == {"IS", "CJO", "VJ", "M"}
    assert card.issues == ()


def test_an_unknown_parameter_is_a_warning_that_names_it():
    card = resolve_model("D", {"IS": 1e-14, "Bogus": 1.0})
    (issue,) = card.issues
    assert (issue.name, issue.severity) == ("Bogus", "warning")
    assert "BOGUS" in issue.message and "ignored" in issue.message


def test_a_parameter_given_twice_under_two_names_warns_and_the_last_counts():
    card = resolve_model("D", {"CJO": 1e-12, "CJ": 3e-12})
    assert card["CJO"] == 3e-12
    assert _issues(card) == {("CJ", "warning")}


def test_an_ignored_parameter_warns_and_an_unsupported_one_is_an_error():
    card = resolve_model("D", {"KF": 1e-16, "JSW": 1e-15})
    assert _issues(card) == {("KF", "warning"), ("JSW", "error")}
    (error,) = card.errors
    assert "JSW" in error.message and "JSW" in error.hint


def test_an_unsupported_parameter_at_its_inert_value_is_accepted():
    assert resolve_model("D", {"JTUN": 0.0, "JSW": 0}).issues == ()
    assert _issues(resolve_model("D", {"JTUN": 1e-14})) == {("JTUN", "error")}


def test_temperature_coefficients_matter_only_away_from_tnom():
    assert resolve_model("D", {"TRS": 1e-3, "TT": 1e-9, "TTT1": 1e-3}).issues == ()
    hot = resolve_model("D", {"TRS": 1e-3, "TTT1": 0.0}, temp=60.0)
    assert _issues(hot) == {("TRS", "error")}
    assert resolve_model("D", {"TRS": 1e-3, "TNOM": 60.0}, temp=60.0).issues == ()


def test_temperatures_are_kept_in_kelvin_and_tnom_defaults_to_the_circuits():
    card = resolve_model("D", {}, temp=85.0, tnom=25.0)
    assert card.temp == pytest.approx(85.0 + KELVIN) and card.tnom == pytest.approx(25.0 + KELVIN)
    assert card["TNOM"] == pytest.approx(25.0)
    assert resolve_model("D", {"TREF": 50.0}).tnom == pytest.approx(50.0 + KELVIN)


def test_an_unsupported_level_is_one_error_that_names_it():
    card = resolve_model("D", {"LEVEL": 3, "XOM": 1e-6, "Bogus": 1})
    (issue,) = card.issues
    assert issue.severity == "error" and "LEVEL=3" in issue.message and card.level == 3
    assert resolve_model("D", {"level": 1}).issues == ()


def test_the_model_type_sets_kind_and_polarity():
    assert (MODEL_TYPES["D"].kind, MODEL_TYPES["D"].polarity) == ("D", 1)
    with pytest.raises(ValueError, match="unknown model type"):
        resolve_model("XYZ", {})


def test_diode_derived_defaults():
    # NBV follows N unless given (ngspice 39's showmod prints nbv = n)
    assert resolve_model("D", {"N": 1.7})["NBV"] == 1.7
    assert resolve_model("D", {"N": 1.7, "NBV": 1.2})["NBV"] == 1.2
    assert resolve_model("D", {"IS": 0.0})["IS"] == 1e-28  # ngspice's floor
    assert _issues(resolve_model("D", {"M": 0.95})) == {("M", "warning")}
    assert _issues(resolve_model("D", {"VJ": 3.0})) == {("VJ", "warning")}
    assert _issues(resolve_model("D", {"FC": 1.0})) == {("FC", "error")}


def test_a_table_refuses_a_name_listed_twice():
    with pytest.raises(ValueError, match="listed twice"):
        ParameterTable("D", "diode", (Parameter("A", 0.0, "", "a"), Parameter("B", 0.0, "", "b", ("a",))))


def test_every_table_row_is_complete():
    for model_type in MODEL_TYPES.values():
        for parameter in model_type.table:
            assert parameter.name == parameter.name.upper() and parameter.meaning
            if parameter.support in (Support.IGNORED, Support.UNSUPPORTED):
                assert parameter.note, parameter.name


def test_bjt_derived_defaults():
    npn, pnp = resolve_model("NPN", {"RB": 10.0}), resolve_model("pnp", {})
    assert (npn.polarity, pnp.polarity, npn.kind) == (1, -1, "Q")
    assert (npn["SUBS"], pnp["SUBS"]) == (1, -1)  # vertical NPN, lateral PNP
    assert resolve_model("PNP", {"SUBS": 1})["SUBS"] == 1
    assert npn["RBM"] == 10.0 and resolve_model("NPN", {"RB": 10.0, "RBM": 2.0})["RBM"] == 2.0
    # SPICE2's rule: a leakage current above 1e-4 is a multiple of IS
    legacy = resolve_model("NPN", {"IS": 2e-16, "ISE": 3.0, "ISC": 5e-5})
    assert legacy["ISE"] == pytest.approx(6e-16) and legacy["ISC"] == 5e-5
    assert _issues(resolve_model("NPN", {"FC": 1.0})) == {("FC", "warning")}
    assert resolve_model("NPN", {"FC": 1.0})["FC"] == 0.9999
    assert resolve_model("NPN", {"NKF": 2.0})["NKF"] == 1.0


def test_bjt_unsupported_parameters():
    assert _issues(resolve_model("NPN", {"PTF": 30.0})) == {("PTF", "error")}
    assert resolve_model("NPN", {"PTF": 0.0}).issues == ()
    # quasi-saturation starts once RCO is given, whatever its value
    assert _issues(resolve_model("NPN", {"RCO": 0.01})) == {("RCO", "error")}
    assert _issues(resolve_model("NPN", {"VO": 5.0})) == {("VO", "warning")}
    assert _issues(resolve_model("NPN", {"TBF1": 1e-3}, temp=50.0)) == {("TBF1", "error")}
    assert resolve_model("NPN", {"LEVEL": 4}).errors[0].message.startswith("BJT LEVEL=4 (VBIC)")


def test_mosfet_derived_defaults():
    plain = resolve_model("NMOS", {"VTO": 0.7})
    assert (plain.kind, plain["KP"], plain["U0"]) == ("M", 2e-5, 0.0)  # without TOX nothing is derived
    # KP = U0 Cox with Cox = 3.9 eps0 / TOX, U0 600 cm²/Vs by default (1e-4 m²/cm²)
    cox = 3.9 * 8.854214871e-12 / 20e-9
    assert resolve_model("NMOS", {"TOX": 20e-9})["KP"] == pytest.approx(600 * cox * 1e-4, rel=1e-15)
    assert resolve_model("NMOS", {"TOX": 20e-9, "U0": 450})["KP"] == pytest.approx(450 * cox * 1e-4, rel=1e-15)
    assert resolve_model("NMOS", {"TOX": 20e-9, "KP": 1e-4})["KP"] == 1e-4
    # PHI = 2 vt ln(NSUB/ni), GAMMA = sqrt(2 eps_si q NSUB)/Cox at TNOM
    card = resolve_model("NMOS", {"TOX": 20e-9, "NSUB": 1e16})
    vt = 1.38064852e-23 / 1.6021766208e-19 * 300.15
    assert card["PHI"] == pytest.approx(2 * vt * math.log(1e22 / 1.45e16), rel=1e-13)
    gamma = math.sqrt(2 * 11.7 * 8.854214871e-12 * 1.6021766208e-19 * 1e22) / cox
    assert card["GAMMA"] == pytest.approx(gamma, rel=1e-13) and card["TPG"] == 1.0
    assert resolve_model("NMOS", {"TOX": 20e-9, "NSUB": 1e16, "PHI": 0.8})["PHI"] == 0.8
    assert _issues(resolve_model("NMOS", {"TOX": 20e-9, "NSUB": 1e9})) == {("NSUB", "error")}
    assert _issues(resolve_model("NMOS", {"PHI": -0.1})) == {("PHI", "error")}


def test_a_bsim_level_is_an_error_naming_the_model():
    (issue,) = resolve_model("NMOS", {"LEVEL": 8, "TOXE": 3e-9, "VTH0": 0.4}).issues
    assert issue.severity == "error" and "BSIM3" in issue.message
    assert "LEVEL=54" in resolve_model("pmos", {"level": 54}).errors[0].message


def test_jfet_cards():
    njf, pjf = resolve_model("NJF", {"VTO": -1.5}), resolve_model("pjf", {})
    assert (njf.kind, njf.polarity, pjf.polarity, njf["VT0"]) == ("J", 1, -1, -1.5)
    assert _issues(resolve_model("NJF", {"FC": 0.99})) == {("FC", "warning")}
    assert resolve_model("NJF", {"FC": 0.99})["FC"] == 0.95
    assert resolve_model("NJF", {"LEVEL": 2}).errors[0].message.startswith("JFET LEVEL=2 (Parker-Skellern)")
    assert _issues(resolve_model("NJF", {"TCV": 2e-3}, temp=50.0)) == {("TCV", "error")}
