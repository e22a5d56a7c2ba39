"""fxsmc: fixed-time sliding-mode observer-based control (FFSMC / FTSMC / OFSMC) from Python.

The numerics are the C++ library's (compiled module ``fxsmc._fxsmc``); this package re-exports
it and adds plotting helpers (``fxsmc.plot``). See docs/python.md.

    import fxsmc
    r = fxsmc.simulate('configs/paper/ffsmc.toml')
    r.metrics['IAE_e1'], r.t, r.u            # dict as metrics.json; NumPy views, shape (n,)
"""
import numbers as _numbers
import os as _os
import warnings as _warnings

from . import _fxsmc
from ._fxsmc import (Config, ConfigError, Controller, Plant, Result, __version__, exact_fixed_time_bound, load_config,
                     metric_table)

__all__ = ["Config", "ConfigError", "Controller", "DivergenceWarning", "Plant", "Result", "Reproduction", "bounds",
           "exact_fixed_time_bound", "load_config", "metric_table", "paper_config", "reproduce", "simulate",
           "toml_value"]

PAPER_METHODS = ("ffsmc", "ftsmc", "ofsmc")


class DivergenceWarning(RuntimeWarning):
    """A simulation diverged; the Result holds the samples up to the divergence."""


def toml_value(value):
    """The TOML literal of a Python value: bool, int, float, str, or a sequence of them.

    Used by Config.set so that cfg.set(key, value) is the CLI's --set key=<literal>.
    """
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, _numbers.Integral):
        return str(int(value))
    if isinstance(value, _numbers.Real):
        return repr(float(value))  # shortest round-trip form; 'inf'/'nan' are TOML too
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if hasattr(value, "tolist") and not isinstance(value, (list, tuple)):
        value = value.tolist()  # NumPy arrays and scalars
        if not isinstance(value, list):
            return toml_value(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {type(value).__name__} {value!r} as a TOML value")


def _config_set(self, key, value):
    """Set one key (the TOML key, e.g. 'gains.a', 'simulation.t_final', 'method') and re-validate.

    Equivalent to the CLI's ``--set key=value``: the same parser and validator run, so a
    violation raises fxsmc.ConfigError with the CLI's message; the Config is then unchanged.
    Returns self, so calls chain: cfg.set('method', 'ofsmc').set('simulation.t_final', 5).
    """
    self.set_toml(f"{key}={toml_value(value)}")
    return self


def _config_get(self, key):
    """The effective value under a TOML key (defaults included), e.g. cfg.get('gains.a') or one
    element cfg.get('gains.a[0]'); read from the same key table as the TOML reader."""
    return self._get(key)


Config.set = _config_set
Config.get = _config_get


def _as_overrides(overrides):
    if overrides is None:
        return []
    if isinstance(overrides, dict):  # {'gains.a': [...]} -> ['gains.a=[...]']
        return [f"{k}={toml_value(v)}" for k, v in overrides.items()]
    return list(overrides)


def simulate(config, overrides=(), plant=None):
    result = _fxsmc._simulate(config, _as_overrides(overrides), plant)
    if not result.ok:
        _warnings.warn(f"fxsmc: {result.message}; the result keeps the samples up to then",
                       DivergenceWarning, stacklevel=2)
    return result


simulate.__doc__ = _fxsmc._simulate.__doc__.split("\n\n", 1)[1] + """
overrides may also be a dict {'gains.a': [7, 7, 30, 10]} (values written with toml_value).
"""


def bounds(config, overrides=()):
    """Settling-time bounds of Theorem 3 for a configuration (path or Config).

    Returns the dict that metrics.json holds under "bounds": T1, T2, T (paper's formulas, s),
    T1_exact, T2_terms (4 floats: eq. (24) terms as printed), T2_terms_corrected,
    T2_terms_exact, T2_exact_cascade, T_exact (s), omega1/omega2 and which gain sets them,
    rho (4 floats, eq. 22). For FTSMC (finite time) T1, T2, T are None and 'note' says why.
    """
    if not isinstance(config, Config):
        config = load_config(_os.fspath(config), _as_overrides(overrides))
    elif overrides:
        config = config.with_overrides(_as_overrides(overrides))
    return _fxsmc._bounds(config)


def _package_configs():
    return _os.path.join(_os.path.dirname(__file__), "configs", "paper")


def _paper_dir(config_dir):
    if config_dir is not None:
        return _os.fspath(config_dir)
    if _os.path.exists(_os.path.join("configs", "paper", "ffsmc.toml")):
        return _os.path.join("configs", "paper")  # the CLI's choice: relative to the cwd
    return _package_configs()


def paper_config(method="ffsmc", overrides=()):
    """The paper's Table 1 configuration for 'ffsmc', 'ftsmc' or 'ofsmc' (a Config).

    Taken from ./configs/paper when it exists (as the CLI does), else the copy shipped in the package.
    """
    if method not in PAPER_METHODS:
        raise ValueError(f"method = {method!r} must be one of {PAPER_METHODS}")
    return load_config(_os.path.join(_paper_dir(None), f"{method}.toml"), _as_overrides(overrides))


class Reproduction:
    """The three runs of Section 5. table2: the dict of the CLI's table2.json; results: method -> Result."""

    def __init__(self, table2, results):
        self.table2 = table2
        self.results = results

    def __getitem__(self, method):
        return self.results[method]

    def __repr__(self):
        rows = ", ".join(f"{m}: IAE_e1 = {self.table2[m]['IAE_e1']:.6g}" for m in PAPER_METHODS)
        return f"<fxsmc.Reproduction t_f = {self.table2['t_final']:g} s; {rows}>"


def reproduce(t_final=10.0, at=(1.0, 2.0, 5.0), config_dir=None, overrides=()):
    """Re-run the paper's Section 5 (FFSMC, FTSMC, OFSMC), as ``fxsmc reproduce`` without files.

    t_final     final time (s); the paper does not state it (10 s is the CLI's default)
    at          also report Table 2 at these t_f (s), under table2['by_t_final']['1'] etc.
    config_dir  folder with ffsmc.toml, ftsmc.toml, ofsmc.toml (default: ./configs/paper, else
                the package's copy)
    overrides   'key=value' strings (or a dict) applied to all three configurations
    Returns a Reproduction: .table2 (dict equal to the CLI's table2.json: per method the Table 2
    indexes, convergence times, chattering; 'paper_as_printed' holds the paper's numbers) and
    .results {'ffsmc': Result, 'ftsmc': Result, 'ofsmc': Result}.
    """
    table2, results = _fxsmc._reproduce(_paper_dir(config_dir), float(t_final), [float(a) for a in at],
                                        _as_overrides(overrides))
    for m, r in results.items():
        if not r.ok:
            _warnings.warn(f"fxsmc: {m}: {r.message}", DivergenceWarning, stacklevel=2)
    return Reproduction(table2, results)
