"""A study's tables and report, from its folder alone (``swarm-mj report DIR`` rebuilds it):

    DIR/candidates.csv   one row per candidate: number, state, values, objective(s),
                         tie-break, successes per scenario, trials run
    DIR/report.md        the answer, the cost, the best candidates with intervals on the
                         tuning and held-out seeds, history, importances, Pareto front
    DIR/history.png, DIR/importances.png, DIR/pareto.png
"""

from __future__ import annotations

import json
import math
from pathlib import Path


def _fmt(v) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def _interval_text(entry: dict, name: str) -> str:
    got = entry["metrics"].get(name)
    if isinstance(got, list) and got:
        return f"{got[0]:.3g} [{got[1]:.3g}-{got[2]:.3g}]"
    return _fmt(got)


def _scen_text(summary: dict | None, names: list[str]) -> str:
    if summary is None:
        return "-"
    parts = []
    for s in summary["scenarios"]:
        lo, hi = s["rate_ci"]
        bits = [f"{s['successes']}/{s['trials']} [{lo:.2f}-{hi:.2f}]"]
        bits += [f"{n} {_interval_text(s, n)}" for n in names if n != "success_rate"]
        parts.append(", ".join(bits))
    return "; ".join(parts)


def _plots(ost, manifest: dict, out: Path) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import optuna

    done = [t for t in ost.get_trials(deepcopy=False)
            if t.state == optuna.trial.TrialState.COMPLETE]
    lines: list[str] = []
    if not done:
        return lines
    objs = manifest["objectives"]
    fig, ax = plt.subplots(figsize=(6, 3.2))
    xs = [t.number for t in done]
    ys = [t.values[0] for t in done]
    ax.plot(xs, ys, "o", ms=4, label="candidate")
    best, run = [], None
    for y in ys:
        run = y if run is None else (max(run, y) if objs[0]["direction"] == "maximize"
                                     else min(run, y))
        best.append(run)
    ax.step(xs, best, where="post", label="best so far")
    ax.set_xlabel("candidate")
    ax.set_ylabel(objs[0]["text"])
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "history.png", dpi=110)
    plt.close(fig)
    lines += ["## History", "", "![history](history.png)", ""]
    if len({t.values[0] for t in done}) < 2:
        lines += ["## Importances", "", "Not computed: the first objective took one value "
                  "over every candidate.", ""]
        imp = None
    else:
        imp = _importances(ost, objs)
    if imp:
        lines += ["## Importances (PED-ANOVA, first objective)", "", "| key | importance |",
                  "|---|---|"] + [f"| {k} | {v:.3f} |" for k, v in imp.items()] + [""]
        fig, ax = plt.subplots(figsize=(6, 0.4 * len(imp) + 1))
        ax.barh(list(imp)[::-1], list(imp.values())[::-1])
        ax.set_xlabel("importance")
        fig.tight_layout()
        fig.savefig(out / "importances.png", dpi=110)
        plt.close(fig)
        lines += ["![importances](importances.png)", ""]
    if len(objs) >= 2:
        front = {t.number for t in ost.best_trials}
        fig, ax = plt.subplots(figsize=(5, 4))
        ax.plot([t.values[0] for t in done], [t.values[1] for t in done], "o", ms=4,
                color="0.6", label="candidate")
        pts = sorted((t.values[0], t.values[1]) for t in done if t.number in front)
        ax.plot(*zip(*pts, strict=True), "o-", color="C3", label="Pareto front")
        ax.set_xlabel(objs[0]["text"])
        ax.set_ylabel(objs[1]["text"])
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(out / "pareto.png", dpi=110)
        plt.close(fig)
        lines += ["## Pareto front", "", f"{len(front)} candidates on the front: "
                  + ", ".join(f"#{n}" for n in sorted(front)), "", "![pareto](pareto.png)", ""]
    return lines


def _importances(ost, objs):
    """PED-ANOVA importances of the first objective, or None (too few candidates)."""
    import warnings

    import optuna

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            # PED-ANOVA (no scikit-learn, which fANOVA needs): importances for reaching
            # low target values, so a maximised objective is negated
            sign = -1.0 if objs[0]["direction"] == "maximize" else 1.0
            return optuna.importance.get_param_importances(
                ost, evaluator=optuna.importance.PedAnovaImportanceEvaluator(),
                target=lambda t: sign * t.values[0])
    except Exception:  # noqa: BLE001 - too few candidates, or no spread
        return None


