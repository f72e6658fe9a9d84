"""One-at-a-time sensitivity over a study's space (``swarm-mj tune --sensitivity``).

The centre is the base experiment's value of each key (the range's middle where the base
value lies outside the range, or the first choice); each key in turn takes 3 levels of its
range (every choice), the others held at the centre. The effect of a key is the spread
(max - min) of the first objective over its levels. Writes ``DIR/sensitivity.csv`` and
``DIR/sensitivity.md`` (with ``sensitivity.png``); trials share ``DIR/trials/`` with the
study's.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any


def centre(study) -> dict[str, Any]:
    """The base value of every unconditional space key, brought into its range."""
    cfg = study.config(0, {})
    values: dict[str, Any] = {}
    for p in study.space:
        if p.when:
            continue
        section, _, name = p.key.partition(".")
        base = cfg.raw.get(section, {}).get(name) if section != "genome" else \
            cfg.raw["genome"]["params"].get(p.key.split(".")[2])
        if p.kind == "choice":
            values[p.key] = base if base in p.choices else p.choices[0]
        elif base is None or not (p.low <= base <= p.high):
            mid = math.sqrt(p.low * p.high) if p.log else (p.low + p.high) / 2
            values[p.key] = int(round(mid)) if p.kind == "int" else mid
        else:
            values[p.key] = base
    return values


def run_sensitivity(study, out: Path, executor, quiet: bool = False) -> Path:
    """Evaluate the centre and each key's levels; write the table and the page."""
    from swarm_mj.tune.evaluate import evaluate

    mid = centre(study)
    cands: list[tuple[int, dict]] = [(0, dict(mid))]
    which: list[tuple[str, Any]] = [("centre", None)]
    for p in study.space:
        if p.when:
            continue
        for level in p.levels():
            if level != mid[p.key]:
                cands.append((len(cands), {**mid, p.key: level}))
                which.append((p.key, level))
    got = evaluate(study, cands, study.seeds, out, executor, phase="sensitivity")
    obj = study.objectives[0]
    value = {n: obj.value(got.rows[n]) for n, _ in cands}
    rows = []
    with open(out / "sensitivity.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["key", "level", obj.text])
        for (n, _), (key, level) in zip(cands, which, strict=True):
            w.writerow([key, level, value[n]])
            rows.append((key, level, value[n]))
    effects = {}
    for p in study.space:
        vals = [v for k, _, v in rows if k in (p.key, "centre") and not math.isnan(v)]
        if p.key in mid and vals:
            effects[p.key] = max(vals) - min(vals)
    ordered = sorted(effects.items(), key=lambda kv: -kv[1])
    lines = [f"# Sensitivity: {study.name}", "", f"One key at a time, the others at the "
             f"centre; {obj.text} over seeds {study.seeds[0]}-{study.seeds[-1]} "
             f"({len(cands)} candidates, {got.ran} trials run, {got.reused} reused).", "",
             "Centre: " + ", ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"
                                    for k, v in mid.items()) + f" -> {value[0]:.4g}", "",
             f"| key | levels (* the centre) -> {obj.text} | spread |", "|---|---|---|"]
    for key, spread in ordered:
        got = [(lv, v) for k, lv, v in rows if k == key] + [(mid[key], value[0])]
        if all(isinstance(lv, (int, float)) and not isinstance(lv, bool) for lv, _ in got):
            got.sort()
        levels = ", ".join((f"{lv:g}" if isinstance(lv, float) else f"{lv}")
                           + ("*" if lv == mid[key] else "") + f": {v:.3g}" for lv, v in got)
        lines.append(f"| {key} | {levels} | {spread:.3g} |")
    _plot(ordered, obj.text, out)
    lines += ["", "![sensitivity](sensitivity.png)", ""]
    path = out / "sensitivity.md"
    path.write_text("\n".join(lines), encoding="utf-8")
    return path


def _plot(ordered, label: str, out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 0.4 * max(1, len(ordered)) + 1))
    ax.barh([k for k, _ in ordered][::-1], [v for _, v in ordered][::-1])
    ax.set_xlabel(f"spread of {label} over the key's levels")
    fig.tight_layout()
    fig.savefig(out / "sensitivity.png", dpi=110)
    plt.close(fig)
