"""Experiment files: load a TOML, validate every key, apply ``--set`` overrides.

An experiment file has the sections of :data:`~swarm_mj.config.sections.SECTIONS`, each a
frozen dataclass owned by its component (``[motion]`` -> ``MotionSettings``, ...): its
fields are the section's keys, with type, default, bounds, unit, doc and the keys each
needs (:mod:`swarm_mj.config.fields`). Every key is optional except ``world.n_robots``;
an unknown section or key, a value of the wrong type or out of range, a key that moved or
was removed, and a key set where it does nothing are each a
:class:`~swarm_mj.errors.UserError` naming the file and the dotted key. Lengths are in
metres, times in seconds, angles in radians (a key written in degrees says so and is
converted once, here).

The key reference is generated from the dataclasses (:mod:`swarm_mj.config.reference`).
Loading and validating imports no MuJoCo.
"""

from __future__ import annotations

import copy
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from swarm_mj.config.fields import show
from swarm_mj.config.profiles import expand_profile
from swarm_mj.config.schema import MOVED, REMOVED, REMOVED_CHOICES, REQUIRED, SCHEMA, Key
from swarm_mj.config.sections import SECTIONS
from swarm_mj.errors import UserError, check_known_keys, did_you_mean
from swarm_mj.plugins.spec import controller_section


@dataclass(frozen=True)
class ExperimentConfig:
    """A validated experiment: ``cfg.motion`` is the ``[motion]`` section's dataclass
    (:class:`~swarm_mj.config.sections.MotionSettings`), and so on for every section.

    ``source`` is the file it came from; ``raw`` the validated nested dict as the file
    writes it, defaults filled in (what ``--set`` overrides act on, what the trial's
    identity hashes, and what is written next to the results as ``config.json``);
    ``sections`` the dataclasses, in SI units.
    """

    source: str
    raw: dict[str, dict[str, Any]]
    sections: dict[str, Any]

    def __getattr__(self, name: str) -> Any:
        sections = self.__dict__.get("sections", {})
        if name in sections:
            return sections[name]
        raise AttributeError(name)

    @property
    def name(self) -> str:
        return self.raw["experiment"]["name"] or Path(self.source).stem

    def genome_ref(self) -> str:
        """The preset name or the genome file's path (resolved against the experiment file)."""
        g = self.raw["genome"]
        if g["path"]:
            return str((Path(self.source).parent / g["path"]).resolve())
        return g["preset"]


def _type_name(value: Any) -> str:
    return f"{value!r} ({type(value).__name__})"


def _check_number(source: str, key: str, value: Any, spec: Key, integer: bool) -> Any:
    ok = isinstance(value, int) if integer else isinstance(value, (int, float))
    if isinstance(value, bool) or not ok or (not integer and not math.isfinite(value)):
        raise UserError(source, key, _type_name(value), "an integer" if integer else "a number")
    lo, hi = spec.low, spec.high
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        rng = f">= {lo}" if hi is None else f"in [{lo}, {hi}]"
        raise UserError(source, key, repr(value), f"a number {rng}")
    return int(value) if integer else float(value)


def _check_value(source: str, key: str, value: Any, spec: Key) -> Any:
    kind = spec.kind
    if kind == "float":
        return _check_number(source, key, value, spec, integer=False)
    if kind == "int":
        return _check_number(source, key, value, spec, integer=True)
    if kind == "bool":
        if not isinstance(value, bool):
            raise UserError(source, key, _type_name(value), "true or false")
        return value
    if kind == "str":
        if not isinstance(value, str):
            raise UserError(source, key, _type_name(value), "a string")
        if spec.choices and value not in spec.choices:
            why = REMOVED_CHOICES.get((key, value))
            gone = f" ({value!r} was removed, {why})" if why else ""
            names = ", ".join(c or '"" (none)' for c in spec.choices)
            raise UserError(source, key, repr(value), "one of " + names + gone)
        return value
    if kind == "pair":
        if not isinstance(value, (list, tuple)) or len(value) not in (0, 2):
            shape = "[width, height]" if key.endswith("_size") else "[x, y]"
            raise UserError(source, key, _type_name(value), f"a pair {shape} in m")
        return tuple(_check_number(source, f"{key}[{i}]", v, spec, False) for i, v in
                     enumerate(value))
    if kind == "params":
        if not isinstance(value, dict):
            raise UserError(source, key, _type_name(value), "a table of integer parameters")
        out = {}
        for name, v in value.items():
            if isinstance(v, bool) or not isinstance(v, int):
                raise UserError(source, f"{key}.{name}", _type_name(v), "an integer")
            out[name] = v
        return out
    if kind in ("items", "goals"):
        from swarm_mj.world.object_specs import check_goal, check_item  # no MuJoCo

        check = check_item if kind == "items" else check_goal
        if not isinstance(value, (list, tuple)):
            raise UserError(source, key, _type_name(value), "a list of tables")
        return tuple(check(source, f"{key}[{i}]", o) for i, o in enumerate(value))
    if kind == "obstacles":
        return tuple(_check_obstacle(source, f"{key}[{i}]", o) for i, o in enumerate(value or ()))
    raise AssertionError(kind)


