"""Plots: real PNG and SVG files, labelled axes with units, one trace per signal.

Responses are computed here from a sample's matrices, y(jw) = C (jwI - A)^-1 B u
+ D u, so the plots are checked on known curves independently of the solvers.
"""

from __future__ import annotations

import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import netc

pytest.importorskip("matplotlib")

from netc.plots import bode, pole_zero_map, time_plot  # noqa: E402

SAMPLES = Path(__file__).resolve().parents[2] / "samples"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _traces(ax) -> list[str]:
    """Labels of the axis' data lines (matplotlib names helper lines ``_child...``)."""
    return [line.get_label() for line in ax.get_lines() if not line.get_label().startswith("_")]


def _is_svg(path: Path) -> bool:
    return ET.parse(path).getroot().tag == "{http://www.w3.org/2000/svg}svg"


@pytest.fixture(scope="module")
def sallen_key():
    """The Sallen-Key low-pass with two outputs and their responses over 1 Hz .. 1 MHz."""
    model = netc.compile(netc.load(SAMPLES / "opamp_sallen_key_lowpass.cir"), outputs=["v(out)", "v(a)"])
    A, B, C, D = model.dense()
    freqs = np.logspace(0, 6, 241)
    values = np.array([C @ np.linalg.solve(2j * np.pi * f * np.eye(2) - A, B[:, 0]) + D[:, 0] for f in freqs])
    return freqs, {signal: values[:, k] for k, signal in enumerate(model.outputs)}


def test_bode_writes_a_png_with_magnitude_and_phase_traces_per_signal(tmp_path, sallen_key):
    freqs, responses = sallen_key
    path = tmp_path / "bode.png"
    figure = bode(freqs, responses, path, title="Sallen-Key")
    assert path.read_bytes()[:8] == PNG_MAGIC
    magnitude, phase = figure.axes
    assert _traces(magnitude) == _traces(phase) == ["v(out)", "v(a)"]
    assert magnitude.get_xscale() == "log" and phase.get_xscale() == "log"
    assert magnitude.get_ylabel() == "magnitude [dB]"
    assert phase.get_ylabel() == "phase [deg]" and phase.get_xlabel() == "frequency [Hz]"
    assert [t.get_text() for t in magnitude.get_legend().get_texts()] == ["v(out)", "v(a)"]
    assert figure.get_suptitle() == "Sallen-Key"


def test_bode_traces_are_the_butterworth_curve(tmp_path, sallen_key):
    freqs, responses = sallen_key
    figure = bode(freqs, {"v(out)": responses["v(out)"]}, tmp_path / "bode.png")
    (magnitude_line,), (phase_line,) = (ax.get_lines() for ax in figure.axes)
    w = 2 * np.pi * magnitude_line.get_xdata()
    wn = np.sqrt(5e7)  # H = wn^2 / (s^2 + sqrt(2) wn s + wn^2): 1/sqrt(1 + (w/wn)^4)
    np.testing.assert_allclose(magnitude_line.get_ydata(), -10 * np.log10(1 + (w / wn) ** 4), atol=1e-9)
    assert phase_line.get_ydata()[0] == pytest.approx(0.0, abs=0.1)
    assert phase_line.get_ydata()[-1] == pytest.approx(-180.0, abs=0.1)  # unwrapped: no jump to +180


def test_bode_writes_svg_by_extension(tmp_path, sallen_key):
    freqs, responses = sallen_key
    path = tmp_path / "bode.svg"
    bode(freqs, responses, path)
    assert _is_svg(path)


def test_time_plot_writes_png_and_svg_with_one_trace_per_signal(tmp_path):
    time = np.linspace(0.0, 5e-3, 501)
    responses = {"v(out)": 1 - np.exp(-time / 1e-3), "v(in)": np.ones_like(time)}
    figure = time_plot(time, responses, tmp_path / "step.png", title="step")
    assert (tmp_path / "step.png").read_bytes()[:8] == PNG_MAGIC
    (ax,) = figure.axes
    assert _traces(ax) == ["v(out)", "v(in)"]
    # 0 to 5 ms is shown in milliseconds (it was "time [s]" with the data in seconds)
    assert ax.get_xlabel() == "time [ms]" and ax.get_ylabel() == "voltage [V]"
    np.testing.assert_allclose(ax.get_lines()[0].get_xdata(), time * 1e3)
    time_plot(time, {"i(L1)": time}, tmp_path / "current.svg")
    assert _is_svg(tmp_path / "current.svg")


