"""``swarm-mj migrate FILE.toml ...``: rewrite experiment or sweep files of an earlier key
layout into the current one (moved keys to their new sections, removed keys commented
out), keeping comments; ``--dry-run`` prints the changes without writing."""

from __future__ import annotations

import argparse
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("migrate", help="rewrite experiment or sweep files into the current "
                       "key layout", description=__doc__.splitlines()[0])
    p.add_argument("files", type=Path, nargs="+", metavar="FILE.toml",
                   help="experiment or sweep files, rewritten in place")
    p.add_argument("--dry-run", action="store_true", help="print the changes, write nothing")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from swarm_mj.config import read_toml
    from swarm_mj.config.migrate import migrate_text

    for path in args.files:
        read_toml(path, "an experiment or sweep TOML file")  # a clear error if it is not
        new, changes = migrate_text(path.read_text(encoding="utf-8"), str(path))
        for change in changes:
            print(f"{path}: {change}")
        if not changes:
            print(f"{path}: already in the current layout")
        elif not args.dry_run:
            path.write_text(new, encoding="utf-8")
    return 0
