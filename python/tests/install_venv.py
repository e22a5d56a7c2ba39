"""The CTest fixture python_install: VENV := a venv with the package pip-installed, offline.

    install_venv.py VENV BUILD_DIR

Makes VENV (once) with `python -m venv --system-site-packages` (Debian's NumPy, SciPy, matplotlib,
pytest and the notebook packages stay visible; pip comes from ensurepip's bundled wheel, no
network), then `VENV/bin/python -m pip install --no-build-isolation --no-index ./python` with
FXSMC_CMAKE_BUILD_DIR=BUILD_DIR, so the module is the one this build folder compiled.
"""
import os
import pathlib
import subprocess
import sys
import venv

venv_dir, build_dir = (pathlib.Path(a).resolve() for a in sys.argv[1:3])
python_dir = pathlib.Path(__file__).resolve().parents[1]
py = venv_dir / "bin" / "python"
if not py.exists():
    venv.EnvBuilder(system_site_packages=True, with_pip=True, clear=True).create(venv_dir)
env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "MAKEFLAGS", "MFLAGS", "MAKELEVEL")}
env.update(FXSMC_CMAKE_BUILD_DIR=str(build_dir), PIP_DISABLE_PIP_VERSION_CHECK="1", PIP_NO_INPUT="1")
cmd = [str(py), "-m", "pip", "install", "--no-build-isolation", "--no-index", str(python_dir)]
print(" ".join(cmd), flush=True)
sys.exit(subprocess.run(cmd, env=env, cwd=python_dir.parent).returncode)
