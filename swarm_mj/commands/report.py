"""``swarm-mj report DIR``: rebuild a sweep's report.md and plots from its results."""

from __future__ import annotations

import argparse
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("report", help="rebuild a sweep's report from its results",
                       description=__doc__.splitlines()[0])
    p.add_argument("folder", type=Path, help="a sweep output folder (with results.parquet)")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    if (args.folder / "study.db").exists():  # a study's folder (swarm-mj tune)
        from swarm_mj.tune.report import build_report
    else:
        from swarm_mj.campaign.report import build_report

    path = build_report(args.folder)
    print(f"report in {path}")
    return 0
