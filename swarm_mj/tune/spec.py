"""Study files: a base experiment (or sweep), a search space, objectives, seeds, a budget.

    [tune]
    name = "open_bodies"              # optional; defaults to the file name
    description = "..."               # the study's question (the report's first line)
    base = "../fig5_creature.toml"    # an experiment file, or a sweep file (its points are
                                      # the scenarios every candidate runs)
    seeds = "0-9"                     # seeds that evaluate a candidate
    validate_seeds = "100-139"        # held-out seeds for the best candidates
    candidates = 40                   # budget
    batch = 4                         # candidates asked, run in parallel, told in order
    validate_top = 3                  # best candidates run on validate_seeds
    [[tune.validate_at]]              # optional: held-out conditions the search never saw
    label = "150 robots"              # (each: keys set on top of every scenario)
    set = { "world.n_robots" = 302, "genome.params.xN" = 51 }
    sampler = "tpe"                   # or "cmaes", "random"
    sampler_seed = 0
    [tune.set]                        # fixed keys of every trial (as sweep.set)
    "stop.max_time" = 120.0
    [tune.space]                      # see swarm_mj.tune.space
    "motion.k_att" = { low = 0.3, high = 1.2 }
    [tune.objective]                  # see swarm_mj.tune.objective
    maximize = "success_rate"         # or minimize = "..."
    then_minimize = "t_complete_s.median"   # ranks ties of the first (optional)
    across = "worst"                  # scenarios of a sweep base: worst, mean, best
    # several objectives, a Pareto front, instead of maximize/minimize:
    # pareto = [{ maximize = "success_rate" }, { maximize = "shape.body_extension.median" }]
    [tune.quick]                      # --quick: replaces candidates, batch, seeds,
    candidates = 4                    # validate_seeds, validate_top; its set is added
    seeds = "0-1"
    set = { "stop.max_time" = 5.0 }
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from swarm_mj.campaign.spec import Sweep, _check_key, _flatten, load_sweep, parse_seeds
from swarm_mj.config import load_experiment, read_toml
from swarm_mj.errors import UserError, check_known_keys
from swarm_mj.tune.objective import ACROSS, Objective, parse_objective
from swarm_mj.tune.space import Param, flatten_space, parse_space

SAMPLERS = ("tpe", "cmaes", "random")
_TUNE_KEYS = ("name", "description", "base", "seeds", "validate_seeds", "candidates", "batch",
              "validate_top", "sampler", "sampler_seed", "set", "space", "objective", "quick",
              "validate_at")
_OBJ_KEYS = ("maximize", "minimize", "then_maximize", "then_minimize", "across", "pareto")
_QUICK_KEYS = ("candidates", "batch", "seeds", "validate_seeds", "validate_top", "set",
               "validate_at")


@dataclass(frozen=True)
class Study:
    """A validated study file. ``base`` is the base as a sweep (an experiment file: one
    point); each of its points is a scenario every candidate runs on ``seeds``."""

    name: str
    source: str
    description: str
    base: Sweep = field(repr=False)
    seeds: tuple[int, ...]
    validate_seeds: tuple[int, ...]
    candidates: int
    batch: int
    validate_top: int
    sampler: str
    sampler_seed: int
    fixed: dict[str, Any]
    space: tuple[Param, ...]
    objectives: tuple[Objective, ...]  # one, or several (a Pareto front)
    tiebreak: Objective | None = None
    quick: bool = False
    validate_at: tuple[tuple[str, dict[str, Any]], ...] = ()  # (label, keys set)

    def settings(self, point_index: int, values: dict[str, Any]) -> dict[str, Any]:
        """The keys a trial of a candidate (``values``) at a base point sets."""
        point = self.base.points[point_index]
        return {**self.base.settings(point), **self.fixed, **values}

    def config(self, point_index: int, values: dict[str, Any]):
        point = self.base.points[point_index]
        return load_experiment(point.experiment, list(self.base.overrides),
                               values=self.settings(point_index, values),
                               values_source=self.source)

    def manifest(self) -> dict:
        """The study as run: ``DIR/tune.json`` (what ``swarm-mj report DIR`` reads)."""
        return {
            "name": self.name, "source": self.source, "description": self.description,
            "seeds": list(self.seeds), "validate_seeds": list(self.validate_seeds),
            "candidates": self.candidates, "batch": self.batch,
            "validate_top": self.validate_top, "sampler": self.sampler,
            "validate_at": [{"label": lb, "set": v} for lb, v in self.validate_at],
            "sampler_seed": self.sampler_seed, "set": self.fixed, "quick": self.quick,
            "space": [{"key": p.key, "range": p.describe()} for p in self.space],
            "objectives": [{"text": o.text, "direction": o.direction, "across": o.across}
                           for o in self.objectives],
            "tiebreak": None if self.tiebreak is None else {
                "text": self.tiebreak.text, "direction": self.tiebreak.direction},
            "scenarios": [p.describe() if p.values else Path(p.experiment).stem
                          for p in self.base.points],
        }

    def identity(self) -> str:
        """What a resumed study must share with the stored one (the budget may grow)."""
        m = self.manifest()
        keep = {k: m[k] for k in ("seeds", "batch", "sampler", "sampler_seed", "set", "space",
                                  "objectives", "scenarios")}
        keep["base"] = [str(p.experiment) for p in self.base.points]
        blob = json.dumps(keep, sort_keys=True, default=str)
        return hashlib.sha256(blob.encode()).hexdigest()[:16]


def _int(source: str, where: str, value: Any, low: int) -> int:
    if not isinstance(value, int) or isinstance(value, bool) or value < low:
        raise UserError(source, where, repr(value), f"an integer >= {low}")
    return value


def _seed_list(source: str, where: str, value: Any) -> tuple[int, ...]:
    if isinstance(value, str):
        return tuple(parse_seeds(value, source, where))
    if isinstance(value, list) and value and all(
            isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in value):
        return tuple(sorted(set(value)))
    raise UserError(source, where, repr(value), "seeds like \"0-9\" or a list of integers")


def _fixed(source: str, where: str, table: Any) -> dict[str, Any]:
    if not isinstance(table, dict):
        raise UserError(source, where, repr(table), "a table of key = value")
    fixed = _flatten(table)
    for key in fixed:
        _check_key(source, where, key)
    return fixed


def _objectives(source: str, table: Any) -> tuple[tuple[Objective, ...], Objective | None]:
    if not isinstance(table, dict):
        raise UserError(source, "tune.objective", repr(table), "a table (maximize = ...)")
    check_known_keys(source, "tune.objective", table, _OBJ_KEYS)
    across = table.get("across", "worst")
    if across not in ACROSS:
        raise UserError(source, "tune.objective.across", repr(across),
                        "one of " + ", ".join(ACROSS))
    if "pareto" in table:
        if set(table) & {"maximize", "minimize", "then_maximize", "then_minimize"}:
            raise UserError(source, "tune.objective", "pareto beside maximize/minimize",
                            "either pareto = [...] or maximize/minimize")
        items = table["pareto"]
        if not isinstance(items, list) or len(items) < 2:
            raise UserError(source, "tune.objective.pareto", repr(items),
                            "a list of at least two { maximize = .. } or { minimize = .. }")
        objs = []
        for i, item in enumerate(items):
            where = f"tune.objective.pareto[{i}]"
            if not isinstance(item, dict) or len(item) != 1 or \
                    next(iter(item)) not in ("maximize", "minimize"):
                raise UserError(source, where, repr(item),
                                "{ maximize = METRIC } or { minimize = METRIC }")
            (direction, text), = item.items()
            objs.append(parse_objective(source, where, text, direction, across))
        return tuple(objs), None
    heads = [k for k in ("maximize", "minimize") if k in table]
    if len(heads) != 1:
        raise UserError(source, "tune.objective", "both maximize and minimize" if heads else
                        "no objective", "one of maximize = .. or minimize = .. (or pareto)")
    main = parse_objective(source, f"tune.objective.{heads[0]}", table[heads[0]], heads[0],
                           across)
    tails = [k for k in ("then_maximize", "then_minimize") if k in table]
    if len(tails) > 1:
        raise UserError(source, "tune.objective", "both then_maximize and then_minimize",
                        "at most one tie-break")
    tie = None
    if tails:
        tie = parse_objective(source, f"tune.objective.{tails[0]}", table[tails[0]],
                              tails[0].removeprefix("then_"), across)
    return (main,), tie


def load_study(path: str | Path, quick: bool = False) -> Study:
    """Read and validate a study file (every scenario, and every range's ends, loaded as an
    experiment before anything runs); ``quick`` applies its ``[tune.quick]`` budget."""
    path = Path(path)
    source = str(path)
    data = read_toml(path, "a study TOML file ([tune])")
    if set(data) != {"tune"}:
        extra = sorted(set(data) - {"tune"})
        raise UserError(source, extra[0] if extra else "tune", "an unknown section" if extra
                        else "no [tune] table", "one [tune] table (with tune.space, ...)")
    table = data["tune"]
    check_known_keys(source, "tune", table, _TUNE_KEYS)
    if "base" not in table or not isinstance(table["base"], str):
        raise UserError(source, "tune.base", repr(table.get("base")),
                        "an experiment or sweep file, relative to the study file")
    base_path = (path.parent / table["base"]).resolve()
    if not base_path.is_file():
        raise UserError(source, "tune.base", f"{table['base']!r} (no such file)",
                        "an experiment or sweep file, relative to the study file")
    q = table.get("quick", {}) if quick else {}
    if not isinstance(q, dict):
        raise UserError(source, "tune.quick", repr(q), "a table")
    check_known_keys(source, "tune.quick", q, _QUICK_KEYS)

    def pick(key: str, default: Any) -> Any:
        return q.get(key, table.get(key, default))

    seeds = _seed_list(source, "tune.seeds", pick("seeds", "0-9"))
    validate = _seed_list(source, "tune.validate_seeds", pick("validate_seeds", "100-119"))
    if set(seeds) & set(validate):
        raise UserError(source, "tune.validate_seeds", "seeds also in tune.seeds",
                        "held-out seeds, none of them a tuning seed")
    candidates = _int(source, "tune.candidates", pick("candidates", 20 if not quick else 4), 1)
    batch = _int(source, "tune.batch", pick("batch", 4), 1)
    top = _int(source, "tune.validate_top", pick("validate_top", 3), 0)
    sampler = table.get("sampler", "tpe")
    if sampler not in SAMPLERS:
        from swarm_mj.errors import did_you_mean

        raise UserError(source, "tune.sampler", repr(sampler),
                        "one of " + ", ".join(SAMPLERS) + did_you_mean(str(sampler), SAMPLERS))
    sampler_seed = _int(source, "tune.sampler_seed", table.get("sampler_seed", 0), 0)
    for key in ("name", "description"):
        if not isinstance(table.get(key, ""), str):
            raise UserError(source, f"tune.{key}", repr(table[key]), "a string")
    fixed = _fixed(source, "tune.set", table.get("set", {}))
    fixed.update(_fixed(source, "tune.quick.set", q.get("set", {})))
    space = parse_space(source, flatten_space(table.get("space", {})))
    objectives, tie = _objectives(source, table.get("objective", {}))
    if sampler == "cmaes" and len(objectives) > 1:
        raise UserError(source, "tune.sampler", "'cmaes' with several objectives",
                        "tpe or random for a Pareto front (CMA-ES has one objective)")
    validate_at = _validate_at(source, pick("validate_at", []))
    base = load_sweep(base_path, seeds=list(seeds))
    varied = {k for d in base.dimensions for k in d.keys}
    for p in space:
        if p.key in varied or p.key in fixed:
            raise UserError(source, f"tune.space.{p.key!r}", "a key the base sweep varies or "
                            "tune.set fixes", "a key left free by both")
    study = Study(name=table.get("name", path.stem) + ("_quick" if quick else ""),
                  source=source, description=table.get("description", ""), base=base,
                  seeds=seeds, validate_seeds=validate, candidates=candidates, batch=batch,
                  validate_top=top, sampler=sampler, sampler_seed=sampler_seed, fixed=fixed,
                  space=space, objectives=objectives, tiebreak=tie, quick=quick,
                  validate_at=validate_at)
    for label, keys in validate_at:
        clash = sorted(set(keys) & {p.key for p in space})
        if clash:
            raise UserError(source, f"tune.validate_at ({label}).set", f"the key {clash[0]!r}, "
                            "which the space searches", "keys the space leaves alone")
        for i in range(len(base.points)):
            try:
                study.config(i, keys)
            except UserError as err:
                raise UserError(source, f"tune.validate_at ({label})", err.found,
                                err.expected) from None
    _check_ends(study)
    return study


def _validate_at(source: str, items: Any) -> tuple[tuple[str, dict[str, Any]], ...]:
    if not isinstance(items, list):
        raise UserError(source, "tune.validate_at", repr(items),
                        "a list of { label = .., set = { key = value } }")
    out = []
    for i, item in enumerate(items):
        where = f"tune.validate_at[{i}]"
        if not isinstance(item, dict) or not isinstance(item.get("label"), str):
            raise UserError(source, where, repr(item), "{ label = \"..\", set = {..} }")
        check_known_keys(source, where, item, ("label", "set"))
        out.append((item["label"], _fixed(source, f"{where}.set", item.get("set", {}))))
    return tuple(out)


def _check_ends(study: Study) -> None:
    """Load every scenario with each range's ends (and each choice) set alone, so that a
    value the experiment's checks refuse is named before the first trial."""
    for param in study.space:
        values = [param.low, param.high] if param.kind != "choice" else list(param.choices)
        for value in values:
            if param.kind == "int":
                value = int(value)
            cand = {k: allowed[0] for k, allowed in param.when} | {param.key: value}
            for i in range(len(study.base.points)):
                try:
                    study.config(i, cand)
                except UserError as err:
                    raise UserError(study.source, f"tune.space.{param.key!r} = {value!r}",
                                    f"a value its experiment refuses ({err.found})",
                                    err.expected) from None
