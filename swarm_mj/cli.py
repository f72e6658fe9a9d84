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

#: Sub-commands and their one-line help (shown by ``swarm-mj --help``).
COMMANDS = {
    "grow": "grow a genome's structure on a static neighbour graph (no physics)",
    "model": "write the generated MuJoCo model (MJCF) of an arena with N robots",
    "run": "run one experiment trial end to end",
    "sweep": "run a campaign (a sweep file, or an experiment over seeds): results and report",
    "report": "rebuild a sweep's report (report.md and plots) from its results",
    "bench": "print performance figures",
    "fingerprint": "hash the full state of fixed cases every tick (the bit-identity check)",
    "view": "open a run's recording in rerun, or an experiment's scene in MuJoCo's viewer",
    "migrate": "rewrite experiment or sweep files of an earlier key layout into the current one",
    "tune": "search experiment keys for a goal (Optuna on campaigns), validated on held-out seeds",
}


class _OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line: ``swarm-mj grow: error: ...``."""

    def error(self, message: str):  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The full parser, or one in which only sub-command ``only`` has its module imported
    (``only=""``: none)."""
    parser = _OneLineParser(
        prog="swarm-mj", description="swarm_mj: morphogenetic engineering in a MuJoCo robot flock"
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_OneLineParser)
    for name in COMMANDS:
        if only is not None and name != only:
            sub.add_parser(name, help=COMMANDS[name])  # listed, not imported: fast start-up
            continue
        try:
            module = importlib.import_module(f"swarm_mj.commands.{name}")
        except ModuleNotFoundError as err:
            if err.name == f"swarm_mj.commands.{name}":
                continue  # command not built yet
            raise
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    first = next((a for a in argv if not a.startswith("-")), None)
    parser = build_parser(only=first if first in COMMANDS else "")
    args = parser.parse_args(argv)
    try:
        rc = args.func(args)
        sys.stdout.flush()  # a closed pipe shows here, inside the handlers, not at exit
    except UserError as err:
        print(f"swarm-mj {args.command}: error: {err}", file=sys.stderr)
        return 2
    except RunError as err:
        print(f"swarm-mj {args.command}: run failed: {err}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"swarm-mj {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # stdout closed early (`swarm-mj sweep ... | head`): not an error
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0  # as `swarm-mj grow` does: the reader had what it wanted
    return int(rc or 0)


if __name__ == "__main__":
    sys.exit(main())
