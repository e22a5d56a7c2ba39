"""The build of `pip install --no-build-isolation ./python` (pyproject.toml: setuptools).

The compiled module fxsmc._fxsmc comes from the project's CMake (the repository root, one folder
up): with FXSMC_CMAKE_BUILD_DIR set (absolute, or relative to the repository root, e.g. `build`)
the module is built (`cmake --build DIR --target _fxsmc`: nothing to do when it is up to date)
and taken from that existing build folder; without it a fresh Release build of the library and
the module is configured in setuptools' temporary folder (slow: the whole library compiles).
The wheel holds fxsmc/*.py, the module, the back-end modules (fxsmc_urdf.so, fxsmc_pagmo.so) and the
paper's configurations (configs/paper/*.toml).
"""
import os
import pathlib
import re
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent


def _version():
    m = re.search(r"project\(fxsmc\s+VERSION\s+([0-9][0-9.]*)", (ROOT / "CMakeLists.txt").read_text())
    if m is None:
        sys.exit(f"fxsmc setup.py: no `project(fxsmc VERSION ...)` in {ROOT / 'CMakeLists.txt'}")
    return m.group(1)


def _env():
    # A nested make must not inherit the jobserver of an outer `make test`.
    return {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL")}


def _run(cmd):
    print("fxsmc setup.py:", " ".join(map(str, cmd)), flush=True)
    subprocess.run(list(map(str, cmd)), check=True, env=_env())


def _cache_value(build_dir, name):
    for line in (build_dir / "CMakeCache.txt").read_text().splitlines():
        if line.startswith(name + ":"):
            return line.split("=", 1)[1]
    return None


class CMakeBuild(build_ext):
    """Builds fxsmc._fxsmc with the project's CMake and copies it (and configs/paper) into the wheel."""

    def build_extension(self, ext):
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 2))
        given = os.environ.get("FXSMC_CMAKE_BUILD_DIR")
        if given:
            build_dir = pathlib.Path(given)
            build_dir = build_dir if build_dir.is_absolute() else ROOT / build_dir
            if not (build_dir / "CMakeCache.txt").is_file():
                sys.exit(f"fxsmc setup.py: FXSMC_CMAKE_BUILD_DIR = {given}: {build_dir} is not a configured CMake "
                         "build folder (no CMakeCache.txt); configure it first (cmake --preset release) or unset "
                         "the variable for a fresh build")
            source = _cache_value(build_dir, "fxsmc_SOURCE_DIR")
            if source is None or pathlib.Path(source).resolve() != ROOT:
                sys.exit(f"fxsmc setup.py: FXSMC_CMAKE_BUILD_DIR = {given}: {build_dir} builds {source}, not {ROOT}")
        else:
            build_dir = pathlib.Path(self.build_temp).resolve() / "cmake"
            _run(["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release", "-DFXSMC_BUILD_PYTHON=ON",
                  "-DFXSMC_BUILD_TESTS=OFF", "-DFXSMC_BUILD_BENCH=OFF", "-DFXSMC_BUILD_EXAMPLES=OFF",
                  f"-DPython_EXECUTABLE={sys.executable}"])
        _run(["cmake", "--build", build_dir, "--target", "_fxsmc", "-j", jobs])
        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        module = build_dir / "python" / "fxsmc" / f"_fxsmc{suffix}"
        if not module.is_file():
            found = sorted(p.name for p in (build_dir / "python" / "fxsmc").glob("_fxsmc*"))
            sys.exit(f"fxsmc setup.py: {module} was not built (found {found or 'nothing'}): the build folder's "
                     f"Python ({_cache_value(build_dir, 'Python_EXECUTABLE')}) is not this interpreter "
                     f"({sys.executable}, extension suffix {suffix})")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(module, target)
        # The optional back-ends (fxsmc_urdf.so: DART; fxsmc_pagmo.so: pagmo2), built with the library and
        # loaded on first use from beside the extension (include/fxsmc/core/module.hpp).
        for m in sorted((build_dir / "lib" / "fxsmc").glob("fxsmc_*.so")):
            shutil.copyfile(m, target.parent / m.name)
        configs = target.parent / "configs" / "paper"
        configs.mkdir(parents=True, exist_ok=True)
        for f in sorted((ROOT / "configs" / "paper").glob("*.toml")):
            shutil.copyfile(f, configs / f.name)


def _options():
    """With FXSMC_CMAKE_BUILD_DIR, setuptools' working folders go under it too (python/ stays clean)."""
    given = os.environ.get("FXSMC_CMAKE_BUILD_DIR")
    if not given:
        return {}
    base = pathlib.Path(given) if pathlib.Path(given).is_absolute() else ROOT / given
    work = base / "python-setuptools"
    work.mkdir(parents=True, exist_ok=True)
    return {"build": {"build_base": str(work)}, "egg_info": {"egg_base": str(work)}}


setup(
    options=_options(),
    version=_version(),
    packages=["fxsmc"],
    ext_modules=[Extension("fxsmc._fxsmc", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
)
