"""``.noise`` and ``netc noise``: thermal noise against closed forms, a direct solve per generator, and ngspice 39."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

import netc
from netc.cli import main
from netc.netlist.elements import CurrentSource
from tests.support import ngspice
from tests.support.circuits import generate

K, KELVIN = 1.38064852e-23, 273.15  # ngspice's Boltzmann constant [J/K] and 0 C [K]
needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")

RC = """rc noise
V1 1 0 dc 0 ac 1
R1 1 2 1k
R2 2 0 3k
C1 2 0 1u
"""


def test_divider_noise_is_four_k_t_times_the_parallel_resistance():
    result = netc.noise(netc.parse(RC + ".noise v(2) V1 lin 3 1e-3 2e-3\n"))
    # at (nearly) DC each resistor's 4kT/R current sees R1 || R2 = 750 ohm
    expected = {"R1": 4 * K * 300.15 / 1e3 * 750**2, "R2": 4 * K * 300.15 / 3e3 * 750**2}
    for name, density in expected.items():
        np.testing.assert_allclose(result.contributions[name], density, rtol=1e-9)
    np.testing.assert_allclose(result.onoise**2, sum(expected.values()), rtol=1e-9)
    np.testing.assert_allclose(result.inoise, result.onoise / 0.75, rtol=1e-9)  # gain R2 / (R1 + R2)


def test_noisy_zero_is_silent_and_dtemp_and_temp_set_the_noise_temperature():
    text = "t\nV1 1 0 ac 1\nR0 1 2 1k noisy=0\nR1 2 0 1k temp=100\nR2 2 0 1k dtemp=50\n.temp 50\n.noise v(2) V1 lin 2 1 2\n"
    result = netc.noise(netc.parse(text))
    assert set(result.contributions) == {"R1", "R2"}
    parallel = 1e3 / 3
    # ngspice: temp= moves the resistance's temperature, not the noise's; dtemp= moves both
    np.testing.assert_allclose(result.contributions["R1"], 4 * K * (50 + KELVIN) / 1e3 * parallel**2, rtol=1e-9)
    np.testing.assert_allclose(result.contributions["R2"], 4 * K * (100 + KELVIN) / 1e3 * parallel**2, rtol=1e-9)


def test_each_contribution_equals_a_direct_solve_with_a_unit_current_across_the_resistor():
    circuit = generate(7, n_nodes=5, kinds=("R", "C", "L", "E", "G", "V"))
    freqs = np.array([10.0, 1e3, 1e5])
    output = f"v({circuit.nodes[-1]})"
    parsed = netc.parse(circuit.text)
    result = netc.noise(parsed, output, circuit.input, freqs=freqs)
    silent = [
        dataclasses.replace(e, ac_magnitude=0.0) if e.kind in ("vsource", "isource") else e for e in parsed.elements
    ]
    for part in (p for p in circuit.parts if p.kind == "R"):
        probe = CurrentSource("Iprobe", *part.nodes, dc=0.0, ac_magnitude=1.0)
        _, response = netc.ac(dataclasses.replace(parsed, elements=(*silent, probe)), freqs, outputs=[output])
        psd = 4 * K * 300.15 / part.value
        np.testing.assert_allclose(
            result.contributions[part.name], np.abs(response[output]) ** 2 * psd, rtol=1e-8, atol=1e-40
        )


def test_a_wide_mesh_solved_by_sparse_lu_has_each_contribution_of_a_direct_solve():
    """A 70 x 70 RC mesh ordered from its far corner is 71 unknowns wide: past the banded solvers, SuperLU's."""
    m, freqs = 70, np.array([1e3, 1e5])
    cards = ["mesh", "V1 in 0 ac 1", "Rin in n0_0 100"]
    for i in range(m):
        for j in range(m):
            cards.append(f"C{i}_{j} n{i}_{j} 0 1n")
            cards += [f"Rv{i}_{j} n{i}_{j} n{i + 1}_{j} {1000 + 7 * i + j}"] if i + 1 < m else []
            cards += [f"Rh{i}_{j} n{i}_{j} n{i}_{j + 1} {900 + i + 3 * j}"] if j + 1 < m else []
    parsed, output = netc.parse("\n".join(cards) + "\n"), f"v(n{m - 1}_{m - 1})"
    result = netc.noise(parsed, output, "V1", freqs=freqs)
    silent = [dataclasses.replace(e, ac_magnitude=0.0) if e.kind == "vsource" else e for e in parsed.elements]
    for name, nodes, ohms in (
        ("Rin", ("in", "n0_0"), 100),
        ("Rv3_5", ("n3_5", "n4_5"), 1026),
        ("Rh69_68", ("n69_68", "n69_69"), 1173),
    ):
        probe = CurrentSource("Iprobe", *nodes, dc=0.0, ac_magnitude=1.0)
        _, response = netc.ac(dataclasses.replace(parsed, elements=(*silent, probe)), freqs, outputs=[output])
        np.testing.assert_allclose(
            result.contributions[name], np.abs(response[output]) ** 2 * 4 * K * 300.15 / ohms, rtol=1e-8
        )


