"""A study's search space: experiment keys -> ranges or choices, checked against the keys'
bounds in :data:`~swarm_mj.config.SCHEMA`, and turned into Optuna suggestions.

    [tune.space]
    "motion.k_att" = { low = 0.3, high = 1.2 }              # a float range (the key's kind)
    "motion.L_att" = { low = 0.08, high = 0.2, log = true } # log scale
    "world.n_robots" = { low = 10, high = 30, step = 2 }    # an int key: an int range
    "motion.search" = { choices = ["alpha", "beta"] }       # categorical
    "motion.k_bend" = { low = 0.0, high = 1.0, when = { "motion.springs" = "delta" } }

``when`` makes a key conditional: it is searched only in candidates whose (earlier) space
key has one of the given values; otherwise the base experiment's value holds. Values are
written in the units of the experiment file (degrees for a ``deg`` key).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from swarm_mj.campaign.spec import _check_key
from swarm_mj.config import SCHEMA
from swarm_mj.errors import UserError, check_known_keys

_ENTRY_KEYS = ("low", "high", "log", "step", "choices", "when")


@dataclass(frozen=True)
class Param:
    """One searched key: ``kind`` is ``float``, ``int`` or ``choice``; ``when`` maps another
    space key to the values under which this one is searched (empty: always)."""

    key: str
    kind: str
    low: float | None = None
    high: float | None = None
    log: bool = False
    step: float | None = None
    choices: tuple[Any, ...] = ()
    when: tuple[tuple[str, tuple[Any, ...]], ...] = ()

    def active(self, values: dict[str, Any]) -> bool:
        """Whether this key is searched given the values chosen so far."""
        return all(values.get(k) in allowed for k, allowed in self.when)

    def suggest(self, trial) -> Any:
        """The value an Optuna trial suggests for this key."""
        if self.kind == "choice":
            return trial.suggest_categorical(self.key, list(self.choices))
        if self.kind == "int":
            return trial.suggest_int(self.key, int(self.low), int(self.high),
                                     step=int(self.step or 1), log=self.log)
        return trial.suggest_float(self.key, self.low, self.high, step=self.step, log=self.log)

    def levels(self, n: int = 3) -> list[Any]:
        """``n`` values spanning the range (log-spaced on a log scale), or every choice:
        the one-at-a-time levels of ``--sensitivity``."""
        if self.kind == "choice":
            return list(self.choices)
        lo, hi = float(self.low), float(self.high)
        if self.log:
            vals = [math.exp(math.log(lo) + (math.log(hi) - math.log(lo)) * i / (n - 1))
                    for i in range(n)]
        else:
            vals = [lo + (hi - lo) * i / (n - 1) for i in range(n)]
        if self.kind == "int":
            return sorted({int(round(v)) for v in vals})
        return [round(v, 12) for v in vals]

    def describe(self) -> str:
        if self.kind == "choice":
            text = "{" + ", ".join(map(str, self.choices)) + "}"
        else:
            text = f"[{self.low:g}, {self.high:g}]" + (" log" if self.log else "")
        if self.when:
            text += " when " + ", ".join(f"{k} in {list(v)}" for k, v in self.when)
        return text


def _number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def flatten_space(table: Any, prefix: str = "") -> Any:
    """Dotted keys from ``[tune.space]``: a table holding an entry key (low, high,
    choices, ...) is an entry; any other table is a level of the dotted key."""
    if not isinstance(table, dict):
        return table
    out: dict[str, Any] = {}
    for key, value in table.items():
        dotted = f"{prefix}{key}"
        if isinstance(value, dict) and value and not set(value) & set(_ENTRY_KEYS):
            out.update(flatten_space(value, dotted + "."))
        else:
            out[dotted] = value
    return out


def parse_space(source: str, table: Any) -> tuple[Param, ...]:
    """Validate ``[tune.space]`` (already flattened to dotted keys) into :class:`Param`s,
    in file order; a range outside a key's bounds, an empty space or a bad entry is a
    one-line :class:`UserError` naming the study file and the key."""
    if not isinstance(table, dict) or not table:
        raise UserError(source, "tune.space", repr(table) if table else "an empty space",
                        "at least one key = { low, high } or { choices = [...] }")
    params: list[Param] = []
    for key, entry in table.items():
        if key in ("sampler", "sampler_seed"):
            raise UserError(source, f"tune.space.{key}", "a study setting inside [tune.space]",
                            f"{key} under [tune], before the [tune.space] table")
        where = f"tune.space.{key!r}"
        _check_key(source, "tune.space", key)
        if not isinstance(entry, dict):
            raise UserError(source, where, repr(entry),
                            "{ low = .., high = .. } or { choices = [..] }")
        check_known_keys(source, where, entry, _ENTRY_KEYS)
        params.append(_param(source, where, key, entry, params))
    return tuple(params)


def _spec_of(key: str):
    section, _, name = key.partition(".")
    if section == "genome":  # genome.params.X: integers, no bounds
        from swarm_mj.config.fields import Key

        return Key("int", None)
    return SCHEMA[section][name]


def _param(source: str, where: str, key: str, entry: dict, earlier: list[Param]) -> Param:
    spec = _spec_of(key)
    when = _when(source, where, entry.get("when", {}), earlier)
    if "choices" in entry:
        choices = entry["choices"]
        extra = set(entry) - {"choices", "when"}
        if extra:
            raise UserError(source, f"{where}.{sorted(extra)[0]}", "a range key beside choices",
                            "either choices or low/high")
        if not isinstance(choices, list) or not choices or len(set(map(repr, choices))) != len(
                choices):
            raise UserError(source, f"{where}.choices", repr(choices),
                            "a non-empty list of distinct values")
        for value in choices:
            _check_value(source, f"{where}.choices", key, spec, value)
        return Param(key, "choice", choices=tuple(choices), when=when)
    if "low" not in entry or "high" not in entry:
        raise UserError(source, where, "no " + ("low" if "low" not in entry else "high"),
                        "{ low = .., high = .. } or { choices = [..] }")
    if spec.kind not in ("float", "int"):
        raise UserError(source, where, f"a range for a {spec.kind} key",
                        "choices = [..] for a key that is not a number")
    low, high = entry["low"], entry["high"]
    for name, value in (("low", low), ("high", high)):
        if not _number(value) or (spec.kind == "int" and not isinstance(value, int)):
            raise UserError(source, f"{where}.{name}", repr(value),
                            "an integer" if spec.kind == "int" else "a number")
        _check_value(source, f"{where}.{name}", key, spec, value)
    if not low < high:
        raise UserError(source, where, f"low {low} >= high {high}", "low < high")
    log = entry.get("log", False)
    if not isinstance(log, bool) or (log and low <= 0):
        raise UserError(source, f"{where}.log", f"{log!r} with low {low}",
                        "true or false; a log scale needs low > 0")
    step = entry.get("step")
    if step is not None and (not _number(step) or step <= 0 or log
                             or (spec.kind == "int" and not isinstance(step, int))):
        raise UserError(source, f"{where}.step", repr(step),
                        "a number > 0 (an integer for an int key), without log")
    return Param(key, spec.kind, float(low), float(high), log, step, when=when)


def _check_value(source: str, where: str, key: str, spec, value: Any) -> None:
    """Refuse a value the key's bounds or choices do not allow."""
    if spec.kind in ("float", "int"):
        if not _number(value):
            raise UserError(source, where, repr(value), f"a number (the kind of {key})")
        if spec.low is not None and value < spec.low or spec.high is not None and \
                value > spec.high:
            lo = "-inf" if spec.low is None else f"{spec.low:g}"
            hi = "inf" if spec.high is None else f"{spec.high:g}"
            raise UserError(source, where, f"{value!r}, outside {key}'s bounds",
                            f"a value in [{lo}, {hi}]{' ' + spec.unit if spec.unit else ''}")
    elif spec.kind == "bool":
        if not isinstance(value, bool):
            raise UserError(source, where, repr(value), f"true or false ({key} is a bool)")
    elif spec.kind == "str":
        if not isinstance(value, str) or (spec.choices and value not in spec.choices):
            allowed = ", ".join(map(repr, spec.choices or ())) or "a string"
            raise UserError(source, where, repr(value), f"one of {allowed}")


