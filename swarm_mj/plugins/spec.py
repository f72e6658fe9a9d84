"""The ``[controller]`` section of an experiment: which plugin drives the robots, and its
parameters.

    [controller]
    class = "package.module:Name"   # a class importable by its dotted path
    gain = 2.0                      # its own parameters: the fields of Name.Params

``class`` names a controller class (:mod:`swarm_mj.plugins.base`); every other key of the
section is one of its parameters, checked against the frozen dataclass ``Name.Params``
the class declares (an unknown key or a value of the wrong type is a one-line
:class:`~swarm_mj.errors.UserError`). An experiment with a ``[controller]`` class may leave
out ``[genome]``: the plugin then runs alone (the growth service runs a genome that never
makes a link, :data:`SOLO_GENOME`). Without a ``[controller]`` section the paper's
controller (springs and search) runs, and the config is the same as before (no
``controller`` key in it, so no trial's identity changed).
"""

from __future__ import annotations

import dataclasses
import importlib
import math
import typing
from pathlib import Path
from typing import Any

from swarm_mj.errors import UserError

#: The genome an experiment without ``[genome]`` runs (a plugin alone): no links.
SOLO_GENOME = Path(__file__).with_name("solo_genome.toml")


def import_class(path: str, source: str = "controller", where: str = "controller.class"):
    """The class ``"package.module:Name"`` names; a one-line :class:`UserError` if it cannot
    be imported."""
    if not isinstance(path, str) or path.count(":") != 1 or not all(path.split(":")):
        raise UserError(source, where, repr(path), "'package.module:Name'")
    module_name, name = path.split(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError as err:
        raise UserError(source, where, f"{path!r} ({type(err).__name__}: {err})",
                        "a module importable from sys.path / PYTHONPATH") from None
    cls = getattr(module, name, None)
    if not isinstance(cls, type):
        raise UserError(source, where, f"{path!r} (no class {name!r} in {module_name})",
                        "a controller class")
    if not callable(getattr(cls, "step", None)):
        raise UserError(source, where, f"{path!r} (a class without step())",
                        "a controller class with step(view) -> (wheels, messages)")
    return cls


def _params_class(cls):
    params = getattr(cls, "Params", None)
    if params is None:
        return None
    if not dataclasses.is_dataclass(params):
        raise UserError("controller", "controller.class", f"{cls.__name__}.Params, "
                        "not a dataclass", "a frozen dataclass of parameters")
    return params


def _check_param(source: str, key: str, value: Any, kind: Any) -> Any:
    """``value`` as the dataclass field type ``kind`` (float, int, bool, str, tuple)."""
    origin = typing.get_origin(kind) or kind
    found = f"{value!r} ({type(value).__name__})"
    if origin is bool:
        if not isinstance(value, bool):
            raise UserError(source, key, found, "true or false")
        return value
    if origin is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise UserError(source, key, found, "an integer")
        return value
    if origin is float:
        if isinstance(value, bool) or not isinstance(value, int | float) \
                or not math.isfinite(value):
            raise UserError(source, key, found, "a number")
        return float(value)
    if origin is str:
        if not isinstance(value, str):
            raise UserError(source, key, found, "a string")
        return value
    if origin in (tuple, list):
        if not isinstance(value, list | tuple):
            raise UserError(source, key, found, "a list")
        return list(value)
    return value


def check_params(cls, given: dict, source: str) -> dict:
    """The plugin's parameters: ``given`` checked against ``cls.Params`` (every field, its
    default filled in), as plain TOML data; a one-line :class:`UserError` names the key."""
    params = _params_class(cls)
    if params is None:
        if given:
            key = sorted(given)[0]
            raise UserError(source, f"controller.{key}", "an unknown key",
                            f"none ({cls.__name__} declares no Params)")
        return {}
    fields = {f.name: f for f in dataclasses.fields(params)}
    for key in sorted(given):
        if key not in fields:
            from swarm_mj.errors import did_you_mean

            raise UserError(source, f"controller.{key}", "an unknown key",
                            "one of class, " + ", ".join(fields) + did_you_mean(key, fields))
    hints = typing.get_type_hints(params)
    out = {}
    for name, f in fields.items():
        if name in given:
            out[name] = _check_param(source, f"controller.{name}", given[name], hints[name])
        elif f.default is not dataclasses.MISSING:
            out[name] = f.default
        elif f.default_factory is not dataclasses.MISSING:
            out[name] = f.default_factory()
        else:
            raise UserError(source, f"controller.{name}", "nothing", "a value (required)")
    try:
        params(**out)
    except (TypeError, ValueError) as err:  # the dataclass's own checks (__post_init__)
        raise UserError(source, "controller", str(err).splitlines()[0], "valid parameters") \
            from None
    return {k: tuple(v) if isinstance(v, list) else v for k, v in out.items()}


def controller_section(data: dict, source: str) -> tuple[dict, dict | None]:
    """``(data without its [controller] table, that table validated)``: ``data`` is the
    experiment as read from TOML (not changed); the section is ``{"class": ..., param:
    value, ...}``, or None without one.

    With a class and no ``[genome]``, the data returned gets ``genome.path`` =
    :data:`SOLO_GENOME` (the plugin runs alone)."""
    if "controller" not in data:
        return data, None
    data = dict(data)
    table = data.pop("controller")
    if not isinstance(table, dict):
        raise UserError(source, "controller", f"{table!r} ({type(table).__name__})", "a table")
    table = dict(table)
    path = table.pop("class", None)
    if path is None:
        raise UserError(source, "controller.class", "nothing",
                        "a controller class 'package.module:Name'")
    cls = import_class(path, source)
    section = {"class": path, **check_params(cls, table, source)}
    genome = data.get("genome")
    if not genome or not (genome.get("preset") or genome.get("path")):
        data["genome"] = {**(genome or {}), "path": str(SOLO_GENOME)}
    return data, section


def plugin_params(cls, section: dict):
    """An instance of ``cls.Params`` from the validated section (None without Params)."""
    params = _params_class(cls)
    if params is None:
        return None
    return params(**{k: v for k, v in section.items() if k != "class"})
