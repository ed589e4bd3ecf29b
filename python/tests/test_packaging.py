"""Packaging: `pip install --no-build-isolation .` offline into a fresh venv (pyproject.toml and
setup.py drive the same CMake build, here the one under test, so nothing is compiled again),
`python -m drlf --version`, and a clear message when the source tree is imported unbuilt."""

import os
import subprocess
import sys

import pytest

import drlf
from conftest import ROOT

# The CMake build this module was loaded from: <build>/python/drlf/_drlf*.so.
BUILD_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(drlf._drlf.__file__))))


def run(args, **kw):
    return subprocess.run(args, capture_output=True, text=True, stdin=subprocess.DEVNULL,
                          timeout=240, **kw)


def clean_env(**extra):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env.update(extra)
    return env


def test_pip_installs_offline_into_a_venv(tmp_path):
    venv = tmp_path / "venv"
    p = run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)])
    assert p.returncode == 0, p.stderr
    python = str(venv / "bin" / "python")
    env = clean_env(DRLF_BUILD_DIR=BUILD_DIR, PIP_NO_INDEX="1", PIP_DISABLE_PIP_VERSION_CHECK="1",
                    PIP_NO_CACHE_DIR="1")
    p = run([python, "-m", "pip", "install", "--no-build-isolation", "--no-index", ROOT], env=env)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    # From elsewhere, with no PYTHONPATH: the venv's copy, the library's version, and it works.
    code = "import drlf; print(drlf.__file__); print(drlf.View(aperture_size=3).aperture_size)"
    p = run([python, "-c", code], env=clean_env(), cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    where, shape = p.stdout.split("\n")[:2]
    assert where.startswith(str(venv)), where
    assert shape == "3.0"
    p = run([python, "-m", "drlf", "--version"], env=clean_env(), cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert p.stdout == f"drlf {drlf.__version__}\n"
    # pip lists it, and removes it.
    p = run([python, "-m", "pip", "uninstall", "-y", "drlf"], env=env)
    assert p.returncode == 0 and "Successfully uninstalled drlf" in p.stdout, p.stderr
    assert not list(venv.glob("lib/python3*/site-packages/drlf"))


def test_version_is_the_librarys_and_the_projects():
    import re
    with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
        stated = re.search(r"^project\(drlf VERSION ([0-9.]+)", f.read(), re.M).group(1)
    assert drlf.__version__ == stated
    p = run([sys.executable, "-m", "drlf", "--version"])
    assert p.returncode == 0 and p.stdout == f"drlf {stated}\n", p.stderr


def test_source_tree_without_the_built_core_says_how_to_build(tmp_path):
    p = run([sys.executable, "-c", "import drlf"],
            env=clean_env(PYTHONPATH=os.path.join(ROOT, "python")), cwd=tmp_path)
    assert p.returncode != 0
    last = p.stderr.strip().splitlines()[-1]
    assert last.startswith("ImportError: drlf's compiled core (drlf._drlf) is not built"), last
    assert "scripts/build.sh drlf_python" in last and "pip install --no-build-isolation ." in last