def _when(source: str, where: str, when: Any, earlier: list[Param]
          ) -> tuple[tuple[str, tuple[Any, ...]], ...]:
    if not isinstance(when, dict):
        raise UserError(source, f"{where}.when", repr(when), "a table of space key = value(s)")
    out = []
    by_key = {p.key: p for p in earlier}
    for other, allowed in when.items():
        if other not in by_key or by_key[other].kind != "choice":
            raise UserError(source, f"{where}.when", f"{other!r}",
                            "an earlier [tune.space] key with choices")
        allowed = tuple(allowed if isinstance(allowed, list) else [allowed])
        bad = [a for a in allowed if a not in by_key[other].choices]
        if bad:
            raise UserError(source, f"{where}.when.{other!r}", repr(bad[0]),
                            "one of " + ", ".join(map(repr, by_key[other].choices)))
        out.append((other, allowed))
    return tuple(out)


def suggest_all(space: tuple[Param, ...], trial, before=None) -> dict[str, Any]:
    """The values of one candidate: each active key's suggestion, in space order;
    ``before(i)`` is called before key ``i`` is suggested (to seed its sampler)."""
    values: dict[str, Any] = {}
    for index, param in enumerate(space):
        if param.active(values):
            if before is not None:
                before(index)
            values[param.key] = param.suggest(trial)
    return values