def test_ngspice_sweep_points_are_stepped_by_repeated_multiplication():
    from netc.solvers.noise import noise_frequencies

    freqs = noise_frequencies("dec", 5, 10, 1e5)
    assert len(freqs) == 21 and freqs[-1] == pytest.approx(1e5, rel=1e-12)
    np.testing.assert_array_equal(noise_frequencies("lin", 5, 10, 100), [10, 32.5, 55, 77.5, 100])


def test_a_noise_card_needs_an_ac_free_output_and_a_source():
    with pytest.raises(netc.NetcError, match="no .noise line"):
        netc.noise(netc.parse(RC), "v(2)", "V1")
    with pytest.raises(netc.NetcError, match="is not an independent source"):
        netc.noise(netc.parse(RC), "v(2)", "R1", freqs=[1.0])
    with pytest.raises(netc.NetcError, match="the noise output is a voltage"):
        netc.noise(netc.parse(RC), "i(V1)", "V1", freqs=[1.0])
    with pytest.raises(netc.NetcError, match=r"<string>:6:13: error: \.noise: 'R9' is not an independent source"):
        netc.parse(RC + ".noise v(2) R9 dec 1 1 10\n")
    with pytest.raises(netc.NetcError, match=r"\.noise/\.sens/\.tf/\.pz inside \.subckt"):
        netc.parse(RC + ".subckt s a b\nR1 a b 1k\n.noise v(a) V1 dec 1 1 10\n.ends\n")


