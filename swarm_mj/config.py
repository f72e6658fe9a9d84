"""Experiment files: load a TOML, validate every key, apply ``--set`` overrides.

An experiment file has the sections below; every key is optional except where marked,
and an unknown section or key, a value of the wrong type or out of range is a
:class:`~swarm_mj.errors.UserError` naming the file and the dotted key. Lengths are in
metres, times in seconds, angles in radians.

    [experiment]  name, description
    [genome]      preset | path, params = {xN = 7, yN = 3}
    [world]       n_robots (required), fidelity, arena_size, walls, placement_size,
                  obstacles, ir_range, control_period
    [medium]      cutoff (D), loss, latency, duplicate
    [motion]      springs (gamma | delta), search (alpha | beta), k_att, L_att, k_rep,
                  L_rep, gain, speed_max, deadband, turn_gain, search_speed, ...
    [faults]      kill_time, kill_count, kill_from, kill_rate, remove_dead, stall_*, mute_*
    [repair]      timeout
    [noise]       ir_sigma, ir_dropout, wheel_sigma, wheel_slip
    [tracking]    position_sigma, yaw_sigma, rate
    [objects]     items (movable boxes and cylinders), goals (goal zones)
    [locomotion]  goal, leader, start, speed, duration, travel, min_match, steer, arrive_radius,
                  carry, carry_turn, approach, square
    [stop]        max_time, speed_threshold, hold_time

See ``docs/experiments.md`` for every key with its meaning and default.
"""

from __future__ import annotations

import copy
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from swarm_mj.errors import UserError, check_known_keys, did_you_mean


@dataclass(frozen=True)
class Key:
    """One config key: its type, default (``REQUIRED`` if none) and allowed values."""

    kind: str  # "float", "int", "bool", "str", "pair", "params", "obstacles"
    default: Any
    low: float | None = None  # inclusive lower bound for numbers
    high: float | None = None  # inclusive upper bound for numbers
    choices: tuple[str, ...] | None = None
    doc: str = ""


REQUIRED = object()