def test_time_plot_names_mixed_units():
    from netc.plots import _unit

    assert _unit(["i(L1)", "i(R1)"]) == "current [A]"
    assert _unit(["v(1)", "i(R1)"]) == "value [V or A]"


def test_pole_zero_map_marks_poles_and_zeros_per_function(tmp_path):
    functions = netc.transfer_functions(netc.load(SAMPLES / "s1_ex1_11_rrlc.cir"))
    functions += netc.transfer_functions(netc.load(SAMPLES / "opamp_sallen_key_lowpass.cir"))
    path = tmp_path / "pz.png"
    figure = pole_zero_map(functions, path)
    assert path.read_bytes()[:8] == PNG_MAGIC
    (ax,) = figure.axes
    assert _traces(ax) == ["i(R2)/V1 poles", "i(R2)/V1 zeros", "v(out)/V1 poles"]  # Sallen-Key has no zeros
    lines = {line.get_label(): line for line in ax.get_lines()}
    assert lines["i(R2)/V1 poles"].get_marker() == "x" and lines["i(R2)/V1 zeros"].get_marker() == "o"
    np.testing.assert_allclose(sorted(lines["v(out)/V1 poles"].get_ydata()), [-5000.0, 5000.0])
    np.testing.assert_allclose(lines["v(out)/V1 poles"].get_xdata(), [-5000.0, -5000.0])
    assert "[1/s]" in ax.get_xlabel() and "[rad/s]" in ax.get_ylabel()


def test_other_extensions_are_refused_before_anything_is_drawn(tmp_path, sallen_key):
    freqs, responses = sallen_key
    for name in ("bode.jpg", "bode", "bode.png.txt"):
        with pytest.raises(ValueError, match=r"\.png or \.svg"):
            bode(freqs, responses, tmp_path / name)
    assert list(tmp_path.iterdir()) == []
    assert bode(freqs, responses, tmp_path / "UPPER.PNG") is not None


def test_plotting_needs_no_display_and_no_pyplot(tmp_path):
    script = (
        "import sys, numpy as np\n"
        "from netc.plots import time_plot\n"
        f"time_plot(np.arange(3.0), {{'v(1)': np.arange(3.0)}}, {str(tmp_path / 'x.png')!r})\n"
        "assert 'matplotlib.pyplot' not in sys.modules\n"
    )
    env = {"PATH": "/usr/bin:/bin", "MPLBACKEND": "TkAgg", "HOME": str(tmp_path)}  # no DISPLAY
    subprocess.run([sys.executable, "-c", script], check=True, env=env, cwd=Path(__file__).resolve().parents[2])
    assert (tmp_path / "x.png").read_bytes()[:8] == PNG_MAGIC


def test_bode_asymptotes_are_the_straight_lines_of_the_notes(tmp_path):
    from netc.compiler.lti.transfer import TransferFunction

    h = TransferFunction([], [-1000.0], 1000.0)  # 1 / (s/1000 + 1): corner at 1000 rad/s
    freqs = np.logspace(0, 5, 51)
    figure = bode(freqs, {"v(2)": h(2j * np.pi * freqs)}, tmp_path / "b.png", asymptotes={"v(2)": h})
    magnitude, phase = figure.axes
    (level,) = [line for line in magnitude.get_lines() if line.get_label() == "v(2) asymptote"]
    (angle,) = [line for line in phase.get_lines() if line.get_label() == "v(2) asymptote"]
    w = 2 * np.pi * level.get_xdata()
    np.testing.assert_allclose(level.get_ydata(), np.where(w < 1000, 0.0, -20 * np.log10(w / 1000)), atol=1e-9)
    # 0 deg below a tenth of the corner, -90 deg above ten times it, a straight line in log w between
    expected = -90 * np.clip((np.log10(w / 1000) + 1) / 2, 0, 1)
    np.testing.assert_allclose(angle.get_ydata(), expected, atol=1e-9)
    assert np.any(np.isclose(w, 1000.0))  # the corner itself is drawn


