"""How growth and settling times scale with the structure's size: power-law fits and a plot.

A campaign whose grid points grow structures of several sizes (``experiments/sweeps/
scaling.toml``: chains and creatures of 9 to 151 robots) gets a *Scaling* section in its
report. For every genome (a *family*: ``chain``, ``creature``, ...) with at least three
distinct structure sizes, and for ``t_complete_s`` and ``t_equilibrium_s``, the successful
trials' times ``t`` (s) against the structure size ``n`` (robots, the genome's target) are
fitted by ordinary least squares in log-log, ``log t = log a + b log n``: the exponent ``b``
with its 95 % interval from Student's t distribution with ``k - 2`` degrees of freedom
(``k`` trials), and the prefactor ``a`` (s). Each trial is one observation, so the
interval reflects the spread between seeds as well as between sizes.

The structure size of a grid point is its genome's target size, not what the trials grew:
every trial records it (``genome`` and ``target_size`` in its metrics, from the genome and
its parameters, :func:`swarm_mj.growth.phenotype.target_structure`), and the report reads it
from the results alone. Only for the results of a store written before trials recorded it
is it computed again from each grid point's configuration (which loads the experiment
files and genomes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

#: The times fitted, in the report's order.
TIMES = ("t_complete_s", "t_equilibrium_s")
#: Fewest distinct structure sizes of a family for a fit.
MIN_SIZES = 3


@dataclass(frozen=True)
class PowerLawFit:
    """``t = prefactor * n ** exponent`` fitted in log-log over ``trials`` observations at
    ``sizes`` distinct sizes; ``low``/``high`` the exponent's 95 % interval."""

    exponent: float
    low: float
    high: float
    prefactor: float  # s
    trials: int
    sizes: int


def fit_power_law(sizes, times) -> PowerLawFit | None:
    """The least-squares power law through ``(sizes[i], times[i])`` (robots, s), or None
    with fewer than :data:`MIN_SIZES` distinct sizes. Non-positive times are left out (a
    structure complete at t = 0 has no logarithm)."""
    import numpy as np
    from scipy import stats

    n = np.asarray(sizes, dtype=float)
    t = np.asarray(times, dtype=float)
    keep = (n > 0) & (t > 0) & np.isfinite(t)
    n, t = n[keep], t[keep]
    if len(np.unique(n)) < MIN_SIZES:
        return None
    x, y = np.log(n), np.log(t)
    k = len(x)
    xm, ym = x.mean(), y.mean()
    sxx = float(((x - xm) ** 2).sum())
    slope = float(((x - xm) * (y - ym)).sum() / sxx)
    intercept = ym - slope * xm
    resid = y - (intercept + slope * x)
    dof = k - 2
    se = math.sqrt(float((resid**2).sum()) / dof / sxx) if dof > 0 else math.inf
    half = float(stats.t.ppf(0.975, dof)) * se if dof > 0 else math.inf
    return PowerLawFit(slope, slope - half, slope + half, math.exp(intercept), k,
                       len(np.unique(n)))


def point_structures(manifest: dict, rows: list[dict] | None = None
                     ) -> dict[int, tuple[str, int]]:
    """``{point index: (family, structure size)}`` of a campaign's grid points; the family
    is the genome's name. From the trials' results ``rows`` when they carry it
    (:func:`recorded_structures`), else from the configuration of every point of the
    manifest (``sweep.json``; :func:`configured_structures`)."""
    if rows is not None:
        recorded = recorded_structures(rows)
        if recorded is not None:
            return recorded
    return configured_structures(manifest)


def recorded_structures(rows: list[dict]) -> dict[int, tuple[str, int]] | None:
    """``{point index: (genome, target_size)}`` as the trials recorded them, over the points
    that have such a trial; None when a trial that ran lacks them (a store written before
    trials recorded them). Error records without metrics are skipped."""
    out = {}
    for r in rows:
        family, size = r.get("genome"), r.get("target_size")
        if family is None or size is None:
            if r["status"] == "ok":
                return None
            continue
        out[int(r["point"])] = (str(family), int(size))
    return out


def configured_structures(manifest: dict) -> dict[int, tuple[str, int]]:
    """``{point index: (family, structure size)}`` for every grid point of a campaign's
    manifest (``sweep.json``), from its configuration: loads every point's experiment file
    and genome (the way for stores whose trials did not record them)."""
    from swarm_mj.campaign.spec import EXPERIMENT_KEY
    from swarm_mj.config import load_experiment
    from swarm_mj.config.feasibility import experiment_genome
    from swarm_mj.growth.phenotype import target_structure

    out = {}
    for p in manifest["points"]:
        values = {**manifest.get("set", {}),
                  **{k: v for k, v in p["values"].items() if k != EXPERIMENT_KEY}}
        cfg = load_experiment(p["experiment"], manifest.get("overrides", []), values,
                              f"point {p['index']}")
        genome = experiment_genome(cfg)
        out[p["index"]] = (genome.name, int(len(target_structure(genome).parent)))
    return out


