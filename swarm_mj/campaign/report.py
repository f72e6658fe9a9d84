"""The campaign report: ``DIR/report.md`` and its PNG plots, made from the results alone.

``swarm-mj report DIR`` rebuilds it from ``DIR/results.parquet`` and ``DIR/sweep.json``.
Per grid point: trials, successes (phenotype ``match`` and the stop rule reached), the
success rate with its 95 % Wilson interval, median and IQR of ``t_complete_s`` and
``t_equilibrium_s``. Plots: the success rate (with its interval) against each swept
dimension, the distribution of ``t_complete_s`` per grid point, and a heat map of the
success rate when the grid has two dimensions. A campaign over structure sizes also gets
the power-law fits of its times against size (:mod:`swarm_mj.campaign.scaling`). Nothing is
re-run or re-loaded: the trials' records carry what the report needs (for the scaling, each
trial's genome and target size), so a report is built without MuJoCo.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from swarm_mj.campaign.figures import new_figure
from swarm_mj.campaign.stats import PointSummary, quartiles, summarise_rows
from swarm_mj.config.schema import SCHEMA
from swarm_mj.errors import UserError
from swarm_mj.observe.style import SERIES

#: Units of the experiment keys, for axis labels (from the keys' fields).
UNITS = {f"{section}.{name}": spec.unit for section, keys in SCHEMA.items()
         for name, spec in keys.items() if spec.unit}


def _key(values: Any) -> str:
    """A hashable key for a tuple of grid values (which may hold lists)."""
    return json.dumps(list(values), sort_keys=True)


def _plain(value: Any) -> Any:
    """A pandas / numpy cell as plain Python: NA and NaN -> None, numpy scalars -> Python."""
    import pandas as pd

    if value is pd.NA or (isinstance(value, float) and math.isnan(value)):
        return None
    return value.item() if hasattr(value, "item") else value


def load_results(folder: Path) -> tuple[dict, list[dict]]:
    """The manifest (``sweep.json``) and the rows of ``results.parquet`` of a folder."""
    folder = Path(folder)
    for name in ("sweep.json", "results.parquet"):
        if not (folder / name).is_file():
            raise UserError(str(folder), "", f"no {name}",
                            "a sweep output folder (made by swarm-mj sweep)")
    from swarm_mj.campaign.store import read_table

    manifest = json.loads((folder / "sweep.json").read_text())
    frame = read_table(folder)
    rows = [{k: _plain(v) for k, v in r.items()} for r in frame.to_dict("records")]
    return manifest, rows


def value_text(dim: dict, value: Any) -> str:
    """A dimension's value (a tuple, one entry per key) as text: its label if it has one."""
    value = list(value)
    if dim.get("labels"):
        return dim["labels"][[list(v) for v in dim["values"]].index(value)]
    return ", ".join(_fmt_value(x) for x in value)


def point_text(manifest: dict, point: dict, dims: list[dict] | None = None,
               with_keys: bool = False) -> str:
    """A point's values over ``dims`` (default every dimension) as text."""
    parts = []
    for dim in manifest["dimensions"] if dims is None else dims:
        text = value_text(dim, [point["values"][k] for k in dim["keys"]])
        if with_keys and not dim.get("labels"):
            text = " + ".join(dim["keys"]) + "=" + text
        parts.append(text)
    return ", ".join(parts) or "base"


def _fmt_value(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:g}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_fmt_value(x) for x in v) + "]"
    return str(v)


def summarise_points(manifest: dict, rows: list[dict]) -> list[tuple[dict, PointSummary]]:
    """(point, summary) for every grid point of the manifest, in grid order."""
    by_point: dict[int, list[dict]] = {}
    for r in rows:
        by_point.setdefault(int(r["point"]), []).append(r)
    return [(p, summarise_rows(by_point.get(p["index"], []))) for p in manifest["points"]]


