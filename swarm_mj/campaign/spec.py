"""Sweep files: a base experiment, seeds, and the grid of values its trials vary over.

A sweep file is TOML:

    [sweep]
    name = "loss"                       # optional; defaults to the file name
    description = "..."                 # optional
    base = "../fig5_creature.toml"      # an experiment file, relative to this file, or a
                                        # list of them (the experiment is then a grid key)
    seeds = "0-19"                      # or a list of integers; the same at every point
    zip_labels = ["small", "large"]     # optional: names of the zip's values
    [sweep.grid]                        # dotted experiment keys -> lists of values: product
    "medium.loss" = [0.0, 0.1, 0.2]
    [sweep.zip]                         # lists of one length, varied together
    "world.n_robots" = [12, 20]
    "world.arena_size" = [[1.3, 1.4], [1.7, 1.8]]
    [sweep.set]                         # optional: fixed values for every trial
    "stop.max_time" = 300.0

The grid is the product of the base list, each ``grid`` list and the ``zip`` group (one
dimension). An experiment file given to ``swarm-mj sweep`` is a one-point sweep of itself.
Every point is validated like an experiment file before anything runs.
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from swarm_mj.config import (
    MOVED,
    REMOVED,
    SCHEMA,
    ExperimentConfig,
    _parse_override,
    load_experiment,
    read_toml,
)
from swarm_mj.errors import UserError, did_you_mean

#: The grid column that names the base experiment when ``base`` is a list.
EXPERIMENT_KEY = "experiment"

_SWEEP_KEYS = ("name", "description", "base", "seeds", "grid", "zip", "zip_labels", "set")


def parse_seeds(text: str, source: str = "--seeds", where: str = "") -> list[int]:
    """``"0-19"``, ``"3"`` or ``"0,4,7-9"`` -> sorted unique seeds."""
    seeds: set[int] = set()
    try:
        for part in text.split(","):
            lo, _, hi = part.strip().partition("-")
            a, b = int(lo), int(hi) if hi else int(lo)
            if a < 0 or b < a:
                raise ValueError
            seeds.update(range(a, b + 1))
    except ValueError:
        raise UserError(source, where, repr(text), "seeds like 0-19 or 0,4,7-9") from None
    return sorted(seeds)


@dataclass(frozen=True)
class Dimension:
    """One axis of the grid: a single key, or the keys of the zip group varied together.

    ``values[i]`` is a tuple with one value per key of ``keys``."""

    keys: tuple[str, ...]
    values: tuple[tuple[Any, ...], ...]
    labels: tuple[str, ...] | None = None  # names of the values (sweep.zip_labels)

    @property
    def label(self) -> str:
        return " + ".join(self.keys)


@dataclass(frozen=True)
class Point:
    """One grid point: its index, its values (dotted key -> value) and its experiment."""

    index: int
    values: dict[str, Any]
    experiment: Path  # the base experiment file of this point
    label: str | None = None  # the zip's label of this point (sweep.zip_labels)

    def describe(self) -> str:
        return ", ".join(f"{k}={format_value(v)}" for k, v in self.values.items()) or "base"


@dataclass(frozen=True)
class Sweep:
    """A validated sweep: its points, seeds and the ``--set`` overrides of every trial.

    ``configs[i]`` is the validated experiment config of ``points[i]``."""

    name: str
    source: str
    seeds: tuple[int, ...]
    dimensions: tuple[Dimension, ...]
    points: tuple[Point, ...]
    overrides: tuple[str, ...]
    configs: tuple[ExperimentConfig, ...] = field(repr=False)
    description: str = ""
    fixed: dict[str, Any] = field(default_factory=dict)  # sweep.set: on every trial

    def settings(self, point: Point) -> dict[str, Any]:
        """The experiment keys a trial of ``point`` sets: sweep.set, then the point's values."""
        return _settings(self.fixed, point)

    @property
    def keys(self) -> list[str]:
        """Every grid column, in dimension order (``zip_label`` before the zip's keys)."""
        return [c for d in self.dimensions
                for c in (["zip_label"] if d.labels else []) + list(d.keys)]

    def manifest(self) -> dict:
        """What the report needs to rebuild itself: written as ``DIR/sweep.json``."""
        return {
            "name": self.name, "source": self.source, "description": self.description,
            "seeds": list(self.seeds), "overrides": list(self.overrides), "set": self.fixed,
            "dimensions": [{"keys": list(d.keys), "values": [list(v) for v in d.values],
                            "labels": None if d.labels is None else list(d.labels)}
                           for d in self.dimensions],
            "points": [{"index": p.index, "values": p.values, "experiment": str(p.experiment),
                        "label": p.label} for p in self.points],
        }


