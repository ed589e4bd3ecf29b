"""Builds drlf's Python module with the project's CMake build (pyproject.toml; docs/python.md).

The compiled core drlf/_drlf is CMake's target drlf_python, built in DRLF_BUILD_DIR (default
build/, the folder scripts/build.sh uses, so an existing build and ccache are reused); the
package's Python files come from python/drlf. The version is CMakeLists.txt's project VERSION,
the one the library reports (drlf.__version__).
"""

import os
import re
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


def project_version():
    with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
        m = re.search(r"^project\(drlf VERSION ([0-9.]+)", f.read(), re.M)
    if not m:
        sys.exit("setup.py: CMakeLists.txt: no 'project(drlf VERSION x.y.z)' line")
    return m.group(1)


class CMakeBuild(build_ext):
    """Configures (once) and builds the CMake target drlf_python, then copies the module in."""

    def build_extension(self, ext):
        build_dir = os.path.abspath(os.environ.get("DRLF_BUILD_DIR") or os.path.join(ROOT, "build"))
        # The interpreter the module is built for: a venv's base (the venv shares its ABI), so
        # that installing into a venv reuses a build made for the system Python.
        python = getattr(sys, "_base_executable", None) or sys.executable
        if not os.path.exists(os.path.join(build_dir, "CMakeCache.txt")):
            self.spawn(["cmake", "-S", ROOT, "-B", build_dir, "-G", "Ninja",
                        "-DCMAKE_BUILD_TYPE=Release", f"-DPython3_EXECUTABLE={python}"])
        jobs = os.environ.get("DRLF_JOBS")
        self.spawn(["cmake", "--build", build_dir, "--target", "drlf_python"] +
                   (["-j", jobs] if jobs else []))
        name = "_drlf" + sysconfig.get_config_var("EXT_SUFFIX")
        built = os.path.join(build_dir, "python", "drlf", name)
        if not os.path.exists(built):
            sys.exit(f"setup.py: {built}: not built; the CMake build in {build_dir} is for "
                     f"another Python (this one is {sys.version.split()[0]}: reconfigure it with "
                     f"-DPython3_EXECUTABLE={python} or set DRLF_BUILD_DIR to a fresh folder)")
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(built, target)


setup(
    version=project_version(),
    packages=["drlf"],
    package_dir={"drlf": "python/drlf"},
    package_data={"drlf": ["*.pyi", "py.typed"]},
    ext_modules=[Extension("drlf._drlf", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    # setuptools' own build folder, apart from CMake's build/ (which it would otherwise share).
    options={"build": {"build_base": "build/setuptools"}},
    zip_safe=False,
)
