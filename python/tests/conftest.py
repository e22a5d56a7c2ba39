"""Shared fixtures: the repository root (tests run from it, as `ctest` does) and the CLI."""
import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAPER = ROOT / "configs" / "paper"


def cli_path():
    p = os.environ.get("FXSMC_CLI", str(ROOT / "build" / "bin" / "fxsmc"))
    assert os.path.exists(p), f"the fxsmc CLI is needed for the parity tests: {p} (set FXSMC_CLI)"
    return p


def run_cli(*args, cwd=ROOT):
    """-> CompletedProcess of `fxsmc ARGS` (text output)."""
    return subprocess.run([cli_path(), *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=300)


def cli_errors(stderr):
    """The violation lines the CLI prints ("fxsmc: error: MESSAGE")."""
    pre = "fxsmc: error: "
    return [line[len(pre):] for line in stderr.splitlines() if line.startswith(pre)]


def load_json(path):
    with open(path) as f:
        return json.load(f)


@pytest.fixture(autouse=True)
def _in_root(monkeypatch):
    monkeypatch.chdir(ROOT)  # 'configs/paper/...' paths resolve as in the README
