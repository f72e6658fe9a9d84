"""Many trials of one experiment over seeds, on local cores; crash-safe results.

Each trial writes ``DIR/seed<S>/metrics.json`` as soon as it finishes (atomically:
written to a temporary name, then renamed), so a sweep that is interrupted or loses a
worker keeps every finished result, and a rerun skips the seeds already done (it runs
again those whose metrics record an ``"error"``: a blow-up or an interruption). A trial
is a pure function of (config, seed), so results do not depend on the number of workers
or on the order trials finish in.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from multiprocessing import get_context
from pathlib import Path

import numpy as np

from swarm_mj.errors import RunError


def write_json_atomic(path: Path, data: dict) -> None:
    """Write ``data`` as JSON to ``path`` via a temporary file and a rename."""
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(data, indent=2) + "\n")
    os.replace(tmp, path)


def _trial(experiment: str, overrides: list[str], seed: int, out: str) -> dict:
    """Worker: run one trial and write its metrics (module-level so it pickles)."""
    from swarm_mj.config import load_experiment
    from swarm_mj.simulation import run_trial

    cfg = load_experiment(experiment, overrides)
    metrics = run_trial(cfg, seed)  # a run-time failure is recorded under "error"
    path = Path(out) / f"seed{seed}"
    path.mkdir(parents=True, exist_ok=True)
    write_json_atomic(path / "metrics.json", metrics)
    return metrics


@dataclass(frozen=True)
class SweepSummary:
    """Success counts and completion-time statistics over a sweep's trials."""

    n: int
    successes: int  # phenotype match and stopped by the stop rule
    matches: int
    errors: int
    t_complete_median: float | None
    t_complete_iqr: tuple[float, float] | None
    t_equilibrium_median: float | None
    t_equilibrium_iqr: tuple[float, float] | None
    missing: tuple[int, ...]  # seeds with no result (a killed worker)

    def lines(self, name: str) -> list[str]:
        out = [f"{name}: {self.successes}/{self.n} successes (match and stop rule), "
               f"{self.matches}/{self.n} match, {self.errors} errors"]
        for name, median, iqr in (
            ("t_complete_s", self.t_complete_median, self.t_complete_iqr),
            ("t_equilibrium_s", self.t_equilibrium_median, self.t_equilibrium_iqr),
        ):
            if median is not None:
                out.append(f"  {name}: median {median:.1f}, IQR {iqr[0]:.1f}-{iqr[1]:.1f}")
        if self.missing:
            out.append(f"  no result for seeds {list(self.missing)}")
        return out


def summarise(results: dict[int, dict], seeds: Sequence[int]) -> SweepSummary:
    """Summarise per-seed metrics dicts (``results[seed]``) over ``seeds``."""
    got = [results[s] for s in seeds if s in results]

    def quartiles(key: str):
        times = [m[key] for m in got if m.get(key) is not None]
        return np.percentile(times, [25, 50, 75]) if times else None

    q, qe = quartiles("t_complete_s"), quartiles("t_equilibrium_s")
    return SweepSummary(
        n=len(seeds),
        successes=sum(1 for m in got if m.get("completed") and m.get("phenotype") == "match"),
        matches=sum(1 for m in got if m.get("phenotype") == "match"),
        errors=sum(1 for m in got if "error" in m),
        t_complete_median=None if q is None else float(q[1]),
        t_complete_iqr=None if q is None else (float(q[0]), float(q[2])),
        t_equilibrium_median=None if qe is None else float(qe[1]),
        t_equilibrium_iqr=None if qe is None else (float(qe[0]), float(qe[2])),
        missing=tuple(s for s in seeds if s not in results),
    )


def run_sweep(
    experiment: str,
    seeds: Sequence[int],
    out: Path,
    overrides: Sequence[str] = (),
    workers: int = 1,
    resume: bool = True,
    on_result: Callable[[dict], None] | None = None,
) -> dict[int, dict]:
    """Run ``experiment`` for every seed, ``workers`` processes at a time.

    Returns ``{seed: metrics}`` for every seed that has a result. A worker that dies
    (killed, out of memory) is reported as :class:`RunError` after the others finish;
    what was written stays on disk.
    """
    out.mkdir(parents=True, exist_ok=True)
    results: dict[int, dict] = {}
    todo = []
    for seed in seeds:
        path = out / f"seed{seed}" / "metrics.json"
        done = json.loads(path.read_text()) if resume and path.exists() else None
        if done is not None and "error" not in done:
            results[seed] = done
        else:
            todo.append(seed)  # not run yet, or failed / interrupted: run again
    if workers <= 1:
        for seed in todo:
            results[seed] = _trial(experiment, list(overrides), seed, str(out))
            if results[seed].get("interrupted"):
                raise KeyboardInterrupt  # Ctrl-C stops the sweep, not just this trial
            if on_result:
                on_result(results[seed])
        return results
    broken = False
    with ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn")) as pool:
        futures = {pool.submit(_trial, experiment, list(overrides), s, str(out)): s
                   for s in todo}
        for fut in as_completed(futures):
            try:
                results[futures[fut]] = fut.result()
            except BrokenProcessPool:
                broken = True
                continue
            if on_result:
                on_result(results[futures[fut]])
    if broken:
        missing = sorted(set(seeds) - set(results))
        raise RunError(f"a worker process died; no result for seeds {missing}; "
                       f"{len(results)} results kept in {out}")
    return results
