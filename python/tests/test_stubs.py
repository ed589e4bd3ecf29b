"""The type stubs (.pyi) name what the module has: every public function and class of the compiled
core, every public method and property of its classes, and every name drlf exports."""

import ast
import os
import subprocess
import sys

import pytest

import drlf
from drlf import _drlf

STUBS = os.path.join(os.path.dirname(drlf.__file__))


def parse(name):
    with open(os.path.join(STUBS, name)) as f:
        return ast.parse(f.read())


def test_core_stub_names_every_public_function_class_and_member():
    tree = parse("_drlf.pyi")
    top = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    public = {n for n in dir(_drlf) if not n.startswith("__")}
    assert public - top == set()
    for cls in (n for n in tree.body if isinstance(n, ast.ClassDef)):
        stubbed = {m.name for m in cls.body if isinstance(m, ast.FunctionDef)}
        stubbed |= {m.target.id for m in cls.body if isinstance(m, ast.AnnAssign)}
        members = {n for n in vars(getattr(_drlf, cls.name)) if not n.startswith("_")}
        assert members - stubbed == set(), cls.name


def test_package_stub_reexports_every_exported_name():
    tree = parse("__init__.pyi")
    names = {a.asname or a.name for n in tree.body if isinstance(n, ast.ImportFrom)
             for a in n.names}
    names |= {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    assert set(drlf.__all__) - names == set()


def test_a_stub_checker_accepts_the_stubs(tmp_path):
    """mypy's stubtest (Debian's python3-mypy) compares every stub with the module at run time:
    names, signatures (the text signatures drlf/_signatures.py installs), read-only properties.
    What it cannot see is in stubtest-allowlist.txt, with the reason."""
    pytest.importorskip("mypy.stubtest")
    allowlist = os.path.join(os.path.dirname(os.path.abspath(__file__)), "stubtest-allowlist.txt")
    # (mypy's cache goes to cwd, the test's own folder)
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(drlf.__file__)))
    p = subprocess.run([sys.executable, "-m", "mypy.stubtest", "drlf", "--allowlist", allowlist],
                       env=env, capture_output=True, text=True, stdin=subprocess.DEVNULL, cwd=tmp_path,
                       timeout=300)
    assert p.returncode == 0, p.stdout[-4000:] + p.stderr[-2000:]