def scaling_data(manifest: dict, rows: list[dict]) -> dict[str, dict[str, list[tuple]]]:
    """``{family: {time key: [(size, time), ...]}}`` over the successful trials, or ``{}``
    when no family has :data:`MIN_SIZES` sizes (a campaign that is not about scale)."""
    structures = point_structures(manifest, rows)
    sizes: dict[str, set[int]] = {}
    for family, size in structures.values():
        sizes.setdefault(family, set()).add(size)
    families = [f for f, s in sizes.items() if len(s) >= MIN_SIZES]
    data: dict[str, dict[str, list[tuple]]] = {f: {k: [] for k in TIMES} for f in families}
    for r in rows:
        family, size = structures.get(int(r["point"]), (None, 0))
        if family not in data or r["status"] != "ok" or not r["completed"] \
                or r["phenotype"] != "match":
            continue
        for key in TIMES:
            if r.get(key) is not None:
                data[family][key].append((size, float(r[key])))
    return data


def fits(data: dict[str, dict[str, list[tuple]]]) -> dict[tuple[str, str], PowerLawFit]:
    """The fit of every (family, time key) of :func:`scaling_data` that has one."""
    out = {}
    for family, by_key in data.items():
        for key, pairs in by_key.items():
            fit = fit_power_law([s for s, _ in pairs], [t for _, t in pairs])
            if fit is not None:
                out[family, key] = fit
    return out


def plot_scaling(name: str, data, fitted, path: Path) -> None:
    """``t_complete_s`` and ``t_equilibrium_s`` against structure size, log-log, side by
    side: every successful trial, the median per size, and each family's fitted line with
    its exponent and interval in the legend."""
    import numpy as np

    from swarm_mj.campaign.figures import new_figure
    from swarm_mj.observe.style import SERIES

    plt, fig, _ = new_figure(10.0, 4.2)
    fig.clear()
    axes = fig.subplots(1, 2, sharey=True)
    for ax, key in zip(axes, TIMES, strict=True):
        for j, (family, by_key) in enumerate(sorted(data.items())):
            pairs = by_key[key]
            if not pairs:
                continue
            color = SERIES[j % len(SERIES)]
            n = np.array([s for s, _ in pairs], dtype=float)
            t = np.array([v for _, v in pairs], dtype=float)
            ax.plot(n, t, "o", color=color, alpha=0.3, markersize=3)
            med_n = np.unique(n)
            ax.plot(med_n, [np.median(t[n == s]) for s in med_n], "s", color=color,
                    markersize=6, markeredgecolor="black", markeredgewidth=0.5)
            fit = fitted.get((family, key))
            label = family
            if fit is not None:
                xs = np.geomspace(med_n.min(), med_n.max(), 20)
                ax.plot(xs, fit.prefactor * xs**fit.exponent, "-", color=color)
                label += f": n^{fit.exponent:.2f} [{fit.low:.2f}, {fit.high:.2f}]"
            ax.plot([], [], "s-", color=color, label=label)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("structure size n (robots)")
        ax.set_title(key)
        ax.legend(fontsize="small", title="fit (95 % CI of the exponent)",
                  title_fontsize="small")
    axes[0].set_ylabel("simulated time (s)")
    fig.suptitle(f"{name}: times against structure size (successful trials; squares: "
                 "medians)")
    fig.savefig(path)
    plt.close(fig)


def scaling_section(manifest: dict, rows: list[dict], folder: Path) -> list[str]:
    """The report's *Scaling* section (Markdown lines) with its plot ``scaling.png`` in
    ``folder``, or ``[]`` when the sweep varies neither the genome nor the experiment file,
    or when no family has :data:`MIN_SIZES` structure sizes. When the sizes must come from
    the points' experiment files (results of an older store) and these can no longer be
    read (the report is rebuilt elsewhere), the section says so in one line."""
    from swarm_mj.campaign.spec import EXPERIMENT_KEY
    from swarm_mj.errors import UserError

    varied = [k for d in manifest["dimensions"] for k in d["keys"]]
    if not any(k == EXPERIMENT_KEY or k.startswith("genome.") for k in varied):
        return []  # every point grows the same structure
    try:
        data = scaling_data(manifest, rows)
    except UserError as err:
        return ["## Scaling", "", f"Not computed: the grid points' structure sizes come from "
                f"their experiment files, and {err}.", ""]
    if not data:
        return []
    fitted = fits(data)
    plot_scaling(manifest["name"], data, fitted, Path(folder) / "scaling.png")
    lines = ["## Scaling", "",
             "Successful trials' times against the structure size n (robots), fitted in "
             "log-log as t = a n^b (least squares, one point per trial; 95 % interval of b "
             "from Student's t).", "",
             "| family | time | sizes | trials | exponent b (95 % CI) | a (s) |",
             "| --- | --- | --- | --- | --- | --- |"]
    for family in sorted(data):
        for key in TIMES:
            fit = fitted.get((family, key))
            sizes = sorted({s for s, _ in data[family][key]})
            size_text = ", ".join(map(str, sizes)) or "-"
            if fit is None:
                lines.append(f"| {family} | {key} | {size_text} | {len(data[family][key])} "
                             "| - | - |")
            else:
                lines.append(f"| {family} | {key} | {size_text} | {fit.trials} | "
                             f"{fit.exponent:.2f} ({fit.low:.2f} to {fit.high:.2f}) | "
                             f"{fit.prefactor:.3g} |")
    return [*lines, "", "![times against structure size](scaling.png)", ""]
