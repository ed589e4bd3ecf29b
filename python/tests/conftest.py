"""Fixtures of the Python tests: small synthetic light fields, the drlf binary, the shared data."""

import os
import shutil
import subprocess

import pytest

import drlf

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


@pytest.fixture(scope="session")
def sample_dir(tmp_path_factory):
    """The built-in sample, small: 8x8 views of 96x72 (drlf synth), written once per session."""
    path = str(tmp_path_factory.mktemp("lf") / "sample")
    drlf.synth(path, rows=8, cols=8, size=(96, 72), supersample=1)
    return path


@pytest.fixture(scope="session")
def sample(sample_dir):
    return drlf.open(sample_dir)


@pytest.fixture(scope="session")
def cli():
    """The drlf binary of this build (ctest gives it in DRLF_CLI)."""
    path = os.environ.get("DRLF_CLI") or os.path.join(ROOT, "build", "apps", "drlf", "drlf")
    if not os.path.exists(path):
        pytest.fail(f"{path}: the drlf binary is not built (set DRLF_CLI)")
    return path


def run_cli(cli, *args, cwd=None):
    """Runs drlf with args; returns the completed process (check it yourself)."""
    return subprocess.run([cli, "--quiet", *map(str, args)], cwd=cwd, capture_output=True,
                          text=True, stdin=subprocess.DEVNULL)


def shared_data(name):
    """The shared real data set `name` as the C++ tests find it (drlf::testing::SharedData:
    $DRLF_DATA_DIR/<name>, then ../shared/data/<name>); skips when absent, or fails when
    DRLF_REQUIRE_DATA demands it (any value but "" and "0": CI, where the data sets are)."""
    roots = [os.environ["DRLF_DATA_DIR"]] if os.environ.get("DRLF_DATA_DIR") else []
    roots.append(os.path.join("..", "shared", "data"))
    for root in roots:
        if os.path.isdir(os.path.join(root, name)):
            return os.path.join(root, name)
    message = f"shared data set '{name}' not found (../shared/data)"
    if os.environ.get("DRLF_REQUIRE_DATA", "") not in ("", "0"):
        pytest.fail(message + " (and DRLF_REQUIRE_DATA demands it)")
    pytest.skip(message)