def _fmt_q(q: tuple[float, float, float] | None) -> str:
    return "-" if q is None else f"{q[1]:.1f} ({q[0]:.1f}-{q[2]:.1f})"


#: Further time columns the table shows when a campaign's trials report them.
EXTRA_TIMES = ("t_repaired_s", "t_local_stop_s")


def table_lines(manifest: dict, summaries: list[tuple[dict, PointSummary]],
                rows: list[dict] | None = None) -> list[str]:
    """The report's Markdown table: one line per grid point; with ``rows``, also the
    :data:`EXTRA_TIMES` that some trial reported (median and IQR over the ok trials)."""
    dims = manifest["dimensions"]
    rows = rows or []
    extra = [k for k in EXTRA_TIMES if any(r.get(k) is not None for r in rows)]
    head = [*[c for d in dims for c in (["label"] if d.get("labels") else []) + d["keys"]],
            "trials", "successes", "rate (95 % CI)", "match", "errors",
            "t_complete_s median (IQR)", "t_equilibrium_s median (IQR)",
            *(f"{k} median (IQR)" for k in extra)]
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for point, s in summaries:
        cells = [c for d in dims for c in
                 ([value_text(d, [point["values"][k] for k in d["keys"]])] if d.get("labels")
                  else []) + [_fmt_value(point["values"][k]) for k in d["keys"]]]
        cells += [str(s.trials), str(s.successes),
                  f"{s.rate:.2f} ({s.rate_low:.2f}-{s.rate_high:.2f})", str(s.matches),
                  str(s.errors),
                  _fmt_q(s.t_complete), _fmt_q(s.t_equilibrium)]
        cells += [_fmt_q(quartiles(r.get(k) for r in rows if r["point"] == point["index"]
                                   and r["status"] == "ok")) for k in extra]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def count(n: int, one: str, many: str | None = None) -> str:
    """``n`` and its noun, singular for 1: ``count(1, "grid point")`` is "1 grid point"."""
    return f"{n} {one if n == 1 else (many or one + 's')}"


def _axis_label(keys: list[str]) -> str:
    return " + ".join(f"{k} ({UNITS[k]})" if k in UNITS else k for k in keys)


def _dim_label(dim: dict) -> str:
    if dim.get("labels"):
        return "variant (" + ", ".join(dim["keys"]) + ")"
    return _axis_label(dim["keys"])


def _numeric(values: list) -> bool:
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)


