"""The key reference: every experiment key as Markdown, generated from the schema.

The manual's *Reference > Experiment keys* page is this function's output at build time;
nothing hand-copied can drift from the code.
"""

from __future__ import annotations

from swarm_mj.config.schema import REQUIRED, SCHEMA, Key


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


def key_reference_markdown() -> str:
    """Markdown: one table per section, a row per key (key, type, default, allowed, doc)."""
    lines = ["# Experiment keys", "",
             "Every key of an experiment file, generated from the code "
             "(`swarm_mj.config`). Lengths in metres, times in seconds, angles in radians "
             "unless the row says otherwise.", ""]
    for section, keys in SCHEMA.items():
        lines += [f"## [{section}]", "", "| key | type | default | allowed | meaning |",
                  "|---|---|---|---|---|"]
        for name, spec in keys.items():
            doc = spec.doc.replace("|", "\\|")
            lines.append(f"| `{name}` | {spec.kind} | {_default(spec)} | {_allowed(spec)} "
                         f"| {doc} |")
        lines.append("")
    return "\n".join(lines)
