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
    assert ax.get_xlabel() == "time [s]" and ax.get_ylabel() == "voltage [V]"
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