def plot_success(manifest: dict, summaries, dim_index: int, path: Path) -> None:
    """Success rate with its 95 % interval against dimension ``dim_index``, one line per
    combination of the other dimensions' values."""
    dims = manifest["dimensions"]
    dim = dims[dim_index]
    other_dims = [d for i, d in enumerate(dims) if i != dim_index]
    others = [k for d in other_dims for k in d["keys"]]
    plt, fig, ax = new_figure()
    # numbers on a numeric axis: a single key's, or the first key's of a zip
    xs_all = [v[0] for v in dim["values"]]
    numeric = not dim.get("labels") and _numeric(xs_all) and len(set(xs_all)) == len(xs_all)
    series: dict[str, list[tuple[Any, PointSummary]]] = {}
    for point, s in summaries:
        label = point_text(manifest, point, other_dims) if others else "all"
        x = tuple(point["values"][k] for k in dim["keys"])
        series.setdefault(label, []).append((x, s))
    positions = {_key(v): i for i, v in enumerate(dim["values"])}
    log_x = numeric and min(xs_all) > 0 and max(xs_all) >= 10 * min(xs_all)
    n_series = len(series)
    for j, (label, items) in enumerate(series.items()):
        if numeric:  # series side by side by a hair, so that equal rates stay visible
            shift = (j - (n_series - 1) / 2) * 0.012
            if log_x:
                xs = [x[0] * (1 + 2 * shift) for x, _ in items]
            else:
                xs = [x[0] + shift * (max(xs_all) - min(xs_all)) for x, _ in items]
        else:  # categories, series side by side
            xs = [positions[_key(x)] + (j - (n_series - 1) / 2) * 0.6 / max(n_series, 1)
                  for x, _ in items]
        ys = [s.rate for _, s in items]
        err = [[s.rate - s.rate_low for _, s in items], [s.rate_high - s.rate for _, s in items]]
        ax.errorbar(xs, ys, yerr=err, marker="o", capsize=3,
                    linestyle="-" if numeric else "none", label=label)
    if not numeric:
        ax.set_xticks(range(len(dim["values"])), [value_text(dim, v) for v in dim["values"]],
                      rotation=30 if len(dim["values"]) > 4 else 0, ha="right"
                      if len(dim["values"]) > 4 else "center")
    ax.set_ylim(-0.03, 1.03)
    if log_x:
        ax.set_xscale("log")
        ax.set_xticks(xs_all, [_fmt_value(x) for x in xs_all])
        ax.minorticks_off()
    label = _dim_label(dim)
    if numeric and len(dim["keys"]) > 1:
        label = _axis_label(dim["keys"][:1]) + " (with " + ", ".join(dim["keys"][1:]) + ")"
    ax.set_xlabel(label)
    ax.set_ylabel("success rate (95 % Wilson CI)")
    against = "variant" if dim.get("labels") else dim["keys"][0] + (
        " ..." if len(dim["keys"]) > 1 else "")
    ax.set_title(f"{manifest['name']}: success rate against {against}")
    if n_series > 1:
        ax.legend(fontsize="small", title=", ".join(
            "variant" if d.get("labels") else " + ".join(d["keys"]) for d in other_dims),
            title_fontsize="small")
    fig.savefig(path)
    plt.close(fig)


def plot_times(manifest: dict, rows: list[dict], path: Path) -> None:
    """The distribution of ``t_complete_s`` per grid point (box plot with the trials)."""
    plt, fig, ax = new_figure(max(6.4, 0.45 * len(manifest["points"]) + 2), 4.4)
    data, labels = [], []
    for p in manifest["points"]:
        data.append([r["t_complete_s"] for r in rows if r["point"] == p["index"]
                     and r["status"] == "ok" and r["t_complete_s"] is not None])
        labels.append(point_text(manifest, p))
    pos = list(range(1, len(data) + 1))
    filled = [(x, d) for x, d in zip(pos, data, strict=True) if d]
    if filled:
        ax.boxplot([d for _, d in filled], positions=[x for x, _ in filled], widths=0.5,
                   showfliers=False, medianprops={"color": SERIES[1]})
        for x, d in filled:
            ax.plot([x] * len(d), d, "o", alpha=0.4, markersize=3, color=SERIES[0])
    ax.set_xticks(pos, labels, rotation=45 if len(pos) > 4 else 0,
                  ha="right" if len(pos) > 4 else "center")
    ax.set_xlim(0.4, len(pos) + 0.6)
    ax.set_xlabel(", ".join(_dim_label(d) for d in manifest["dimensions"]))
    times = [t for d in data for t in d if t > 0]
    if times and max(times) > 20 * min(times):  # times over orders of magnitude
        ax.set_yscale("log")
    ax.set_ylabel("time to the target structure, t_complete_s (simulated s)")
    ax.set_title(f"{manifest['name']}: time to the target structure (trials that reached it)")
    fig.savefig(path)
    plt.close(fig)


