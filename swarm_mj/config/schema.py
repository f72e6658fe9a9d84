"""The keys of an experiment file: one :class:`Key` per key of every section, with its type,
default (:data:`REQUIRED` if none), allowed range or values, and a line of documentation.

:data:`SCHEMA` is data only; :mod:`swarm_mj.config` validates a file against it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from swarm_mj.config.profiles import PROFILES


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

#: Keys that were removed, dotted -> why: a file that sets one is told so, not "unknown key".
REMOVED: dict[str, str] = {
    "motion.branch_side": "measured no better: docs/settling.md",
    "motion.connection_memory": "measured worse: docs/settling.md",
    "motion.recruit_cone": "measured no better: docs/settling.md",
    "motion.recruit_patience": "measured no better: docs/settling.md",
    "motion.structure_L_rep": "measured no better: docs/settling.md",
}

#: Values of a ``choices`` key that were removed, (dotted key, value) -> why.
REMOVED_CHOICES: dict[tuple[str, str], str] = {
    ("motion.home", "body"): "measured worse: docs/settling.md",
}

SCHEMA: dict[str, dict[str, Key]] = {
    "experiment": {
        "name": Key("str", "", doc="experiment name (defaults to the file name)"),
        "description": Key("str", "", doc="free text"),
        "profile": Key("str", "", choices=("", *PROFILES),
                       doc="a named bundle of keys, each overridable: settling (large "
                           "chains), settling-large (creatures in large flocks); "
                           "swarm_mj/config/profiles.py"),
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
        "contact_stop": Key(
            "float", 0.0, low=0.0, high=0.05,
            doc="springs do not push towards an IR reading closer than this, m (0 = off)",
        ),
        "contact_stop_drift": Key(
            "bool", True,
            doc="contact_stop also holds back the drifts (call drift, ...); false = springs only",
        ),
        "home": Key(
            "str", "flock", choices=("flock", "structure", "recruiters"),
            doc="where searching robots head: the flock's centre, the structure's, or the "
                "recruiting robots' (the structure's once none recruits)",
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
