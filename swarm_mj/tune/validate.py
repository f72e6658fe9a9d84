"""After the search: the best candidates and the base experiment on the held-out seeds.

Writes ``DIR/validation.json`` (per candidate and scenario: successes, Wilson intervals,
the objectives' metrics with order-statistic intervals of the median, on the tuning seeds
and on ``validate_seeds``) and ``DIR/results.parquet`` / ``results.csv`` (every trial row
of the study, with columns ``candidate`` (-1: the base), ``scenario`` and ``phase``).
"""

from __future__ import annotations

import math
from pathlib import Path

from swarm_mj.campaign.stats import wilson_interval
from swarm_mj.campaign.store import write_json_atomic, write_tables
from swarm_mj.tune.evaluate import evaluate
from swarm_mj.tune.objective import metric, success

BASE = -1  # the candidate number of the base experiment (no key changed)


def median_interval(values) -> tuple[float, float, float] | None:
    """(median, low, high): the median and a distribution-free ~95 % interval from order
    statistics (binomial(n, 1/2) quantiles); None without values."""
    import numpy as np
    from scipy.stats import binom

    x = sorted(float(v) for v in values if v is not None and not math.isnan(float(v)))
    if not x:
        return None
    n = len(x)
    j = int(binom.ppf(0.025, n, 0.5))
    lo, hi = x[max(j - 1, 0)], x[min(n - j, n - 1)]
    return float(np.median(x)), lo, hi


def ranked(ost, study) -> list:
    """Complete candidates, best first: by the objective then the tie-break (one
    objective), or the Pareto front ordered by its first objective (several)."""
    import optuna

    done = [t for t in ost.get_trials(deepcopy=False)
            if t.state == optuna.trial.TrialState.COMPLETE]
    if len(study.objectives) > 1:
        front = ost.best_trials
        sign = -1 if study.objectives[0].direction == "maximize" else 1
        return sorted(front, key=lambda t: (sign * t.values[0], t.number))
    sign = -1 if study.objectives[0].direction == "maximize" else 1
    tsign = -1 if study.tiebreak is not None and study.tiebreak.direction == "maximize" else 1

    def key(t):
        tie = t.user_attrs.get("tiebreak")
        return (sign * t.value, math.inf if tie is None else tsign * tie, t.number)

    return sorted(done, key=key)


def summarise(study, rows_by_point) -> dict:
    """Per scenario: successes, trials, rate and its interval, each objective metric's
    median interval; and the objectives' values over the scenarios."""
    names = sorted({n for o in (*study.objectives, *([study.tiebreak] if study.tiebreak
                                                     else [])) for n in o.names})
    scen = []
    for rows in rows_by_point:
        k, n = sum(map(success, rows)), len(rows)
        lo, hi = wilson_interval(k, n)
        entry = {"successes": k, "trials": n, "rate": k / n if n else math.nan,
                 "rate_ci": [lo, hi], "metrics": {}}
        for name in names:
            if name.endswith(".median"):
                col = name.rpartition(".")[0]
                vals = [metric([r], f"{col}.median") for r in rows if r["status"] == "ok"]
                entry["metrics"][name] = median_interval(vals)
            else:
                entry["metrics"][name] = metric(rows, name)
        scen.append(entry)
    return {"scenarios": scen,
            "objectives": [o.value(rows_by_point) for o in study.objectives],
            "tiebreak": None if study.tiebreak is None else study.tiebreak.value(rows_by_point)}


def validate(study, ost, out: Path, executor) -> dict:
    """Run the base and the best ``validate_top`` candidates on the held-out seeds (the
    tuning trials are reused), write validation.json and the results table."""
    import optuna

    finished = [t for t in ost.get_trials(deepcopy=False) if t.state.is_finished()
                and t.state != optuna.trial.TrialState.PRUNED]
    cands = [(BASE, {})] + [(t.number, dict(t.params)) for t in finished]
    tuned = evaluate(study, cands, study.seeds, out, executor, phase="tune")
    top = ranked(ost, study)[: study.validate_top]
    chosen = [(BASE, {})] + [(t.number, dict(t.params)) for t in top]
    held = evaluate(study, chosen, study.validate_seeds, out, executor, phase="validate") \
        if study.validate_seeds and study.validate_top >= 0 else None
    result = {"ran": tuned.ran + (held.ran if held else 0),
              "reused": tuned.reused + (held.reused if held else 0), "candidates": []}
    extra = []  # held-out conditions: the same candidates with the condition's keys set
    for label, keys in study.validate_at:
        ev = evaluate(study, [(n, {**v, **keys}) for n, v in chosen], study.validate_seeds,
                      out, executor, phase=f"validate {label}")
        result["ran"] += ev.ran
        result["reused"] += ev.reused
        extra.append((label, ev))
    for number, values in chosen:
        result["candidates"].append({
            "candidate": number, "values": values,
            "tune": summarise(study, tuned.rows[number]),
            "validate": summarise(study, held.rows[number]) if held else None,
            "validate_at": {label: summarise(study, ev.rows[number]) for label, ev in extra}})
    write_json_atomic(out / "validation.json", result)
    evs = [tuned, held, *(ev for _, ev in extra)]
    rows = [r for ev in evs if ev for c in ev.rows.values() for p in c for r in p]
    write_tables(rows, out, ["candidate", "scenario", "phase"])
    return result