def test_time_plot_puts_volts_and_amperes_on_separate_axes_in_microseconds(tmp_path):
    time = np.linspace(0.0, 5e-6, 11)
    figure = time_plot(time, {"v(1)": np.cos(time), "i(L1)": np.sin(time), "v(2)": time}, tmp_path / "t.png")
    volts, amperes = figure.axes
    assert _traces(volts) == ["v(1)", "v(2)"] and _traces(amperes) == ["i(L1)"]
    assert volts.get_ylabel() == "voltage [V]" and amperes.get_ylabel() == "current [A]"
    assert amperes.get_xlabel() == "time [µs]"
    np.testing.assert_allclose(amperes.get_lines()[0].get_xdata(), time * 1e6)


def test_pole_zero_map_has_equal_axes_and_unclipped_markers(tmp_path):
    functions = netc.transfer_functions(netc.load(SAMPLES / "opamp_mfb_bandpass.cir"))
    figure = pole_zero_map(functions, tmp_path / "pz.svg")
    (ax,) = figure.axes
    assert ax.get_aspect() == 1.0
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    assert x1 - x0 == pytest.approx(y1 - y0)
    for line in ax.get_lines():
        if not line.get_label().startswith("_"):
            assert line.get_clip_on() is False
            assert np.all((x0 < line.get_xdata()) & (line.get_xdata() < x1))
            assert np.all((y0 < line.get_ydata()) & (line.get_ydata() < y1))


def test_nyquist_traces_h_of_jw_and_its_mirror_around_minus_one(tmp_path):
    from netc.compiler.lti.frequency_metrics import frequency_grid
    from netc.compiler.lti.transfer import TransferFunction
    from netc.plots import nyquist

    h = TransferFunction([], [-1.0, -2.0], 4.0, input="V1", output="v(2)")
    figure = nyquist([h], tmp_path / "n.png")
    (ax,) = figure.axes
    lines = {line.get_label(): line for line in ax.get_lines()}
    curve, mirror = lines["v(2)/V1"], lines["v(2)/V1, w < 0"]
    z = curve.get_xdata() + 1j * curve.get_ydata()
    w = frequency_grid(np.concatenate([h.poles, h.zeros]))  # the frequencies the plot uses
    np.testing.assert_allclose(z, 4 / ((1j * w + 1) * (1j * w + 2)), rtol=1e-12)
    np.testing.assert_allclose(mirror.get_ydata(), -curve.get_ydata())
    assert list(lines["-1"].get_xdata()) == [-1.0] and ax.get_aspect() == 1.0


def test_root_locus_branches_solve_the_characteristic_equation(tmp_path):
    from netc.compiler.lti.transfer import TransferFunction
    from netc.plots import root_locus

    h = TransferFunction([], [0.0, -2.0], 1.0, input="V1", output="v(2)")  # 1 + k / (s (s + 2)) = 0
    figure = root_locus([h], tmp_path / "r.png")
    (ax,) = figure.axes
    branches = [line for line in ax.get_lines() if line.get_label() in ("v(2)/V1 locus", "_branch")]
    assert len(branches) == 2
    for line in branches:
        s = line.get_xdata() + 1j * line.get_ydata()
        k = -(s * s + 2 * s)  # the gain that puts a closed-loop pole at s: real and >= 0 on the locus
        np.testing.assert_allclose(k.imag, 0.0, atol=1e-9 * np.abs(k).max())
        assert np.all(k.real >= -1e-9)
    at_one = [line for line in ax.get_lines() if line.get_label() == "v(2)/V1 at k = 1"][0]
    np.testing.assert_allclose(at_one.get_xdata(), [-1.0, -1.0], atol=1e-6)  # s^2 + 2 s + 1: a double pole at -1
