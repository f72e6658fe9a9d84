"""``swarm-mj tune STUDY.toml``: search experiment keys for a goal (Optuna, on campaigns).

A study file (``[tune]``: base, space, objective, seeds, validate_seeds, candidates; see
docs/tuning.md) is validated whole before any trial runs. Candidates are asked in fixed
batches, their trials run as campaign trials on the local pool or a Dask cluster, told in
candidate order; the study lives in ``DIR/study.db`` and resumes after a kill. The best
candidates and the base are then run on the held-out seeds. Writes ``candidates.csv``,
``results.csv``, ``validation.json`` and ``report.md`` (``swarm-mj report DIR`` rebuilds it).
"""

from __future__ import annotations

import argparse
import signal
import time
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("tune", help="search experiment keys for a goal; held-out validation",
                       description=__doc__.splitlines()[0])
    p.add_argument("file", help="study TOML file ([tune])")
    p.add_argument("--out", type=Path, help="output folder (default runs/tune/<study name>)")
    p.add_argument("--workers", type=int, help="local worker processes (default: every core)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on a Dask cluster, e.g. tcp://127.0.0.1:8786")
    p.add_argument("--quick", action="store_true",
                   help="the study's [tune.quick] budget (a few short candidates)")
    p.add_argument("--sensitivity", action="store_true",
                   help="one-at-a-time over the space instead of a search")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from swarm_mj.campaign import make_executor
    from swarm_mj.campaign.store import write_json_atomic
    from swarm_mj.commands.sweep import check_executor_args, output_folder, terminate_as_interrupt
    from swarm_mj.tune.spec import load_study

    check_executor_args(args.workers, args.scheduler)
    study = load_study(args.file, quick=args.quick)  # validated whole before any trial
    out = output_folder(args.out or Path("runs") / "tune" / study.name)
    executor = make_executor(args.workers, args.scheduler)
    previous = signal.signal(signal.SIGTERM, terminate_as_interrupt)
    try:
        if not args.quiet:
            kind = "sensitivity" if args.sensitivity else f"{study.candidates} candidates"
            print(f"{study.name}: {kind} x {len(study.base.points)} scenario(s) x "
                  f"{len(study.seeds)} seeds on {executor.describe()}, in {out}/", flush=True)
        if args.sensitivity:
            from swarm_mj.tune.sensitivity import run_sensitivity

            path = run_sensitivity(study, out, executor, args.quiet)
            print(f"sensitivity in {path}")
            return 0
        from swarm_mj.tune.loop import run_study
        from swarm_mj.tune.report import build_report
        from swarm_mj.tune.validate import validate

        manifest = study.manifest()
        write_json_atomic(out / "tune.json", manifest)
        got = run_study(study, out, executor, quiet=args.quiet)
        t0 = time.perf_counter()
        val = validate(study, got["study"], out, executor)
        ost = got["study"]  # the cost of every invocation, summed in the study
        ost.set_user_attr("validation_wall_s", ost.user_attrs.get("validation_wall_s", 0.0)
                          + (time.perf_counter() - t0) * (val["ran"] > 0))
        ost.set_user_attr("validation_trials_run",
                          ost.user_attrs.get("validation_trials_run", 0) + val["ran"])
        path = build_report(out)
    finally:
        signal.signal(signal.SIGTERM, previous)
        executor.close()
    from swarm_mj.tune.report import _answer

    print(_answer(manifest, val))
    from swarm_mj.campaign.report import count

    print(f"  {count(got['ran'] + val['ran'], 'trial')} run, {got['reused']} reused; "
          f"report in {path}")
    return 0