def plot_heatmap(manifest: dict, summaries, path: Path) -> None:
    """Success rate over a grid of two dimensions, each cell annotated ``k/n``."""
    import numpy as np

    d0, d1 = manifest["dimensions"]
    plt, fig, ax = new_figure(6.4, 4.8)
    grid = np.full((len(d0["values"]), len(d1["values"])), np.nan)
    text = {}
    i_of = {_key(v): i for i, v in enumerate(d0["values"])}
    j_of = {_key(v): j for j, v in enumerate(d1["values"])}
    for point, s in summaries:
        i = i_of[_key(point["values"][k] for k in d0["keys"])]
        j = j_of[_key(point["values"][k] for k in d1["keys"])]
        grid[i, j] = s.rate
        text[i, j] = f"{s.successes}/{s.trials}"
    ax.grid(False)
    im = ax.imshow(grid, origin="lower", cmap="viridis", vmin=0, vmax=1, aspect="auto")
    for (i, j), t in text.items():
        ax.text(j, i, t, ha="center", va="center", fontsize="small",
                color="black" if grid[i, j] > 0.6 else "white")
    ax.set_yticks(range(len(d0["values"])), [value_text(d0, v) for v in d0["values"]])
    ax.set_xticks(range(len(d1["values"])), [value_text(d1, v) for v in d1["values"]],
                  rotation=30 if len(d1["values"]) > 4 else 0,
                  ha="right" if len(d1["values"]) > 4 else "center")
    ax.set_ylabel(_dim_label(d0))
    ax.set_xlabel(_dim_label(d1))
    ax.set_title(f"{manifest['name']}: success rate")
    fig.colorbar(im, ax=ax, label="success rate")
    fig.savefig(path)
    plt.close(fig)


def _slug(keys: list[str]) -> str:
    return "_".join(k.replace(".", "-") for k in keys)[:80]


def build_report(folder: Path) -> Path:
    """Write ``folder/report.md`` and its plots from the folder's results; return its path."""
    folder = Path(folder)
    manifest, rows = load_results(folder)
    summaries = summarise_points(manifest, rows)
    plots: list[tuple[str, str]] = []
    for i, dim in enumerate(manifest["dimensions"]):
        name = f"success_{_slug(dim['keys'])}.png"
        plot_success(manifest, summaries, i, folder / name)
        plots.append((name, f"Success rate against {' + '.join(dim['keys'])}"))
    if len(manifest["dimensions"]) == 2:
        plot_heatmap(manifest, summaries, folder / "success_heatmap.png")
        plots.append(("success_heatmap.png", "Success rate over the grid"))
    plot_times(manifest, rows, folder / "t_complete.png")
    plots.append(("t_complete.png", "t_complete_s per grid point"))
    total = sum(s.trials for _, s in summaries)
    ok = sum(s.successes for _, s in summaries)
    seeds = manifest["seeds"]
    lines = [
        f"# Campaign {manifest['name']}", "",
        manifest.get("description") or "", "",
        f"Sweep file `{manifest['source']}`; {count(len(manifest['points']), 'grid point')}"
        f" x {count(len(seeds), 'seed')} ({_seed_text(seeds)}) = "
        f"{count(len(manifest['points']) * len(seeds), 'trial')}; {total} with results, "
        f"{count(ok, 'success', 'successes')}."
        + (f" Overrides on every trial: {', '.join(manifest['overrides'])}."
           if manifest["overrides"] else ""),
        "",
        "A success is a trial that reached phenotype `match` and was stopped by the stop rule "
        "within its time limit; the interval is the 95 % Wilson score interval; `match` counts "
        "the trials whose final phenotype is `match`, stopped or not; times are over the "
        "trials that reached them (median, interquartile range, simulated s).",
        "", *table_lines(manifest, summaries, rows), "",
    ]
    for name, caption in plots:
        lines += [f"![{caption}]({name})", ""]
    from swarm_mj.campaign.scaling import scaling_section

    lines += scaling_section(manifest, rows, folder)
    path = folder / "report.md"
    path.write_text("\n".join(lines))
    return path


def _seed_text(seeds: list[int]) -> str:
    if seeds and seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"seeds {seeds[0]}-{seeds[-1]}" if len(seeds) > 1 else f"seed {seeds[0]}"
    return "seeds " + ",".join(map(str, seeds))
