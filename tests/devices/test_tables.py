"""The parameter tables against ngspice 39: every name and alias is one ngspice accepts, every default is showmod's."""

from __future__ import annotations

import pytest

from netc.compiler.devices.models import MODEL_TYPES, resolve_model
from netc.compiler.devices.mos1_parameters import INSTANCE_DEFAULTS
from tests.devices.reference import parse_showmod, unrecognized
from tests.support import ngspice

needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")

#: model type -> an instance card using model ``mm`` with its nodes held by sources
INSTANCES = {
    "D": ["va a 0 0.6", "d1 a 0 mm"],
    "NPN": ["vc c 0 2", "vb b 0 0.6", "q1 c b 0 0 mm"],
    "PNP": ["vc c 0 -2", "vb b 0 -0.6", "q1 c b 0 0 mm"],
    "NMOS": ["vd d 0 2", "vg g 0 1", "m1 d g 0 0 mm"],
    "PMOS": ["vd d 0 -2", "vg g 0 -1", "m1 d g 0 0 mm"],
    "NJF": ["vd d 0 2", "vg g 0 -1", "j1 d g 0 mm"],
    "PJF": ["vd d 0 -2", "vg g 0 1", "j1 d g 0 mm"],
}


def _card(model_type: str, names) -> str:
    return f".model mm {model_type} " + " ".join(f"{name}={value!r}" for name, value in names)


@pytest.mark.ngspice
@needs_ngspice
@pytest.mark.parametrize("model_type", sorted(INSTANCES))
def test_every_name_and_alias_is_one_ngspice_accepts(model_type):
    table = MODEL_TYPES[model_type].table
    canonical = [(p.name, p.default) for p in table]
    aliases = [(alias, p.default) for p in table for alias in p.aliases]
    assert unrecognized([*INSTANCES[model_type], _card(model_type, canonical)]) == set()
    assert unrecognized([*INSTANCES[model_type], _card(model_type, aliases)]) == set()


@pytest.mark.ngspice
@needs_ngspice
@pytest.mark.parametrize("model_type", sorted(INSTANCES))
def test_every_default_is_what_showmod_prints(model_type):
    """The values a card without parameters resolves to (derived defaults included) are ngspice's."""
    table = MODEL_TYPES[model_type].table
    resolved = resolve_model(model_type, {})
    shown = parse_showmod([*INSTANCES[model_type], f".model mm {model_type}"], INSTANCES[model_type][-1].split()[0])
    compared = 0
    for parameter in table:
        printed = shown.get(parameter.name.lower())
        if printed is None or not _is_number(printed):
            continue
        assert float(printed) == pytest.approx(resolved[parameter.name], rel=1e-5), parameter.name
        compared += 1
    on_cards = [p for p in table.parameters if not (model_type in ("NMOS", "PMOS") and p.name in INSTANCE_DEFAULTS)]
    assert compared >= 0.8 * len(on_cards)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


#: cards whose resolution derives values: (type, card, the parameters to compare with showmod)
DERIVED = [
    ("D", {"N": 1.7}, ["NBV"]),
    ("NPN", {"RB": 10.0}, ["RBM"]),
    ("NPN", {"IS": 2e-16, "ISE": 3.0, "ISC": 40.0}, ["ISE", "ISC"]),
    ("PNP", {"RB": 4.0, "FC": 0.99999, "NKF": 3.0}, ["RBM", "FC", "NKF", "CN", "D"]),
    ("PMOS", {"TOX": 3e-8, "NSUB": 5e15, "NSS": 2e10, "TPG": -1}, ["KP", "U0", "PHI", "GAMMA", "VTO"]),
    ("NJF", {"FC": 0.99}, ["FC"]),
]


@pytest.mark.ngspice
@needs_ngspice
@pytest.mark.parametrize(("model_type", "card", "names"), DERIVED)
def test_derived_values_are_what_showmod_prints(model_type, card, names):
    resolved = resolve_model(model_type, card)
    shown = parse_showmod(
        [*INSTANCES[model_type], _card(model_type, card.items())], INSTANCES[model_type][-1].split()[0]
    )
    for name in names:
        assert float(shown[name.lower()]) == pytest.approx(resolved[name], rel=1e-5), name