def _settings(fixed: dict[str, Any], point: Point) -> dict[str, Any]:
    """sweep.set, then the point's values (the experiment file itself is not a key)."""
    return {**fixed, **{k: v for k, v in point.values.items() if k != EXPERIMENT_KEY}}


def format_value(value: Any) -> str:
    """A grid value as a column cell / label: scalars as they are, lists as JSON."""
    if isinstance(value, (list, tuple, dict)):
        return json.dumps(value)
    return str(value)


def _known_key(dotted: str) -> bool:
    parts = dotted.split(".")
    if len(parts) == 3 and parts[:2] == ["genome", "params"]:
        return bool(parts[2])
    if len(parts) == 2 and parts[0] == "controller":
        return bool(parts[1])  # a plugin's own keys, checked against its Params on loading
    return len(parts) == 2 and parts[1] in SCHEMA.get(parts[0], {})


def _check_key(source: str, where: str, key: Any) -> str:
    if isinstance(key, str) and key in REMOVED:
        raise UserError(source, where, f"the key {key!r}, which was removed ({REMOVED[key]})",
                        "none of it")
    if isinstance(key, str) and key in MOVED:
        raise UserError(source, where, f"the key {key!r}, which moved",
                        f"{MOVED[key]} (swarm-mj migrate FILE.toml rewrites the file)")
    if not isinstance(key, str) or not _known_key(key):
        hint = did_you_mean(key, [f"{s}.{k}" for s, keys in SCHEMA.items() for k in keys])
        raise UserError(source, where, f"the key {key!r}",
                        f"a dotted experiment key like medium.loss or genome.params.xN{hint}")
    return key


def _flatten(table: dict, prefix: str = "") -> dict[str, Any]:
    """Dotted keys from a table: ``{"medium": {"loss": [..]}}`` (TOML's unquoted
    ``medium.loss = [..]``) and ``{"medium.loss": [..]}`` give the same result."""
    out: dict[str, Any] = {}
    for key, value in table.items():
        dotted = f"{prefix}{key}"
        if isinstance(value, dict) and not _known_key(dotted):
            out.update(_flatten(value, dotted + "."))
        else:
            out[dotted] = value
    return out


def _check_list(source: str, where: str, values: Any) -> list:
    if not isinstance(values, list) or not values:
        raise UserError(source, where, f"{values!r}", "a non-empty list of values")
    return values