def _check_obstacle(source: str, key: str, obstacle: Any) -> dict:
    """An obstacle table: {kind="box", pos=[x,y], size=[hx,hy]} or {kind="cylinder", radius}."""
    if not isinstance(obstacle, dict):
        raise UserError(source, key, _type_name(obstacle), "a table {kind, pos, size|radius}")
    kind = obstacle.get("kind")
    allowed = {"box": {"kind", "pos", "size"}, "cylinder": {"kind", "pos", "radius"}}
    if kind not in allowed:
        raise UserError(source, f"{key}.kind", repr(kind), "'box' or 'cylinder'")
    check_known_keys(source, key, obstacle, allowed[kind])
    pair = Key("pair", (), low=-1e6)
    out = {"kind": kind, "pos": _check_value(source, f"{key}.pos", obstacle.get("pos"), pair)}
    if len(out["pos"]) != 2:
        raise UserError(source, f"{key}.pos", "[]", "a pair [x, y] in m")
    if kind == "box":
        size = _check_value(source, f"{key}.size", obstacle.get("size"), Key("pair", (), 0.001))
        if len(size) != 2:
            raise UserError(source, f"{key}.size", "[]", "half extents [hx, hy] in m")
        out["size"] = size
    else:
        out["radius"] = _check_number(source, f"{key}.radius", obstacle.get("radius"),
                                      Key("float", 0, low=0.001), False)
    return out


def check_not_removed(source: str, dotted: str) -> None:
    """Refuse a key that was removed or moved (:data:`~swarm_mj.config.schema.REMOVED`,
    :data:`~swarm_mj.config.schema.MOVED`), saying why or where it went."""
    why = REMOVED.get(dotted)
    if why is not None:
        raise UserError(source, dotted, f"a key that was removed ({why})", "none of it")
    if dotted in MOVED:
        raise UserError(source, dotted, "a key that moved",
                        f"{MOVED[dotted]} (swarm-mj migrate FILE.toml rewrites the file)")


def check_needs(source: str, raw: dict[str, dict[str, Any]]) -> None:
    """Refuse a key set away from its default where it does nothing: each of its
    :class:`~swarm_mj.config.fields.Need` must hold (``raw`` validated, defaults filled)."""
    for section, keys in SCHEMA.items():
        for name, spec in keys.items():
            value = raw[section][name]
            if not spec.needs or value == spec.default:
                continue
            others = [(need, raw[section_of][key_of])
                      for need in spec.needs
                      for section_of, key_of in [need.other.split(".")]]
            if all(need.holds(v) for need, v in others):
                continue
            found = " and ".join(f"{need.other} = {show(v)}" for need, v in others)
            raise UserError(source, f"{section}.{name}", f"{show(value)} with {found}",
                            " and ".join(need.describe() for need in spec.needs)
                            + f" (or {name} = {show(spec.default)})")