SCHEMA: dict[str, dict[str, Key]] = {
    "experiment": {
        "name": Key("str", "", doc="experiment name (defaults to the file name)"),
        "description": Key("str", "", doc="free text"),
    },
    "genome": {
        "preset": Key("str", "", doc="a genome in experiments/genomes/ (chain, creature)"),
        "path": Key("str", "", doc="a genome TOML file, relative to the experiment file"),
        "params": Key("params", {}, doc="genome parameter overrides, e.g. {xN = 7, yN = 3}"),
    },
    "world": {
        "n_robots": Key("int", REQUIRED, low=1, high=100_000, doc="flock size N"),
        "fidelity": Key("str", "planar", choices=("planar", "wheeled"), doc="robot model"),
        "arena_size": Key("pair", (1.7, 1.8), low=0.2, doc="arena interior (width, height), m"),
        "walls": Key("bool", True, doc="surround the arena with walls"),
        "placement_size": Key(
            "pair", (), low=0.05, doc="initial placement region (w, h), m; [] = whole arena"
        ),
        "obstacles": Key("obstacles", (), doc="list of {kind, pos, size|radius} tables"),
        "ir_range": Key("float", 0.05, low=0.005, high=1.0, doc="IR sensor range, m"),
        "control_period": Key("float", 0.1, low=0.01, high=1.0, doc="controller tick, s"),
    },
    "medium": {
        "cutoff": Key("float", 0.432, low=0.01, doc="D: connections longer than this are cut, m"),
        "loss": Key("float", 0.0, low=0.0, high=0.99, doc="probability a message is dropped"),
        "latency": Key("int", 0, low=0, high=100, doc="extra delivery delay, control ticks"),
        "duplicate": Key("float", 0.0, low=0.0, high=0.99, doc="probability of a duplicate"),
    },
    "motion": {
        "springs": Key(
            "str", "delta", choices=("gamma", "delta"),
            doc="free robots: gamma = no spring, delta = repulsion spring",
        ),
        "search": Key("str", "beta", choices=("alpha", "beta"), doc="search of free robots"),
        "k_att": Key("float", 0.6, low=0.0, doc="attraction stiffness between linked robots"),
        "L_att": Key("float", 0.11, low=0.0, doc="attraction free length, m"),
        "k_rep": Key("float", 0.42, low=0.0, doc="repulsion stiffness"),
        "L_rep": Key("float", 0.324, low=0.0, doc="repulsion free length, m"),
        "gain": Key("float", 2.0, low=0.0, doc="G: commanded speed = G * k * extension, 1/s"),
        "speed_max": Key("float", 0.15, low=0.0, doc="commanded speed cap, m/s"),
        "deadband": Key("float", 0.01, low=0.0, doc="commanded speeds below this stop, m/s"),
        "turn_gain": Key("float", 3.0, low=0.0, doc="yaw rate per heading error, 1/s"),
        "search_speed": Key("float", 0.1, low=0.0, doc="speed of homing and following, m/s"),
        "follow_distance": Key("float", 0.02, low=0.0, doc="alpha: kept to the obstacle, m"),
        "wait_time": Key("float", 3.0, low=0.0, doc="alpha: stand still after a request, s"),
        "call_drift": Key(
            "float", 0.0, low=0.0,
            doc="beta: free robots drift towards recruiters' calls at this speed, m/s (0 = off)",
        ),
        "call_guidance": Key(
            "bool", False, doc="HOME heads for the lowest recruiters' call, not the centre",
        ),
        "follow_timeout": Key(
            "float", 20.0, low=0.0,
            doc="a searching robot that has followed obstacles this long without a request "
                "leaves for 3 s, homing with its IR ignored (0 = never, the paper's)",
        ),
        "closing_pull": Key(
            "str", "off", choices=("off", "structure", "partners"),
            doc="closing links: springs pull unlinked structure connections like links -- "
                "structure: of a robot with an open closing port; partners: an open closing "
                "C_out to an open C_in",
        ),
        "closing_make_way": Key(
            "float", 0.0, low=0.0,
            doc="closing links: a robot standing between two closing partners (inside the "
                "circle on them) drifts off their line at this speed, m/s (0 = off)",
        ),
        "cutoff_band": Key(
            "float", 0.0, low=0.0,
            doc="springs that are not links fade to zero over this band below D, m (0 = cut at D)",
        ),
        "structure_ignores_free": Key(
            "bool", False, doc="robots in the structure feel no spring from free robots",
        ),
        "structure_repulsion_only": Key(
            "bool", False,
            doc="two unlinked robots of the structure only repel (no pull beyond L_rep)",
        ),
        "structure_L_rep": Key(
            "float", 0.0, low=0.0,
            doc="free length of the repulsion between two unlinked robots of the structure, m "
                "(0 = L_rep)",
        ),
        "unfold": Key(
            "bool", False,
            doc="once no robot recruits, the structure drives without deadband or bending",
        ),
        "unfold_straighten": Key(
            "float", 0.0, low=0.0,
            doc="for this many s after unfolding starts, bending takes no reaction on a "
                "chain's robots: each inner robot drives to its partners' midpoint (0 = off)",
        ),
        "k_bend": Key(
            "float", 0.0, low=0.0,
            doc="bending stiffness: a robot inside a chain moves to its two partners' midpoint",
        ),
        "spring_range": Key(
            "bool", False,
            doc="springs act between every pair closer than D, not only over connections",
        ),
        "connection_memory": Key(
            "float", 0.0, low=0.0,
            doc="springs also act over pairs connected within this many s, while closer than D",
        ),
        "recruit_cone": Key(
            "float", 180.0, low=1.0, high=180.0,
            doc="recruit_order = outward: ask only neighbours within this half-angle of the "
                "growth direction, degrees (180 = no cone)",
        ),
        "recruit_patience": Key(
            "float", 3.0, low=0.0,
            doc="recruit_cone: after this long with nobody in the cone, ask anyone, s",
        ),
        "contact_stop": Key(
            "float", 0.0, low=0.0, high=0.05,
            doc="springs do not push towards an IR reading closer than this, m (0 = off)",
        ),
        "contact_stop_drift": Key(
            "bool", True,
            doc="contact_stop also holds back the drifts (call drift, ...); false = springs only",
        ),
        "home": Key(
            "str", "flock", choices=("flock", "structure", "recruiters", "body"),
            doc="where searching robots head: the flock's centre, the structure's, the "
                "recruiting robots' (the structure's once none recruits), or those recruiting "
                "on the first port type (the body's tip; else the recruiters')",
        ),
        "recruit_order": Key(
            "str", "id", choices=("id", "clearance", "outward"),
            doc="whom a recruiter asks first: id = round-robin in id order, clearance = the "
                "free neighbour farthest from it and from the structure robots it sees, "
                "outward = the free neighbour furthest out along its growth direction",
        ),
        "recruit_no_cross": Key(
            "bool", False,
            doc="a recruiter does not ask a neighbour whose link would cross a link of "
                "one of its connections",
        ),
        "branch_side": Key(
            "str", "away", choices=("away", "alternate"),
            doc="recruit_order = outward: a branch (a leg's root) grows away from the structure "
                "it sees, or square to its chain on alternate sides (by its gradient's parity)",
        ),
    },
    "faults": {
        "kill_time": Key("float", 0.0, low=0.0, doc="scheduled deaths happen at this time, s"),
        "kill_count": Key("int", 0, low=0, high=100_000, doc="robots killed at kill_time"),
        "kill_from": Key(
            "str", "structure", choices=("structure", "free", "any", "seed"),
            doc="which robots faults can hit (structure and any leave out the seed)",
        ),
        "kill_rate": Key("float", 0.0, low=0.0, doc="random deaths per robot per hour"),
        "remove_dead": Key("bool", False, doc="park dead robots outside the arena"),
        "stall_time": Key("float", 0.0, low=0.0, doc="scheduled stalls happen at this time, s"),
        "stall_count": Key("int", 0, low=0, high=100_000,
                           doc="robots whose wheels stick (radio alive) at stall_time"),
        "mute_time": Key("float", 0.0, low=0.0, doc="scheduled radio deaths at this time, s"),
        "mute_count": Key("int", 0, low=0, high=100_000,
                          doc="robots whose radio dies (wheels alive) at mute_time"),
    },
    "repair": {
        "timeout": Key(
            "float", 0.0, low=0.0,
            doc="a link silent this long is given up and its orphans dissolve, s (0 = off)",
        ),
    },
    "noise": {
        "ir_sigma": Key("float", 0.0, low=0.0, high=1.0, doc="IR range noise (Gaussian std), m"),
        "ir_dropout": Key("float", 0.0, low=0.0, high=1.0,
                          doc="probability an IR reading is lost"),
        "wheel_sigma": Key("float", 0.0, low=0.0, high=1.0,
                           doc="wheel-speed noise, std as a fraction of the command"),
        "wheel_slip": Key("float", 0.0, low=0.0, high=1.0,
                          doc="probability a wheel slips (drives nothing) for a tick"),
    },
    "tracking": {
        "position_sigma": Key("float", 0.0, low=0.0, high=1.0,
                              doc="camera position noise (Gaussian std), m"),
        "yaw_sigma": Key("float", 0.0, low=0.0, high=3.2, doc="camera heading noise, rad"),
        "rate": Key("float", 0.0, low=0.0, high=1000.0,
                    doc="camera frame rate, Hz; poses held between frames (0 = every tick)"),
    },
    "objects": {
        "items": Key("items", (), doc="movable objects: list of {kind = box | cylinder, pos, "
                     "size = [hx, hy, hz] | radius + height, mass, friction, yaw}"),
        "goals": Key("goals", (), doc="goal zones: list of {pos = [x, y], radius}"),
    },
    "locomotion": {
        "goal": Key("pair", (), low=-1e6,
                    doc="the goal [x, y] the finished structure travels to, m; [] = off"),
        "leader": Key("str", "head", doc="the role whose robots sense the goal's direction"),
        "start": Key("str", "complete", choices=("complete", "always"),
                     doc="when the goal is lit: complete = once the run is settled and "
                         "still (the grown structure), always = from the start"),
        "speed": Key("float", 0.05, low=0.0, high=1.0, doc="travel speed, m/s"),
        "duration": Key("float", 120.0, low=0.0, doc="the travel lasts at most this long, s"),
        "travel": Key("float", 0.0, low=0.0,
                      doc="success: the centroid travels this far towards the goal, m "
                          "(the run ends there; 0 = travel for the whole duration)"),
        "min_match": Key("float", 0.9, low=0.0, high=1.0,
                         doc="success: phenotype match for at least this share of the travel"),
        "steer": Key("str", "goal", choices=("goal", "object"),
                     doc="leaders head for the goal, or push the first object into it "
                         "(they sense its position as they sense the goal)"),
        "arrive_radius": Key("float", 0.0, low=0.0,
                             doc="a leader closer than this to the goal senses no heading, m"),
        "carry": Key("float", 0.0, low=0.0, high=10.0,
                     doc="steer object: a pushing leader closer than this to the object's "
                         "centre keeps pushing on any side of it and heads straight from the "
                         "object to the goal, m (0 = off)"),
        "carry_turn": Key("float", 0.0, low=0.0, high=90.0,
                          doc="steer object: a carrying leader's heading turns from the "
                              "object-to-goal direction towards its aim beyond the object by "
                              "at most this, degrees"),
        "approach": Key("float", 0.0, low=0.0, high=10.0,
                        doc="steer object: a pushing leader aims at the point of the "
                            "object-to-goal line this far ahead of the point nearest to it "
                            "(no farther than its aim beyond the object), m (0 = off: it "
                            "aims beyond the object)"),
        "square": Key("float", 0.0, low=0.0, high=10.0,
                      doc="a leader (steer object: a pushing leader) turns the structure "
                          "about itself so that the line through its linked connections is "
                          "square to its heading, at this rate per radian off, 1/s (0 = off)"),
    },
    "stop": {
        "max_time": Key("float", 600.0, low=0.0, doc="time limit, simulated s"),
        "speed_threshold": Key("float", 0.005, low=0.0, doc="a robot slower than this is still"),
        "hold_time": Key("float", 2.0, low=0.0, doc="every robot still for this long: stop, s"),
        "local_hold_time": Key(
            "float", 1.0, low=0.0,
            doc="robot-local stop: a robot whose view did not change this long is done, s",
        ),
    },
}


