"""The ``swarm-mj`` command line.

Each sub-command lives in ``swarm_mj.commands.<name>`` and provides
``register(subparsers)`` (adds its parser and sets ``func``); heavy imports
(MuJoCo, rerun) happen inside the command, not here, so ``swarm-mj grow`` starts fast.
A :class:`~swarm_mj.errors.UserError` becomes one line on stderr and exit code 2,
a :class:`~swarm_mj.errors.RunError` one line and exit code 1.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from swarm_mj.errors import RunError, UserError

COMMANDS = ("grow", "model", "run", "bench")


class _OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line: ``swarm-mj grow: error: ...``."""

    def error(self, message: str):  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _OneLineParser(prog="swarm-mj", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_OneLineParser)
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"swarm_mj.commands.{name}")
        except ModuleNotFoundError as err:
            if err.name == f"swarm_mj.commands.{name}":
                continue  # command not built yet
            raise
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        rc = args.func(args)
    except UserError as err:
        print(f"swarm-mj {args.command}: error: {err}", file=sys.stderr)
        return 2
    except RunError as err:
        print(f"swarm-mj {args.command}: run failed: {err}", file=sys.stderr)
        return 1
    return int(rc or 0)


if __name__ == "__main__":
    sys.exit(main())