def sections_of(raw: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """The section dataclasses of a validated ``raw`` dict, units converted to SI."""
    return {name: cls(**{k: SCHEMA[name][k].to_si(v) for k, v in raw[name].items()})
            for name, cls in SECTIONS.items()}


def validate(data: dict, source: str) -> ExperimentConfig:
    """Validate a nested dict (as read from TOML) against :data:`SCHEMA`, its
    ``experiment.profile`` expanded first (:mod:`swarm_mj.config.profiles`) and a plugin's
    ``[controller]`` table checked against its own parameters (:mod:`swarm_mj.plugins`);
    every key's needs are checked last (:func:`check_needs`)."""
    data, controller = controller_section(expand_profile(data), source)  # swarm_mj.plugins
    raw: dict[str, dict[str, Any]] = {}
    for section in data:
        if section not in SCHEMA:
            raise UserError(source, section, "an unknown section",
                            "one of " + ", ".join(SCHEMA) + did_you_mean(section, SCHEMA))
        if not isinstance(data[section], dict):
            raise UserError(source, section, _type_name(data[section]), "a table")
    for section, keys in SCHEMA.items():
        given = data.get(section, {})
        for key in given:
            if key not in keys:
                check_not_removed(source, f"{section}.{key}")
                raise UserError(source, f"{section}.{key}", "an unknown key",
                                "one of " + ", ".join(keys) + did_you_mean(key, keys))
        out = {}
        for key, spec in keys.items():
            dotted = f"{section}.{key}"
            if key in given:
                out[key] = _check_value(source, dotted, given[key], spec)
            elif spec.default is REQUIRED:
                raise UserError(source, dotted, "nothing", "a value (this key is required)")
            else:
                out[key] = copy.deepcopy(spec.default)
        raw[section] = out
    g = raw["genome"]
    if bool(g["preset"]) == bool(g["path"]):
        raise UserError(source, "genome", f"preset={g['preset']!r}, path={g['path']!r}",
                        "exactly one of genome.preset and genome.path")
    check_needs(source, raw)
    return ExperimentConfig(source=source, raw=raw | ({"controller": controller} if controller
                                                      else {}), sections=sections_of(raw))


def _parse_override(text: str) -> tuple[list[str], Any]:
    """``'motion.k_att=0.5'`` -> (['motion', 'k_att'], 0.5); bare words become strings."""
    if "=" not in text:
        raise UserError("--set", "", repr(text), "key=value, e.g. motion.k_att=0.5")
    key, value_text = text.split("=", 1)
    path = key.strip().split(".")
    if len(path) < 2 or not all(path):
        raise UserError("--set", "", repr(key), "a dotted key section.key, e.g. world.n_robots")
    try:
        value = tomllib.loads(f"v = {value_text}")["v"]
    except tomllib.TOMLDecodeError:
        value = value_text  # a bare word: motion.search=alpha
    return path, value


def set_dotted(data: dict, path: list[str], value: Any, source: str = "--set") -> None:
    """Set ``value`` at the key ``path`` (``['motion', 'k_att']``) of nested dict ``data``,
    creating tables on the way; ``source`` names the input in an error."""
    node = data
    for part in path[:-1]:
        node = node.setdefault(part, {})
        if not isinstance(node, dict):
            raise UserError(source, ".".join(path), "a path through a non-table", "a key")
    node[path[-1]] = value


def apply_overrides(data: dict, overrides: list[str]) -> dict:
    """Return a copy of ``data`` with each ``key=value`` of ``overrides`` set at its path."""
    data = copy.deepcopy(data)
    for text in overrides:
        path, value = _parse_override(text)
        set_dotted(data, path, value)
    return data


def read_toml(path: Path, expected: str) -> dict:
    """The parsed TOML of ``path``; a missing, unreadable, non-UTF-8 or invalid file is a
    :class:`UserError` naming it (``expected`` says what a missing file should have been)."""
    source = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise UserError(source, "", "no such file", expected) from None
    except OSError as err:
        raise UserError(source, "", f"an unreadable file ({err.strerror})", "a TOML file") from None
    except UnicodeDecodeError:
        raise UserError(source, "", "bytes that are not UTF-8", "a UTF-8 TOML file") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise UserError(source, "", f"invalid TOML ({err})", "a valid TOML file") from None


def load_experiment(
    path: str | Path,
    overrides: list[str] = (),
    values: dict[str, Any] | None = None,
    values_source: str = "--set",
) -> ExperimentConfig:
    """Read, override and validate an experiment TOML file, and refuse configurations that
    cannot work (:mod:`swarm_mj.config.feasibility`).

    ``values`` (dotted key -> value, e.g. a sweep's grid point) are set first, then the
    ``key=value`` strings of ``overrides``; ``values_source`` names them in an error."""
    path = Path(path)
    source = str(path)
    data = read_toml(path, "an experiment TOML file")
    for key, value in (values or {}).items():
        set_dotted(data, key.split("."), copy.deepcopy(value), values_source)
    data = apply_overrides(data, list(overrides))
    cfg = validate(data, source)
    from swarm_mj.config.feasibility import check_feasible

    check_feasible(cfg)
    return cfg
