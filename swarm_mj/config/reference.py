"""The key reference: every experiment key as Markdown, generated from the sections'
dataclasses (:mod:`swarm_mj.config.sections`).

The manual's *Reference > Experiment keys* page is this function's output at build time;
nothing hand-copied can drift from the code.
"""

from __future__ import annotations

from swarm_mj.config.schema import MOVED, REMOVED, REQUIRED, SCHEMA, Key
from swarm_mj.config.sections import SECTIONS


def _default(spec: Key) -> str:
    if spec.default is REQUIRED:
        return "*required*"
    value = spec.default
    if isinstance(value, bool):
        return "`true`" if value else "`false`"
    if isinstance(value, (tuple, list)):
        return "`[" + ", ".join(f"{v:g}" if isinstance(v, float) else repr(v)
                                for v in value) + "]`"
    if isinstance(value, str):
        return f'`"{value}"`'
    if isinstance(value, dict):
        return "`{}`"
    return f"`{value:g}`" if isinstance(value, float) else f"`{value}`"


def _allowed(spec: Key) -> str:
    if spec.choices:
        return ", ".join(f'`"{c}"`' for c in spec.choices)
    lo, hi = spec.low, spec.high
    if lo is None and hi is None:
        return ""
    if hi is None:
        return f">= {lo:g}"
    return f"{lo:g} to {hi:g}"


def _unit(spec: Key) -> str:
    if spec.unit == "deg":
        return "degrees (held in rad)"
    return spec.unit


def key_reference_markdown() -> str:
    """Markdown: one table per section (its dataclass's doc first), a row per key (key,
    type, default, allowed values, unit, meaning and the keys it needs), then the keys
    that moved or were removed."""
    lines = ["# Experiment keys", "",
             "Every key of an experiment file, generated from the code "
             "(`swarm_mj.config.sections`). Units are SI (metres, seconds, radians) unless "
             "the unit column says otherwise. A key whose *needs* do not hold does "
             "nothing, so setting it away from its default is an error.", ""]
    for section, keys in SCHEMA.items():
        doc = (SECTIONS[section].__doc__ or "").strip().replace("\n", " ")
        lines += [f"## [{section}]", "", " ".join(doc.split()), "",
                  "| key | type | default | allowed | unit | meaning | needs |",
                  "|---|---|---|---|---|---|---|"]
        for name, spec in keys.items():
            text = spec.doc.replace("|", "\\|")
            needs = "; ".join(f"`{n.describe()}`" for n in spec.needs)
            lines.append(f"| `{name}` | {spec.kind} | {_default(spec)} | {_allowed(spec)} "
                         f"| {_unit(spec)} | {text} | {needs} |")
        lines.append("")
    lines += ["## [controller]", "",
              "A controller plugin in place of the paper's springs and search (the "
              "[controllers](../controllers.md) page): `class` (str, `\"package.module:Name\"`) "
              "names the class; every other key of the section is one of the fields of "
              "its frozen `Name.Params` dataclass, validated against their types. With a "
              "`class`, `[genome]` may be left out (the plugin runs alone).", ""]
    lines += ["## Keys that moved or were removed", "",
              "A file that sets one is refused in one line saying so; "
              "`swarm-mj migrate FILE.toml` rewrites it.", "",
              "| key | now |", "|---|---|"]
    lines += [f"| `{old}` | moved to `{new}` |" for old, new in MOVED.items()]
    lines += [f"| `{old}` | removed ({why}) |" for old, why in REMOVED.items()]
    lines.append("")
    return "\n".join(lines)