def load_sweep(path: str | Path, overrides: Sequence[str] = (), seeds: Sequence[int] | None = None
               ) -> Sweep:
    """Read and validate a sweep file, or an experiment file as a one-point sweep.

    Args:
        path: the sweep (or experiment) TOML file.
        overrides: ``key=value`` strings applied to every trial (``--set``); a key that the
            grid also varies is refused.
        seeds: replaces the file's seeds (``--seeds``); required for an experiment file.
    """
    path = Path(path)
    source = str(path)
    data = read_toml(path, "a sweep or experiment TOML file")
    if "sweep" not in data:  # an experiment file: a one-point sweep
        cfg = load_experiment(path, list(overrides))
        point = Point(0, {}, path)
        return Sweep(name=cfg.name, source=source, seeds=tuple(seeds or range(20)),
                     dimensions=(), points=(point,), overrides=tuple(overrides),
                     configs=(cfg,), description=cfg.experiment.description)
    extra = set(data) - {"sweep"}
    if extra:
        raise UserError(source, sorted(extra)[0], "an unknown section",
                        "only [sweep] (with sweep.grid, sweep.zip, sweep.set) in a sweep file")
    table = data["sweep"]
    for key in table:
        if key not in _SWEEP_KEYS:
            hint = did_you_mean(key, _SWEEP_KEYS)
            raise UserError(source, f"sweep.{key}", "an unknown key",
                            "one of " + ", ".join(_SWEEP_KEYS) + hint)
    name = table.get("name", path.stem)
    description = table.get("description", "")
    for key, value in (("sweep.name", name), ("sweep.description", description)):
        if not isinstance(value, str):
            raise UserError(source, key, f"{value!r}", "a string")
    bases = _bases(source, path, table)
    file_seeds = _seeds(source, table)
    fixed = _fixed(source, table)
    dimensions = []
    if len(bases) > 1:
        dimensions.append(Dimension((EXPERIMENT_KEY,), tuple((b.stem,) for b in bases)))
    grid = table.get("grid", {})
    if not isinstance(grid, dict):
        raise UserError(source, "sweep.grid", f"{grid!r}", "a table of key = [values]")
    grid = _flatten(grid)
    for key, values in grid.items():
        _check_key(source, "sweep.grid", key)
        values = _check_list(source, f"sweep.grid.{key!r}", values)
        dimensions.append(Dimension((key,), tuple((v,) for v in values)))
    zipped = table.get("zip", {})
    if not isinstance(zipped, dict):
        raise UserError(source, "sweep.zip", f"{zipped!r}", "a table of key = [values]")
    zipped = _flatten(zipped)
    if zipped:
        lists = {}
        for key, values in zipped.items():
            _check_key(source, "sweep.zip", key)
            if key in grid:
                raise UserError(source, f"sweep.zip.{key!r}", "a key also in sweep.grid",
                                "each key in one of sweep.grid and sweep.zip")
            lists[key] = _check_list(source, f"sweep.zip.{key!r}", values)
        lengths = {k: len(v) for k, v in lists.items()}
        if len(set(lengths.values())) > 1:
            raise UserError(source, "sweep.zip", "lists of lengths " + ", ".join(
                f"{k}: {n}" for k, n in lengths.items()), "lists of one length")
        length = next(iter(lengths.values()))
        labels = table.get("zip_labels")
        if labels is not None and (not isinstance(labels, list) or len(labels) != length or not all(
                isinstance(s, str) and s for s in labels) or len(set(labels)) != length):
            raise UserError(source, "sweep.zip_labels", f"{labels!r}",
                            f"a list of {length} distinct names, one per value of sweep.zip")
        dimensions.append(Dimension(tuple(lists), tuple(zip(*lists.values(), strict=True)),
                                    None if labels is None else tuple(labels)))
    elif "zip_labels" in table:
        raise UserError(source, "sweep.zip_labels", "labels without a sweep.zip",
                        "sweep.zip_labels only beside a sweep.zip table")
    varied = {k for d in dimensions for k in d.keys}
    for key in fixed:
        if key in varied:
            raise UserError(source, f"sweep.set.{key!r}", "a key the grid varies",
                            "a key that sweep.grid and sweep.zip leave alone")
    for text in overrides:
        key = ".".join(_parse_override(text)[0])
        if key in varied:
            raise UserError("--set", "", repr(text), f"a key that {source} does not vary")
    points, configs = [], []
    for index, combo in enumerate(itertools.product(*(d.values for d in dimensions))):
        values: dict[str, Any] = {}
        for dim, vals in zip(dimensions, combo, strict=True):
            values.update(zip(dim.keys, vals, strict=True))
        base = bases[[b.stem for b in bases].index(values[EXPERIMENT_KEY])] if len(
            bases) > 1 else bases[0]
        label = next((d.labels[d.values.index(v)] for d, v in zip(dimensions, combo, strict=True)
                      if d.labels), None)
        point = Point(index, values, base, label)
        settings = _settings(fixed, point)
        try:
            configs.append(load_experiment(base, list(overrides), values=settings,
                                           values_source=source))
        except UserError as err:  # a value this file set: name this file and the point
            key = err.where.split("[")[0]
            if not any(key == k or key.startswith(k + ".") for k in settings):
                raise
            raise UserError(source, f"point {index} ({point.describe()}): {err.where}",
                            err.found, err.expected) from None
        points.append(point)
    return Sweep(name=name, source=source, seeds=tuple(seeds or file_seeds),
                 dimensions=tuple(dimensions), points=tuple(points), overrides=tuple(overrides),
                 configs=tuple(configs), description=description, fixed=fixed)


def _bases(source: str, path: Path, table: dict) -> list[Path]:
    base = table.get("base")
    if base is None:
        raise UserError(source, "sweep.base", "nothing", "an experiment file (or a list of them)")
    names = base if isinstance(base, list) else [base]
    if not names or not all(isinstance(b, str) and b for b in names):
        raise UserError(source, "sweep.base", f"{base!r}",
                        "an experiment file path, or a non-empty list of them")
    bases = [(path.parent / b).resolve() for b in names]
    for name, b in zip(names, bases, strict=True):
        if not b.is_file():
            raise UserError(source, "sweep.base", f"{name!r} (no such file)",
                            "an experiment file, relative to the sweep file")
    stems = [b.stem for b in bases]
    if len(set(stems)) != len(stems):
        raise UserError(source, "sweep.base", f"{names!r}", "experiment files of distinct names")
    return bases


def _seeds(source: str, table: dict) -> list[int]:
    seeds = table.get("seeds", "0-19")
    if isinstance(seeds, str):
        return parse_seeds(seeds, source, "sweep.seeds")
    if (isinstance(seeds, list) and seeds and all(
            isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in seeds)):
        return sorted(set(seeds))
    raise UserError(source, "sweep.seeds", f"{seeds!r}",
                    "seeds like \"0-19\" or a list of non-negative integers")


def _fixed(source: str, table: dict) -> dict[str, Any]:
    fixed = table.get("set", {})
    if not isinstance(fixed, dict):
        raise UserError(source, "sweep.set", f"{fixed!r}", "a table of key = value")
    fixed = _flatten(fixed)
    for key in fixed:
        _check_key(source, "sweep.set", key)
    return dict(fixed)
