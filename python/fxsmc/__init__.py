"""fxsmc: fixed-time sliding-mode observer-based control (FFSMC / FTSMC / OFSMC) from Python.

The numerics are the C++ library's (compiled module ``fxsmc._fxsmc``); this package re-exports
it and adds plotting helpers (``fxsmc.plot``). See docs/python.md.

    import fxsmc
    r = fxsmc.simulate('configs/paper/ffsmc.toml')
    r.metrics['IAE_e1'], r.t, r.u            # dict as metrics.json; NumPy views, shape (n,)
"""
import collections.abc as _abc
import numbers as _numbers
import os as _os
import warnings as _warnings

from . import _fxsmc
from ._fxsmc import (ArmController, Config, ConfigError, ConfigTypeError, Controller, Plant, Result,
                     __version__, exact_fixed_time_bound, metric_table, tune)

__all__ = ["ArmController", "Config", "ConfigError", "ConfigTypeError", "Controller", "DivergenceWarning", "Plant", "Result",
           "Reproduction", "bounds", "exact_fixed_time_bound", "load_config", "metric_table", "paper_config",
           "reproduce", "simulate", "toml_value", "tune"]

PAPER_METHODS = ("ffsmc", "ftsmc", "ofsmc")


class DivergenceWarning(RuntimeWarning):
    """A simulation diverged; the Result holds the samples up to the divergence."""


# ---- Arguments: every public entry point checks its arguments here (types, strings vs
# sequences) and hands the values to the C++ parser and validator, which own the rules of every
# configuration key. A bad argument raises fxsmc.ConfigError ("fxsmc.FUNCTION: ARGUMENT = VALUE
# RULE", the format of the configuration messages), a wrong type fxsmc.ConfigTypeError (also a
# TypeError).

def _bad(where, name, value, rule, type_error=True):
    return _fxsmc._argument_error(where, name, value, rule, type_error)


_OVERRIDES_RULE = "must be a list of 'key=value' strings (TOML values, as the CLI's --set) or a dict {key: value}"


def _key(where, name, key):
    """A TOML key argument ('gains.a', 'gains.a[0]')."""
    if not isinstance(key, str):
        raise _bad(where, name, key, "must be a str, a TOML key such as 'gains.a' or 'gains.a[0]'")
    if not key or "=" in key or "\n" in key:
        raise _bad(where, name, key, "must be a TOML key such as 'gains.a' or 'gains.a[0]' (no '=')", False)
    return key


def _overrides(where, overrides):
    """-> the list of 'key=value' strings of an overrides argument."""
    if overrides is None:
        return []
    if isinstance(overrides, (str, bytes)):
        raise _bad(where, "overrides", overrides, _OVERRIDES_RULE + ", not one string (write [" + repr(overrides) + "])")
    if isinstance(overrides, _abc.Mapping):  # {'gains.a': [...]} -> ['gains.a=[...]']
        return [f"{_key(where, 'overrides key', k)}={_toml(v, where, f'overrides[{k!r}]')}" for k, v in overrides.items()]
    if not isinstance(overrides, _abc.Iterable):
        raise _bad(where, "overrides", overrides, _OVERRIDES_RULE)
    items = list(overrides)
    for i, o in enumerate(items):
        if not isinstance(o, str):
            raise _bad(where, f"overrides[{i}]", o, "must be a 'key=value' str (TOML value, as the CLI's --set)")
    return items


def _path(where, name, path):
    if not isinstance(path, (str, bytes, _os.PathLike)):
        raise _bad(where, name, path, "must be a path (str or os.PathLike)")
    return _os.fsdecode(path)


def _real(where, name, value):
    if isinstance(value, bool) or not isinstance(value, _numbers.Real):
        raise _bad(where, name, value, "must be a real number")
    return float(value)


def _toml_string(s):
    out = []
    for ch in s:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ch == "\t" or (ord(ch) >= 0x20 and ord(ch) != 0x7F and not 0xD800 <= ord(ch) <= 0xDFFF):
            out.append(ch)
        else:  # control characters must be escaped in a TOML basic string (lone surrogates too)
            out.append(f"\\u{ord(ch):04X}")
    return '"' + "".join(out) + '"'


def _toml(value, where, name):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, _numbers.Integral):
        return str(int(value))
    if isinstance(value, _numbers.Real):
        return repr(float(value))  # shortest round-trip form; 'inf'/'nan' are TOML too
    if isinstance(value, str):
        return _toml_string(value)
    if hasattr(value, "tolist") and not isinstance(value, (list, tuple)):
        value = value.tolist()  # NumPy arrays and scalars
        if not isinstance(value, list):
            return _toml(value, where, name)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml(v, where, f"{name}[{i}]") for i, v in enumerate(value)) + "]"
    raise _bad(where, name, value, f"cannot be written as a TOML value (a {type(value).__name__}; use bool, int, "
               "float, str or a list of them)")


def toml_value(value):
    """The TOML literal of a Python value: bool, int, float, str, or a sequence of them.

    Used by Config.set so that cfg.set(key, value) is the CLI's --set key=<literal>. Anything else
    raises fxsmc.ConfigTypeError.
    """
    return _toml(value, "fxsmc.toml_value", "value")


