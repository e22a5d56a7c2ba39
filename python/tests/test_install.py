"""Issue 13 item 13: the package is pip-installed (the CTest fixture python_install puts it into
build/venv) and imports from any folder, with its compiled module and the paper's configurations."""
import json
import os
import pathlib
import subprocess
import sys
import sysconfig

import fxsmc
from conftest import ROOT

SITE = pathlib.Path(sysconfig.get_paths()["platlib"]).resolve()


def test_these_tests_run_against_the_installed_package():
    assert sys.prefix != sys.base_prefix, "run pytest with the venv's python (build/venv/bin/python)"
    assert pathlib.Path(fxsmc.__file__).resolve().is_relative_to(SITE)


def test_installed_package_imports_and_runs_outside_the_repository(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    code = ("import json, fxsmc; c = fxsmc.paper_config('ofsmc', {'simulation.t_final': 0.5}); "
            "r = fxsmc.simulate(c); "
            "print(json.dumps([fxsmc.__file__, fxsmc._fxsmc.__file__, c.source, r.ok, fxsmc.__version__]))")
    p = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 0, p.stderr
    init, module, source, ok, version = json.loads(p.stdout)
    for f in (init, module, source):  # the package, its module and the packaged configs/paper copy
        assert pathlib.Path(f).resolve().is_relative_to(SITE), f
        assert not pathlib.Path(f).resolve().is_relative_to(ROOT / "python")
    assert source.endswith(os.path.join("configs", "paper", "ofsmc.toml"))
    assert ok and version == fxsmc.__version__
