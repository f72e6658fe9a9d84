"""``swarm-mj sweep EXPERIMENT.toml --seeds 0-19``: many trials, success counts, statistics.

Each trial's ``metrics.json`` lands in ``DIR/seed<S>/`` as soon as it finishes; a rerun
skips the seeds already done (``--no-resume`` reruns them). Prints one line per trial and
the summary: successes (phenotype ``match`` reached by the stop rule), and the median and
interquartile range of ``t_complete_s``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from swarm_mj.errors import UserError


def parse_seeds(text: str) -> list[int]:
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
        raise UserError("--seeds", "", repr(text), "seeds like 0-19 or 0,4,7-9") from None
    return sorted(seeds)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("sweep", help="run an experiment over many seeds",
                       description=__doc__.splitlines()[0])
    p.add_argument("experiment", help="experiment TOML file")
    p.add_argument("--seeds", default="0-19", help="seeds, e.g. 0-19 or 0,4,7-9 (default 0-19)")
    p.add_argument("--workers", type=int, default=1, help="worker processes (default 1)")
    p.add_argument("--fidelity", choices=("planar", "wheeled"), help="overrides world.fidelity")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a config key by its dotted path; repeatable")
    p.add_argument("--out", type=Path, help="output folder (default runs/<experiment>/sweep)")
    p.add_argument("--no-resume", action="store_true", help="rerun seeds that have results")
    p.add_argument("--require", type=int, metavar="K",
                   help="exit 1 unless at least K trials succeed")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from swarm_mj.config import load_experiment
    from swarm_mj.sweep import run_sweep, summarise

    seeds = parse_seeds(args.seeds)
    if args.workers < 1:
        raise UserError("--workers", "", str(args.workers), "an integer >= 1")
    overrides = list(args.overrides)
    if args.fidelity:
        overrides.append(f"world.fidelity={args.fidelity}")
    cfg = load_experiment(args.experiment, overrides)  # validate before starting workers
    out = args.out or Path("runs") / cfg.name / ("sweep_" + cfg.world.fidelity)

    def show(m: dict) -> None:
        if "error" in m:
            print(f"  seed {m['seed']:3d}: error: {m['error']}", flush=True)
            return
        t = m["t_complete_s"]
        print(f"  seed {m['seed']:3d}: {m['phenotype']:8s} "
              f"{'stop rule' if m['completed'] else 'time limit'}  t_complete="
              f"{'-' if t is None else f'{t:.1f}s'}  wall={m['wall_time_s']:.1f}s", flush=True)

    results = run_sweep(args.experiment, seeds, out, overrides, args.workers,
                        resume=not args.no_resume, on_result=show)
    summary = summarise(results, seeds)
    print("\n".join(summary.lines(f"{cfg.name} ({cfg.world.fidelity})")))
    print(f"  results in {out}/")
    if args.require is not None and summary.successes < args.require:
        return 1
    return 0
