"""``swarm-mj sweep FILE``: a campaign of trials over a grid of keys and seeds.

``FILE`` is a sweep file (``[sweep]`` with base, seeds, grid, zip; see docs/campaigns.md)
or an experiment file (one grid point). Each trial's result is stored under its
``trial_id`` the moment it ends; a rerun into the same folder reuses exactly the results
of the same configuration and seed and runs the rest. Writes ``results.parquet``,
``results.csv`` and ``report.md``; prints the success counts per grid point.
"""

from __future__ import annotations

import argparse
import signal
from pathlib import Path

from swarm_mj.errors import UserError


def terminate_as_interrupt(signum, frame) -> None:
    """SIGTERM (``kill`` of a sweep or a study) stops it as Ctrl-C does: the trials in
    flight are dropped, the tables and the report are written from every stored result,
    exit 130."""
    raise KeyboardInterrupt


def check_executor_args(workers: int | None, scheduler: str | None) -> None:
    """``--workers`` and ``--scheduler``: a count >= 1, and not both."""
    if workers is not None and workers < 1:
        raise UserError("--workers", "", str(workers), "an integer >= 1")
    if workers is not None and scheduler:
        raise UserError("--workers", "", f"{workers} with --scheduler",
                        "one of --workers and --scheduler (a cluster has its own workers)")


def output_folder(out: Path) -> Path:
    """``out``, made if missing; a folder that cannot be made is a one-line error."""
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise UserError("--out", "", f"{str(out)!r} ({err.strerror})", "a writable folder") \
            from None
    return out


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("sweep", help="run a campaign: a sweep file or an experiment over seeds",
                       description=__doc__.splitlines()[0])
    p.add_argument("file", help="sweep TOML file, or experiment TOML file")
    p.add_argument("--seeds", help="seeds, e.g. 0-19 or 0,4,7-9 (default: the sweep file's, "
                                   "or 0-19)")
    p.add_argument("--workers", type=int, help="local worker processes (default: every core)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on a Dask cluster, e.g. tcp://127.0.0.1:8786 (see docs/campaigns.md)")
    p.add_argument("--fidelity", choices=("planar", "wheeled"), help="overrides world.fidelity")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a config key on every trial; repeatable")
    p.add_argument("--out", type=Path, help="output folder (default runs/<sweep name>/sweep)")
    p.add_argument("--no-resume", action="store_true", help="rerun trials that have results")
    p.add_argument("--no-report", action="store_true", help="tables only, no report.md")
    p.add_argument("--quiet", action="store_true", help="no progress bar, no failure lines")
    p.add_argument("--require", type=int, metavar="K",
                   help="exit 1 unless at least K trials succeed at every grid point")
    p.set_defaults(func=main)


def summary_lines(sweep, result) -> list[str]:
    """One line per grid point (successes, matches, errors, time quartiles)."""
    out = []
    for point, s in zip(sweep.points, result.summaries, strict=True):
        label = f"{point.label}: " if point.label else ""
        name = sweep.name if not point.values else \
            f"{sweep.name} [{label}{point.describe()}]"
        if len(sweep.points) == 1:
            name = f"{sweep.name} ({sweep.configs[0].world.fidelity})"
        out.append(f"{name}: {s.successes}/{s.trials} successes (match and stop rule), "
                   f"{s.matches}/{s.trials} match, {s.errors} errors, "
                   f"rate {s.rate:.2f} (95 % CI {s.rate_low:.2f}-{s.rate_high:.2f})")
        for label, q in (("t_complete_s", s.t_complete), ("t_equilibrium_s", s.t_equilibrium)):
            if q is not None:
                out.append(f"  {label}: median {q[1]:.1f}, IQR {q[0]:.1f}-{q[2]:.1f}")
    return out


def main(args: argparse.Namespace) -> int:
    from swarm_mj.campaign import load_sweep, make_executor, parse_seeds, run_campaign
    from swarm_mj.campaign.report import count

    seeds = parse_seeds(args.seeds) if args.seeds is not None else None
    check_executor_args(args.workers, args.scheduler)
    overrides = list(args.overrides)
    if args.fidelity:
        overrides.append(f"world.fidelity={args.fidelity}")
    sweep = load_sweep(args.file, overrides, seeds)  # every point validated before any run
    out = output_folder(args.out or Path("runs") / sweep.name / (
        "sweep_" + sweep.configs[0].world.fidelity if not sweep.dimensions else "sweep"))
    executor = make_executor(args.workers, args.scheduler)
    if not args.quiet:
        n = len(sweep.points) * len(sweep.seeds)
        points = f"{len(sweep.points)} grid point" + ("s" if len(sweep.points) > 1 else "")
        print(f"{sweep.name}: {points} x {len(sweep.seeds)} seeds = "
              f"{n} trials on {executor.describe()}, results in {out}/", flush=True)
    previous = signal.signal(signal.SIGTERM, terminate_as_interrupt)
    try:
        result = run_campaign(sweep, out, executor, resume=not args.no_resume,
                              quiet=args.quiet, report=not args.no_report)
    finally:
        signal.signal(signal.SIGTERM, previous)
        executor.close()
    print("\n".join(summary_lines(sweep, result)))
    print(f"  {count(result.ran, 'trial')} run, {result.reused} reused, in "
          f"{result.wall_s:.1f} s; results in {out}/")
    if args.require is not None and any(s.successes < args.require for s in result.summaries):
        return 1
    return 0
