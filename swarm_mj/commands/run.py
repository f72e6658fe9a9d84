"""``swarm-mj run EXPERIMENT.toml``: one trial end to end, with its outputs on disk.

Writes ``DIR/metrics.json`` (the run's result), ``DIR/config.json`` (the validated
config actually run, overrides applied) and ``DIR/final.png``; optionally a rerun
recording and videos (see ``swarm-mj run --help``). ``DIR`` defaults to
``runs/<experiment>/seed<S>``.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from swarm_mj.errors import RunError, UserError


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("run", help="run one experiment trial end to end",
                       description=__doc__.splitlines()[0])
    p.add_argument("experiment", help="experiment TOML file, e.g. experiments/fig4_creature.toml")
    p.add_argument("--seed", type=int, default=0, help="trial seed (default 0)")
    p.add_argument("--fidelity", choices=("planar", "wheeled"),
                   help="robot model (overrides world.fidelity)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a config key by its dotted path, e.g. --set motion.k_att=0.5 "
                        "(validated like the file); repeatable")
    p.add_argument("--out", type=Path, help="output folder (default runs/<experiment>/seed<S>)")
    p.add_argument("--quiet", action="store_true", help="no progress line, no summary")
    from swarm_mj.observe.factory import add_observer_arguments

    add_observer_arguments(p)
    p.set_defaults(func=main)


def real_time_factor(sim_s: float, wall_s: float) -> str:
    """Simulated over wall time as text: two significant digits below 10 (16.4 s in 32.4 s
    is ``0.51``, not ``1``), whole numbers above."""
    ratio = sim_s / max(wall_s, 1e-9)
    return f"{ratio:.2g}" if ratio < 10 else f"{ratio:.0f}"


def summary_lines(m: dict) -> list[str]:
    """A short human summary of a metrics dict."""
    def t(value):
        return "-" if value is None else f"{value:.1f} s"

    ending = "stopped by the stop rule" if m["completed"] else "time limit"
    if m["completed"] and "locomotion_success" in m:  # a goal's travel ended the run
        ending = "the travel ended, " + ("a success" if m["locomotion_success"]
                                         else "not a success")
    return [
        f"{m['experiment']} seed {m['seed']} ({m['fidelity']}, {m['n_robots']} robots): "
        f"{m['phenotype']}, {ending}",
        f"  complete at {t(m['t_complete_s'])}, at rest at {t(m['t_equilibrium_s'])}, "
        f"simulated {m['sim_time_s']:.1f} s in {m['wall_time_s']:.1f} s wall "
        f"({real_time_factor(m['sim_time_s'], m['wall_time_s'])} x real time)",
        f"  {len(m['links'])} links: "
        + " ".join(f"{ln['parent']}-{ln['port']}->{ln['child']}" for ln in m["links"]),
    ]


def main(args: argparse.Namespace) -> int:
    from swarm_mj.config import load_experiment
    from swarm_mj.observe.factory import observers_from_args
    from swarm_mj.seeding import check_seed
    from swarm_mj.sim import print_progress, run_trial

    seed = check_seed(args.seed)
    overrides = list(args.overrides)
    if args.fidelity:
        overrides.append(f"world.fidelity={args.fidelity}")
    cfg = load_experiment(args.experiment, overrides)
    out = args.out or Path("runs") / cfg.name / f"seed{seed}"
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        found = f"{str(out)!r} ({err.strerror})"
        raise UserError("--out", "", found, "a writable folder") from None
    (out / "config.json").write_text(json.dumps(cfg.raw, indent=2) + "\n")
    observers = observers_from_args(args, out)
    metrics = run_trial(cfg, seed, observers, progress=None if args.quiet else print_progress)
    (out / "metrics.json").write_text(json.dumps(metrics, indent=2) + "\n")
    if "error" in metrics:
        if sys.stderr.isatty():
            sys.stderr.write("\n")
        raise RunError(f"{metrics['error']} (results so far in {out}/)")
    if not args.quiet:
        if sys.stderr.isatty():
            sys.stderr.write("\n")
        print("\n".join(summary_lines(metrics)))
        print(f"  outputs in {out}/")
    return 0