def load_config(path, overrides=()):
    """Load a TOML configuration file and validate it.

    path       str or os.PathLike, e.g. 'configs/paper/ffsmc.toml'
    overrides  list of 'key=value' strings (value in TOML syntax), applied in order, exactly as the
               CLI's --set (e.g. ['simulation.t_final=20', 'method="ofsmc"']), or a dict {key: value}
    Returns a Config. Raises fxsmc.ConfigError with the CLI's messages on any violation.
    """
    where = "fxsmc.load_config"
    return _fxsmc._load_config(_path(where, "path", path), _overrides(where, overrides))


def _from_toml(text, name="<string>", overrides=()):
    """Parse TOML text; `name` labels the error messages; overrides as in load_config."""
    where = "fxsmc.Config.from_toml"
    if not isinstance(text, str):
        raise _bad(where, "text", text, "must be a str holding TOML")
    if not isinstance(name, str):
        raise _bad(where, "name", name, "must be a str (it labels the messages)")
    return Config._from_toml(text, name, _overrides(where, overrides))


def _config_set(self, key, value):
    """Set one key (the TOML key, e.g. 'gains.a', 'gains.a[0]', 'simulation.t_final', 'method')
    and re-validate.

    Equivalent to the CLI's ``--set key=value``: the same parser and validator run, so a
    violation raises fxsmc.ConfigError with the CLI's message; the Config is then unchanged.
    Returns self, so calls chain: cfg.set('method', 'ofsmc').set('simulation.t_final', 5).
    """
    where = "fxsmc.Config.set"
    self._set_toml(f"{_key(where, 'key', key)}={_toml(value, where, key)}")
    return self


def _config_set_toml(self, key_value):
    """Apply one override 'key=value' (value in TOML syntax), exactly like the CLI's --set.
    Raises ConfigError (configuration unchanged) on a violation. Returns self."""
    if not isinstance(key_value, str):
        raise _bad("fxsmc.Config.set_toml", "key_value", key_value, "must be a 'key=value' str")
    self._set_toml(key_value)
    return self


def _config_with_overrides(self, overrides):
    """A copy with more overrides ('key=value' strings or a dict, as load_config)."""
    return self._with_overrides(_overrides("fxsmc.Config.with_overrides", overrides))


def _config_get(self, key):
    """The effective value under a TOML key (defaults included), e.g. cfg.get('gains.a') or one
    element cfg.get('gains.a[0]'); read from the same key table as the TOML reader. KeyError for a
    key that does not exist."""
    return self._get(_key("fxsmc.Config.get", "key", key))


Config.from_toml = staticmethod(_from_toml)
Config.set = _config_set
Config.set_toml = _config_set_toml
Config.with_overrides = _config_with_overrides
Config.get = _config_get


def simulate(config, overrides=(), plant=None, engine="scalar"):
    if plant is not None and not isinstance(plant, Plant):
        raise _bad("fxsmc.simulate", "plant", plant, "must be a fxsmc.Plant or None")
    if engine not in ("scalar", "simd"):
        raise _bad("fxsmc.simulate", "engine", engine, "must be 'scalar' or 'simd'")
    result = _fxsmc._simulate(config, _overrides("fxsmc.simulate", overrides), plant, engine)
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
    where = "fxsmc.bounds"
    sets = _overrides(where, overrides)
    if isinstance(config, Config):
        config = config._with_overrides(sets) if sets else config
    else:
        config = _fxsmc._load_config(_path(where, "config", config), sets)
    return _fxsmc._bounds(config)


def _package_configs():
    return _os.path.join(_os.path.dirname(__file__), "configs", "paper")


def _paper_dir(config_dir):
    if config_dir is not None:
        return _path("fxsmc.reproduce", "config_dir", config_dir)
    if _os.path.exists(_os.path.join("configs", "paper", "ffsmc.toml")):
        return _os.path.join("configs", "paper")  # the CLI's choice: relative to the cwd
    return _package_configs()


def paper_config(method="ffsmc", overrides=()):
    """The paper's Table 1 configuration for 'ffsmc', 'ftsmc' or 'ofsmc' (a Config).

    Taken from ./configs/paper when it exists (as the CLI does), else the copy shipped in the package.
    """
    where = "fxsmc.paper_config"
    if not isinstance(method, str):
        raise _bad(where, "method", method, f"must be a str, one of {', '.join(PAPER_METHODS)}")
    sets = _overrides(where, overrides)
    Config._from_toml(f"method = {_toml_string(method)}", where, [])  # the schema's rule for `method`
    return _fxsmc._load_config(_os.path.join(_paper_dir(None), f"{method}.toml"), sets)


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
    where = "fxsmc.reproduce"
    t_final = _real(where, "t_final", t_final)  # its range: the rule of simulation.t_final
    if isinstance(at, (str, bytes)) or not isinstance(at, _abc.Iterable):
        raise _bad(where, "at", at, "must be a sequence of final times (s), e.g. (1.0, 2.0, 5.0)")
    at = [_real(where, f"at[{i}]", a) for i, a in enumerate(at)]
    table2, results = _fxsmc._reproduce(_paper_dir(config_dir), t_final, at, _overrides(where, overrides))
    for m, r in results.items():
        if not r.ok:
            _warnings.warn(f"fxsmc: {m}: {r.message}", DivergenceWarning, stacklevel=2)
    return Reproduction(table2, results)