def test_netc_noise_json_has_the_contract_keys(tmp_path, capsys):
    path = tmp_path / "rc.cir"
    path.write_text(RC + ".noise v(2) V1 dec 2 10 1k\n")
    assert main(["noise", str(path), "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data) >= {"freq", "onoise", "inoise", "contributions", "onoise_total", "inoise_total"}
    assert set(data["contributions"]) == {"R1", "R2"} and len(data["freq"]) == 5
    total = math.sqrt(sum(t**2 for t in data["contribution_totals"].values()))
    assert data["onoise_total"] == pytest.approx(total, rel=1e-12)
    assert main(["noise", str(path), "--output", "v(2)", "--input", "V1", "--sweep", "dec 1 10 100"]) == 0
    assert "onoise_total" in capsys.readouterr().out


def test_netc_noise_json_holds_the_analysis_numbers_exactly(tmp_path, capsys):
    path = tmp_path / "ladder.cir"
    path.write_text(LADDER + ".noise v(n6) V1 dec 7 1 1meg\n")
    assert main(["noise", str(path), "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    expected = netc.noise(netc.load(path)).to_json()
    assert data.keys() == expected.keys()
    for key, value in expected.items():
        assert data[key] == value, key  # the arrays written as the lists of the API, bit for bit


LADDER = "ladder\nV1 n0 0 dc 0 ac 1\n" + "".join(
    f"R{k} n{k - 1} n{k} {100 * k}\nC{k} n{k} 0 {k}n\nRL{k} n{k} 0 {50 * k}k\n" for k in range(1, 7)
)


# -- against ngspice ---------------------------------------------------------------------


def _ngspice_noise(cards: list[str], command: str):
    run = ngspice.run_deck("noise deck", cards, [command, "setplot noise1"])
    assert run.failure is None, run.stderr
    (_, totals), (_, spectra) = run.plots[-2], run.plots[-1]
    return totals, spectra


def _total(totals: dict, name: str) -> float:
    """An integrated total from ngspice's rawfile, which names it v(NAME), or i(NAME) when referred to a current."""
    (value,) = [v[0] for key, v in totals.items() if key in (f"v({name})", f"i({name})")]
    return value


DECKS = {
    "rc": (RC.splitlines()[1:], "v(2)", "V1", "dec 5 10 100k"),
    "rlc with a current input and a reference node": (
        ["I1 0 1 dc 0 ac 1", "R1 1 0 2k", "L1 1 2 10m", "C1 2 3 100n", "R2 3 0 500", "R3 2 0 10k", "C2 1 0 10n"],
        "v(2,3)",
        "I1",
        "oct 3 100 1meg",
    ),
    "controlled sources, noisy=0 and .temp": (
        ["V1 in 0 ac 1", "R1 in a 1k", "E1 b 0 a 0 3", "R2 b c 2k noisy=0", "C1 c 0 10n", "G1 0 d c 0 1m",
         "R3 d 0 4k dtemp=20", "R4 a 0 10k", ".temp 60"],
        "v(d)",
        "V1",
        "lin 20 10 100k",
    ),
}  # fmt: skip


@pytest.mark.ngspice
@needs_ngspice
@pytest.mark.parametrize("name", DECKS)
def test_spectra_contributions_and_totals_match_ngspice(name):
    cards, output, source, sweep = DECKS[name]
    totals, spectra = _ngspice_noise(cards, f"noise {output} {source} {sweep} 1")
    text = "deck\n" + "\n".join(cards) + f"\n.noise {output} {source} {sweep} 1\n"
    result = netc.noise(netc.parse(text))
    np.testing.assert_allclose(result.freq, spectra["frequency"], rtol=1e-12)
    np.testing.assert_allclose(result.onoise, spectra["onoise_spectrum"], rtol=1e-6)
    np.testing.assert_allclose(result.inoise, spectra["inoise_spectrum"], rtol=1e-6)
    for element, density in result.contributions.items():
        np.testing.assert_allclose(np.sqrt(density), spectra[f"onoise_{element.lower()}"], rtol=1e-6)
        assert result.contribution_totals[element] == pytest.approx(
            _total(totals, f"onoise_total_{element.lower()}"), rel=1e-6
        )
    assert result.onoise_total == pytest.approx(_total(totals, "onoise_total"), rel=1e-6)
    assert result.inoise_total == pytest.approx(_total(totals, "inoise_total"), rel=1e-6)


@pytest.mark.ngspice
@needs_ngspice
def test_totals_integrated_a_few_frequencies_at_a_time_match_ngspice(monkeypatch):
    """The intervals are integrated in blocks of frequencies (``_BLOCK`` densities at once); here 2 or 3 intervals a block."""
    from netc.solvers import noise as module

    monkeypatch.setattr(module, "_BLOCK", 30)  # 12 generators: 2 intervals (3 rows) a block
    cards, sweep = LADDER.splitlines()[1:], "dec 7 1 1meg"
    totals, spectra = _ngspice_noise(cards, f"noise v(n6) V1 {sweep} 1")
    result = netc.noise(netc.parse(LADDER + f".noise v(n6) V1 {sweep} 1\n"))
    assert len(result.freq) == 43 and len(result.contributions) == 12
    np.testing.assert_allclose(result.onoise, spectra["onoise_spectrum"], rtol=1e-6)
    for element, total in result.contribution_totals.items():
        assert total == pytest.approx(_total(totals, f"onoise_total_{element.lower()}"), rel=1e-6)
    assert result.onoise_total == pytest.approx(_total(totals, "onoise_total"), rel=1e-6)
    assert result.inoise_total == pytest.approx(_total(totals, "inoise_total"), rel=1e-6)
