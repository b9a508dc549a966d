"""A fresh ``pip install`` of the project into a new virtual environment gives a ``netc`` that compiles every sample.

Slow (it installs numpy and scipy into the new environment): marked ``slow``.
The project is copied first, so that the build leaves nothing in the work tree,
and the commands run outside it, so that only the installed package is found.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import venv
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
SAMPLES = sorted((ROOT / "samples").glob("*.cir"))
_SKIPPED = shutil.ignore_patterns(".git", "build", "dist", "*.egg-info", "__pycache__", ".pytest_cache", ".hypothesis")

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """The ``bin`` folder of a new virtual environment with the project installed (not editable)."""
    base = tmp_path_factory.mktemp("install")
    source = base / "source"
    shutil.copytree(ROOT, source, ignore=_SKIPPED)
    venv.create(base / "venv", with_pip=True)
    bin_dir = base / "venv" / "bin"
    subprocess.run(
        [bin_dir / "python", "-m", "pip", "install", "--quiet", "--disable-pip-version-check", str(source)],
        check=True,
        timeout=900,
    )
    return bin_dir


def _netc(bin_dir: Path, *argv, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([bin_dir / "netc", *map(str, argv)], capture_output=True, text=True, cwd=cwd, timeout=120)


def test_installed_netc_reports_its_version(installed, tmp_path):
    result = _netc(installed, "--version", cwd=tmp_path)
    assert result.returncode == 0 and result.stdout.startswith("netc ")


def test_installed_package_is_not_the_work_tree(installed, tmp_path):
    code = "import netc, netc.netlist, netc.compiler, netc.solvers as s; print(netc.__file__); print(s.__file__)"
    result = subprocess.run(
        [installed / "python", "-c", code], capture_output=True, text=True, cwd=tmp_path, check=True
    )
    for line in result.stdout.split():
        assert "site-packages" in line and not line.startswith(str(ROOT))


def test_the_distribution_installs_one_top_level_package(installed):
    site = next((installed.parent / "lib").glob("python*/site-packages"))
    record = next(site.glob("netc-*.dist-info")) / "RECORD"
    tops = {line.split(",")[0].split("/")[0] for line in record.read_text().splitlines()}
    assert {top for top in tops if not top.endswith((".dist-info", ".pth"))} - {"..", "__pycache__"} == {"netc"}


def test_modules_of_the_users_own_named_like_the_stages_do_not_disturb_netc(installed, tmp_path):
    for name in ("compiler", "netlist", "solvers"):
        (tmp_path / f"{name}.py").write_text("raise ImportError('a module of the user was imported')\n")
    sample = ROOT / "samples" / "course_series_rlc_ic_vc.cir"
    code = f"import netc; print(netc.compile(netc.load({str(sample)!r})).states)"
    result = subprocess.run([installed / "python", "-c", code], capture_output=True, text=True, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "('v_C1', 'i_L1')"
    run = subprocess.run(
        [installed / "python", "-m", "netc", "tf", str(sample)], capture_output=True, text=True, cwd=tmp_path
    )
    assert run.returncode == 0 and "poles: -2, -1" in run.stdout, run.stderr


def test_at_least_fifteen_samples():
    assert len(SAMPLES) >= 15


@pytest.mark.parametrize("path", SAMPLES, ids=lambda p: p.stem)
def test_installed_netc_compiles_every_sample(installed, tmp_path, path):
    result = _netc(installed, "compile", path, "--format", "json", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    assert len(data["A"]) == len(data["states"]) and len(data["C"]) == len(data["outputs"])


def test_installed_netc_writes_a_binary_export(installed, tmp_path):
    target = tmp_path / "model.npz"
    sample = ROOT / "samples" / "opamp_sallen_key_lowpass.cir"
    result = _netc(installed, "compile", sample, "--format", "npz", "-o", target, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert list(np.load(target, allow_pickle=False)["states"]) == ["v_C1", "v_C2"]
