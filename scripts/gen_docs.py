"""The manual's generated reference pages, written at build time by mkdocs-gen-files.

``mkdocs build`` runs this file (``mkdocs.yml``: ``plugins: gen-files: scripts``); every page
it writes exists only in the built site, never in the repository, so none can drift from the
code. Run it alone (``python scripts/gen_docs.py OUT_DIR``) to see the pages as files.

Pages: ``reference/keys.md`` (:func:`swarm_mj.config.reference.key_reference_markdown`),
``reference/cli.md`` (the argparse parser of :mod:`swarm_mj.cli`), ``reference/metrics.md``
(:class:`swarm_mj.sim.metrics.TrialMetrics` and the campaign tables of
:mod:`swarm_mj.campaign.store`, documented in ``scripts/docs_fields.py``) and
``reference/genome.md`` (the grammar in :mod:`swarm_mj.growth.expr` and the table keys of
:mod:`swarm_mj.growth.genome`).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))
if str(ROOT / "scripts") not in sys.path:
    sys.path.insert(0, str(ROOT / "scripts"))


def keys_page() -> str:
    from swarm_mj.config.reference import key_reference_markdown

    return key_reference_markdown() + "\n"


def _subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for action in parser._actions:  # argparse keeps its sub-commands here, nowhere public
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def _option_row(action: argparse.Action) -> str:
    names = ", ".join(f"`{s}`" for s in action.option_strings) or f"`{action.dest}`"
    if action.choices:
        value = " \\| ".join(f"`{c}`" for c in action.choices)
    elif action.nargs == 0:
        value = "(flag)"
    else:
        value = f"`{action.metavar or action.dest.upper()}`"
    default = action.default
    shown = "" if default in (None, False, argparse.SUPPRESS) or action.nargs == 0 \
        else f"`{default}`"
    text = (action.help or "").replace("|", "\\|").replace("\n", " ")
    if "%(default)" in text:
        text = text.replace("%(default)s", str(default))
    return f"| {names} | {value} | {shown} | {text} |"


def cli_page() -> str:
    os.environ["COLUMNS"] = "88"  # argparse wraps --help to the terminal's width
    from swarm_mj.cli import COMMANDS, build_parser

    parser = build_parser()
    subs = _subparsers(parser)
    lines = ["# Command line", "",
             "Every `swarm-mj` command and option, generated from the argparse parser of "
             "`swarm_mj/cli.py` and `swarm_mj/commands/*.py`. Bad input gives one line "
             "and exit code 2; a failed run one line and exit code 1.", "",
             "| command | what it does |", "|---|---|"]
    lines += [f"| [`{n}`](#{n}) | {COMMANDS[n]} |" for n in subs]
    lines.append("")
    for name, sub in subs.items():
        lines += [f"## `{name}` {{#{name}}}", "", COMMANDS[name] + ".", "",
                  "| option | value | default | meaning |", "|---|---|---|---|"]
        lines += [_option_row(a) for a in sub._actions if a.dest != "help"]
        lines += ["", f"`swarm-mj {name} --help` prints:", "", "```text",
                  sub.format_help().rstrip(), "```", ""]
    return "\n".join(lines)


def metrics_page() -> str:
    from docs_fields import CAMPAIGN_COLUMNS, METRICS_FIELDS, SHAPE_FIELDS, TRAVEL_FIELDS

    from swarm_mj.campaign.store import LEADING, TRAILING
    from swarm_mj.sim.metrics import TrialMetrics

    missing = [f.name for f in dataclasses.fields(TrialMetrics)
               if f.name not in METRICS_FIELDS and f.name not in ("faults", "travel", "extra")]
    missing += [c for c in (*LEADING, *TRAILING) if c not in CAMPAIGN_COLUMNS]
    if missing:  # a field the code writes and this page does not explain: a failed build
        raise SystemExit(f"scripts/docs_fields.py: undocumented fields {missing}")
    lines = ["# Result fields", "",
             "Every field of a run's `metrics.json` "
             "(`swarm_mj.sim.metrics.TrialMetrics.as_dict`) and of a campaign's "
             "`results.parquet` / `results.csv` (`swarm_mj.campaign.store`). Times are "
             "simulated seconds unless the name says wall; lengths in metres. The page "
             "build fails when the code has a field that `scripts/docs_fields.py` does "
             "not explain; `tests/test_docs.py` checks the fields of real runs.", "",
             "## metrics.json", "", "| field | type | meaning |", "|---|---|---|"]
    lines += [f"| `{k}` | {t} | {d} |" for k, (t, d) in METRICS_FIELDS.items()]
    lines += ["", "### `shape`", "", "| field | type | meaning |", "|---|---|---|"]
    lines += [f"| `shape.{k}` | {t} | {d} |" for k, (t, d) in SHAPE_FIELDS.items()]
    lines += ["", "### Travel (experiments with `[locomotion]`)", "",
              "Written at the top level of `metrics.json` when the experiment has a goal.", "",
              "| field | type | meaning |", "|---|---|---|"]
    lines += [f"| `{k}` | {t} | {d} |" for k, (t, d) in TRAVEL_FIELDS.items()]
    lines += ["", "## Campaign tables (`results.parquet`, `results.csv`)", "",
              "One row per trial of the sweep. Columns in this order: "
              + ", ".join(f"`{c}`" for c in LEADING)
              + ", then one column per grid key (its dotted name), then "
              + ", ".join(f"`{c}`" for c in TRAILING)
              + ", then every further scalar of `metrics.json` (faults, travel, ...) and "
              "one level of its tables as `table.key` (e.g. `shape.body_extension`).", "",
              "| column | meaning |", "|---|---|"]
    lines += [f"| `{c}` | {CAMPAIGN_COLUMNS[c]} |" for c in (*LEADING, *TRAILING)]
    return "\n".join(lines) + "\n"


def genome_page() -> str:
    from swarm_mj.growth import expr, genome

    doc = expr.__doc__ or ""
    block = doc.split("::", 1)[1].split("\n\n", 2)[1]  # the literal block after "Grammar ..::"
    rest = doc.split("::", 1)[1].split("\n\n", 2)[2].split("\n\nThe parser")[0]
    presets = sorted(p.stem for p in genome.PRESET_DIR.glob("*.toml"))
    lines = ["# Genome grammar", "",
             "Generated from `swarm_mj/growth/expr.py` and `swarm_mj/growth/genome.py`; "
             "the guide with examples is [Write a genome](../how-to/genome.md), the protocol "
             "[Genomes and growth](../genome.md).", "",
             "## Tables and keys of a genome file", "",
             "| table | keys |", "|---|---|",
             f"| top level | {', '.join(f'`{k}`' for k in sorted(genome._TOP_KEYS))} |",
             f"| `[genome]` | {', '.join(f'`{k}`' for k in sorted(genome._GENOME_KEYS))} |",
             f"| `[[rule]]` | {', '.join(f'`{k}`' for k in sorted(genome._RULE_KEYS))} |",
             "", "## Expressions", "", "```text", _dedent(block), "```", "",
             " ".join(rest.split()), "",
             "Keywords: " + ", ".join(f"`{k}`" for k in sorted(expr.KEYWORDS)) + ".", "",
             "## Presets (`experiments/genomes/`)", "",
             ", ".join(f"`{p}`" for p in presets) + ".", ""]
    return "\n".join(lines)


def _dedent(text: str) -> str:
    import textwrap

    return textwrap.dedent(text).strip("\n")


PAGES = {"reference/keys.md": keys_page, "reference/cli.md": cli_page,
         "reference/metrics.md": metrics_page, "reference/genome.md": genome_page}


def write_all(open_file) -> None:
    for path, make in PAGES.items():
        with open_file(path, "w") as fh:
            fh.write(make())


if __name__ == "__main__" and len(sys.argv) == 2:
    out = Path(sys.argv[1])

    def _open(path, mode):
        (out / path).parent.mkdir(parents=True, exist_ok=True)
        return open(out / path, mode, encoding="utf-8")

    write_all(_open)
else:
    import mkdocs_gen_files

    write_all(mkdocs_gen_files.open)
    for path in PAGES:
        mkdocs_gen_files.set_edit_path(path, "scripts/gen_docs.py")