@dataclass(frozen=True)
class Section:
    """A validated config section: attribute access to its keys."""

    values: dict[str, Any]

    def __getattr__(self, name: str) -> Any:
        try:
            return self.values[name]
        except KeyError:
            raise AttributeError(name) from None


@dataclass(frozen=True)
class ExperimentConfig:
    """A validated experiment: one :class:`Section` per schema section.

    ``source`` is the file it came from; ``raw`` the validated nested dict (what
    ``--set`` overrides act on, and what is written next to the results).
    """

    source: str
    raw: dict[str, dict[str, Any]]

    def __getattr__(self, name: str) -> Section:
        if name in SCHEMA:
            return Section(self.raw[name])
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
            raise UserError(source, key, repr(value), "one of " + ", ".join(spec.choices))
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


def validate(data: dict, source: str) -> ExperimentConfig:
    """Validate a nested dict (as read from TOML) against :data:`SCHEMA`."""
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
    mo = raw["motion"]
    if mo["unfold_straighten"] > 0.0 and not (mo["unfold"] and mo["k_bend"] > 0.0):
        raise UserError(source, "motion.unfold_straighten",
                        f"{mo['unfold_straighten']:g} with motion.unfold = "
                        f"{str(mo['unfold']).lower()} and motion.k_bend = {mo['k_bend']:g}",
                        "motion.unfold = true and motion.k_bend > 0 (or unfold_straighten = 0)")
    return ExperimentConfig(source=source, raw=raw)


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
    cannot work (:mod:`swarm_mj.feasibility`).

    ``values`` (dotted key -> value, e.g. a sweep's grid point) are set first, then the
    ``key=value`` strings of ``overrides``; ``values_source`` names them in an error."""
    path = Path(path)
    source = str(path)
    data = read_toml(path, "an experiment TOML file")
    for key, value in (values or {}).items():
        set_dotted(data, key.split("."), copy.deepcopy(value), values_source)
    data = apply_overrides(data, list(overrides))
    cfg = validate(data, source)
    from swarm_mj.feasibility import check_feasible

    check_feasible(cfg)
    return cfg