def build_report(out: Path) -> Path:
    """Rebuild ``DIR/candidates.csv`` and ``DIR/report.md`` (and its plots) from the folder."""
    import optuna

    from swarm_mj.tune.candidates import write_candidates
    from swarm_mj.tune.loop import STUDY_NAME, storage_url

    out = Path(out)
    manifest = json.loads((out / "tune.json").read_text(encoding="utf-8"))
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    ost = optuna.load_study(study_name=STUDY_NAME, storage=storage_url(out))
    write_candidates(ost, manifest, out)
    vpath = out / "validation.json"
    val = json.loads(vpath.read_text(encoding="utf-8")) if vpath.exists() else None
    trials = ost.get_trials(deepcopy=False)
    names = sorted({n for o in manifest["objectives"] for n in _names(o["text"])}
                   | (set(_names(manifest["tiebreak"]["text"])) if manifest["tiebreak"] else
                      set()))
    objs = " and ".join(f"{o['direction']} {o['text']}" for o in manifest["objectives"])
    lines = [f"# Study {manifest['name']}", "", manifest["description"] or "", "",
             f"Objective: {objs}" + (f", then {manifest['tiebreak']['direction']} "
                                     f"{manifest['tiebreak']['text']}" if manifest["tiebreak"]
                                     else "") + f" (scenarios combined: "
             f"{manifest['objectives'][0]['across']}). Scenarios: "
             + "; ".join(manifest["scenarios"]) + ".", ""]
    wall = ost.user_attrs.get("wall_s", 0.0)
    lines += [f"Cost: {len(trials)} candidates x {len(manifest['seeds'])} tuning seeds, "
              f"{ost.user_attrs.get('trials_run', 0)} trials run by the search in "
              f"{wall:.0f} s wall ({manifest['sampler']} sampler, seed "
              f"{manifest['sampler_seed']}, batches of {manifest['batch']})"
              + (f"; validation of the base and the best "
                 f"{len(val['candidates']) - 1}: "
                 f"{ost.user_attrs.get('validation_trials_run', 0)} trials in "
                 f"{ost.user_attrs.get('validation_wall_s', 0.0):.0f} s" if val else "")
              + ".", ""]
    if val:
        lines += ["## Answer", "", _answer(manifest, val), "",
                  f"## Best candidates, on tuning seeds {_seeds(manifest['seeds'])} and "
                  f"held-out seeds {_seeds(manifest['validate_seeds'])}", "",
                  "Success: k/n [95 % Wilson]; medians [~95 % order-statistic interval].", "",
                  "| candidate | values | tuning | held-out |"
                  + "".join(f" held-out, {a['label']} |" for a in manifest.get("validate_at", []))
                  , "|---|---|---|---|" + "---|" * len(manifest.get("validate_at", []))]
        for c in val["candidates"]:
            name = "base" if c["candidate"] < 0 else f"#{c['candidate']}"
            values = ", ".join(f"{k}={_fmt(v)}" for k, v in c["values"].items()) or \
                "(the base experiment)"
            at = c.get("validate_at", {})
            lines.append(f"| {name} | {values} | {_scen_text(c['tune'], names)} | "
                         f"{_scen_text(c['validate'], names)} |"
                         + "".join(f" {_scen_text(at.get(a['label']), names)} |"
                                   for a in manifest.get("validate_at", [])))
        lines.append("")
    lines += _plots(ost, manifest, out)
    lines += ["## Space", "", "| key | searched |", "|---|---|"] + [
        f"| {p['key']} | {p['range']} |" for p in manifest["space"]] + [""]
    lines += ["Every candidate: candidates.csv; every trial: results.csv (columns candidate, "
              "scenario, phase); the study: study.db (Optuna, SQLite).", ""]
    path = out / "report.md"
    path.write_text("\n".join(lines), encoding="utf-8")
    return path


def _names(text: str) -> list[str]:
    from swarm_mj.tune.objective import Objective

    return Objective(text, "maximize").names


def _seeds(seeds: list[int]) -> str:
    if len(seeds) == 1:
        return str(seeds[0])
    return f"{seeds[0]}-{seeds[-1]}" if seeds == list(range(seeds[0], seeds[-1] + 1)) else \
        ",".join(map(str, seeds))


def _answer(manifest: dict, val: dict) -> str:
    """One line: the best candidate against the base, held-out first."""
    cands = val["candidates"]
    base = cands[0]
    best = cands[1] if len(cands) > 1 else None
    o = manifest["objectives"][0]

    def obj(c, part):
        s = c.get(part)
        return _fmt(s["objectives"][0]) if s else "-"

    def rates(c, part):
        s = c.get(part)
        return "-" if not s else ", ".join(f"{e['successes']}/{e['trials']}"
                                           for e in s["scenarios"])

    if best is None:
        return f"No candidate finished; the base gives {o['text']} {obj(base, 'validate')}."
    values = ", ".join(f"{k}={_fmt(v)}" for k, v in best["values"].items())
    return (f"Best candidate #{best['candidate']} ({values}): {o['text']} {obj(best, 'tune')} "
            f"on the tuning seeds and {obj(best, 'validate')} on the held-out seeds "
            f"(successes {rates(best, 'validate')}), against {obj(base, 'validate')} for the "
            f"base experiment (successes {rates(base, 'validate')}).")
