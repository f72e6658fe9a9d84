"""Objectives: numbers computed from a candidate's campaign result rows.

A metric is a rate, or a column with a statistic:

    success_rate            trials that match and were stopped by the stop rule / trials
    match_rate, error_rate, locomotion_success_rate
    COLUMN.STAT             STAT one of median, mean, min, max, q1, q3 over the ok trials,
                            e.g. t_complete_s.median, shape.body_extension.median

A time column (``t_*_s``) of a trial that never reached that time counts as the trial's
``sim_time_s`` (the time it was stopped at), so a candidate that never completes is slow,
not missing. An objective is a metric or a small expression over metrics
(``success_rate - 0.001 * t_complete_s.median``: numbers, metrics, + - * /,
parentheses, abs, min and max). With a sweep as the base, each point (scenario) gives a
value and ``across`` combines them: ``worst`` (default), ``mean`` or ``best``.
"""

from __future__ import annotations

import ast
import math
from collections.abc import Sequence
from dataclasses import dataclass

from swarm_mj.errors import UserError

RATES = ("success_rate", "match_rate", "error_rate", "locomotion_success_rate")
#: Result columns an objective may take a statistic of.
COLUMNS = (
    "t_complete_s", "t_equilibrium_s", "t_local_stop_s", "t_repaired_s", "sim_time_s",
    "n_links", "robots_done", "shape.body_extension", "shape.link_crossings",
    "shape.link_length_over_L_att", "shape.links_beyond_cutoff", "t_travel_start_s",
    "centroid_travel_m", "centroid_speed_mps", "match_fraction_moving", "links_lost",
    "link_length_max_m", "object_goal_distance_m", "t_object_in_goal_s",
)
STATS = ("median", "mean", "min", "max", "q1", "q3")
METRICS = RATES + tuple(f"{c}.{s}" for c in COLUMNS for s in STATS)
ACROSS = ("worst", "mean", "best")
_FUNCS = {"abs": abs, "min": min, "max": max}


def success(row: dict) -> bool:
    """A trial that matched and was stopped by the stop rule (as campaign.stats)."""
    return row["status"] == "ok" and row.get("completed") is True and \
        row.get("phenotype") == "match"


def metric(rows: Sequence[dict], name: str) -> float:
    """The value of metric ``name`` over ``rows`` (NaN where there is nothing to take)."""
    import numpy as np

    if not rows:
        return math.nan
    ok = [r for r in rows if r["status"] == "ok"]
    if name == "success_rate":
        return sum(map(success, rows)) / len(rows)
    if name == "match_rate":
        return sum(r.get("phenotype") == "match" for r in ok) / len(rows)
    if name == "error_rate":
        return 1.0 - len(ok) / len(rows)
    if name == "locomotion_success_rate":
        return sum(r.get("locomotion_success") is True for r in ok) / len(rows)
    column, _, stat = name.rpartition(".")
    vals = []
    for r in ok:
        v = r.get(column)
        if (v is None or (isinstance(v, float) and math.isnan(v))) and column.startswith("t_"):
            v = r.get("sim_time_s")
        if v is not None and not (isinstance(v, float) and math.isnan(v)):
            vals.append(float(v))
    if not vals:
        return math.nan
    fn = {"median": np.median, "mean": np.mean, "min": np.min, "max": np.max,
          "q1": lambda x: np.percentile(x, 25), "q3": lambda x: np.percentile(x, 75)}[stat]
    return float(fn(vals))


def _dotted(node: ast.AST) -> str | None:
    if isinstance(node, ast.Name):
        return node.id
    if isinstance(node, ast.Attribute):
        head = _dotted(node.value)
        return None if head is None else f"{head}.{node.attr}"
    return None


def _check_node(node: ast.AST, names: set[str]) -> bool:
    """Collect the metric names of an expression; False for anything not allowed."""
    if isinstance(node, ast.Expression):
        return _check_node(node.body, names)
    if isinstance(node, ast.BinOp) and isinstance(node.op, (ast.Add, ast.Sub, ast.Mult,
                                                           ast.Div)):
        return _check_node(node.left, names) and _check_node(node.right, names)
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        return _check_node(node.operand, names)
    if isinstance(node, ast.Constant):
        return isinstance(node.value, (int, float)) and not isinstance(node.value, bool)
    if isinstance(node, ast.Call):
        return isinstance(node.func, ast.Name) and node.func.id in _FUNCS and not \
            node.keywords and bool(node.args) and all(_check_node(a, names) for a in node.args)
    dotted = _dotted(node)
    if dotted is None:
        return False
    names.add(dotted)
    return True


def _eval(node: ast.AST, values: dict[str, float]) -> float:
    if isinstance(node, ast.Expression):
        return _eval(node.body, values)
    if isinstance(node, ast.BinOp):
        a, b = _eval(node.left, values), _eval(node.right, values)
        if isinstance(node.op, ast.Add):
            return a + b
        if isinstance(node.op, ast.Sub):
            return a - b
        if isinstance(node.op, ast.Mult):
            return a * b
        return a / b if b != 0 else math.nan
    if isinstance(node, ast.UnaryOp):
        v = _eval(node.operand, values)
        return -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.Constant):
        return float(node.value)
    if isinstance(node, ast.Call):
        return _FUNCS[node.func.id](*(_eval(a, values) for a in node.args))
    return values[_dotted(node)]


@dataclass(frozen=True)
class Objective:
    """One objective: an expression over metrics, a direction, how scenarios combine."""

    text: str
    direction: str  # "maximize" or "minimize"
    across: str = "worst"

    @property
    def tree(self) -> ast.Expression:
        return ast.parse(self.text, mode="eval")

    @property
    def names(self) -> list[str]:
        names: set[str] = set()
        _check_node(self.tree, names)
        return sorted(names)

    def value(self, rows_by_point: Sequence[Sequence[dict]]) -> float:
        """The objective over a candidate's rows, one list per scenario (base point)."""
        per_point = []
        for rows in rows_by_point:
            vals = {n: metric(rows, n) for n in self.names}
            per_point.append(_eval(self.tree, vals))
        if any(math.isnan(v) for v in per_point) or not per_point:
            return math.nan
        if self.across == "mean":
            return sum(per_point) / len(per_point)
        worst = min if self.direction == "maximize" else max
        best = max if self.direction == "maximize" else min
        return (worst if self.across == "worst" else best)(per_point)


def parse_objective(source: str, where: str, text: object, direction: str, across: str
                    ) -> Objective:
    """Validate an objective expression: every name a known metric (:data:`METRICS`)."""
    from swarm_mj.errors import did_you_mean

    if not isinstance(text, str) or not text.strip():
        raise UserError(source, where, repr(text), "a metric like success_rate or "
                        "t_complete_s.median, or an expression over metrics")
    try:
        tree = ast.parse(text, mode="eval")
    except SyntaxError:
        raise UserError(source, where, repr(text), "an expression like "
                        "success_rate - 0.001 * t_complete_s.median") from None
    names: set[str] = set()
    if not _check_node(tree, names):
        raise UserError(source, where, repr(text),
                        "numbers, metrics, + - * /, parentheses, abs, min, max only")
    for name in sorted(names):
        if name not in METRICS:
            raise UserError(source, where, f"the metric {name!r}{did_you_mean(name, METRICS)}",
                            "a rate (" + ", ".join(RATES) + ") or COLUMN.STAT with STAT one "
                            "of " + ", ".join(STATS) + " (docs/tuning.md lists the columns)")
    return Objective(text.strip(), direction, across)
