"""Rewrite an experiment or sweep file of an earlier key layout into the current one.

:func:`migrate_text` moves each key of :data:`~swarm_mj.config.schema.MOVED` to its new
section (an experiment's ``[motion] recruit_order = "outward"`` becomes ``[recruit]
order = "outward"``, with its comment), renames the dotted keys of a sweep
(``"motion.call_drift" = [0.0, 0.1]`` -> ``"recruit.call_drift" = ...``) and comments
out each key of :data:`~swarm_mj.config.schema.REMOVED`, saying why. Everything else,
comments and blank lines included, is kept as written.
"""

from __future__ import annotations

import re
import tomllib

from swarm_mj.config.schema import MOVED, REMOVED
from swarm_mj.errors import UserError

_HEADER = re.compile(r"^\s*\[([^\[\]]+)\]\s*(#.*)?$")
_KEY = re.compile(r"^(\s*)([A-Za-z0-9_]+)(\s*=.*)$")
_DOTTED = re.compile(r'^(\s*)("?)([A-Za-z0-9_]+\.[A-Za-z0-9_]+)("?)(\s*=.*)$')


def _single_line(source: str, number: int, line: str) -> None:
    """Refuse a moved key whose value runs over several lines (kept out of a text rewrite)."""
    try:
        tomllib.loads(line.strip())
    except tomllib.TOMLDecodeError:
        raise UserError(source, f"line {number}", "a moved key whose value spans lines",
                        "a one-line value (move it by hand)") from None


def migrate_text(text: str, source: str = "file") -> tuple[str, list[str]]:
    """The file's text in the current layout, and one line per change made."""
    lines = text.splitlines()
    out: list[str] = []
    changes: list[str] = []
    moved: dict[str, list[str]] = {}  # new section -> its key lines
    section = ""
    for number, line in enumerate(lines, 1):
        header = _HEADER.match(line)
        if header:
            section = header.group(1).strip()
            out.append(line)
            continue
        match = _KEY.match(line)
        dotted = f"{section}.{match.group(2)}" if match and section else ""
        if dotted in MOVED:
            _single_line(source, number, line)
            new_section, new_key = MOVED[dotted].split(".")
            moved.setdefault(new_section, []).append(
                f"{match.group(1)}{new_key}{match.group(3)}")
            changes.append(f"line {number}: {dotted} -> {MOVED[dotted]}")
            continue
        if dotted in REMOVED:
            out.append(f"# {line.strip()}  # removed: {REMOVED[dotted]}")
            changes.append(f"line {number}: {dotted} removed ({REMOVED[dotted]}), "
                           "commented out")
            continue
        match = _DOTTED.match(line)
        key = match.group(3) if match else ""
        if key in MOVED:  # a sweep's dotted key, quoted or bare
            out.append(f"{match.group(1)}{match.group(2)}{MOVED[key]}{match.group(4)}"
                       f"{match.group(5)}")
            changes.append(f"line {number}: {key} -> {MOVED[key]}")
            continue
        if key in REMOVED:
            out.append(f"# {line.strip()}  # removed: {REMOVED[key]}")
            changes.append(f"line {number}: {key} removed ({REMOVED[key]}), commented out")
            continue
        out.append(line)
    for new_section, key_lines in moved.items():
        out = _insert(out, new_section, key_lines)
    result = "\n".join(out) + ("\n" if text.endswith("\n") or not text else "")
    try:
        tomllib.loads(result)
    except tomllib.TOMLDecodeError as err:  # e.g. a [recruit] table written twice
        raise UserError(source, "", f"a rewrite that is not valid TOML ({err})",
                        "a file this command can rewrite (migrate it by hand)") from None
    return result, changes


def _insert(lines: list[str], section: str, key_lines: list[str]) -> list[str]:
    """``lines`` with ``key_lines`` at the end of table ``[section]`` (made after the
    ``[motion]`` table, or at the end, when the file has none)."""
    headers = [(i, m.group(1).strip()) for i, line in enumerate(lines)
               if (m := _HEADER.match(line))]
    names = [name for _, name in headers]
    anchor = section if section in names else "motion" if "motion" in names else None
    if anchor is None:
        return [*lines, "", f"[{section}]", *key_lines]
    start = next(i for i, name in headers if name == anchor)
    end = next((i for i, _ in headers if i > start), len(lines))
    while end > start + 1 and not lines[end - 1].strip():
        end -= 1  # before the blank lines that end the table
    block = key_lines if anchor == section else ["", f"[{section}]", *key_lines]
    return lines[:end] + block + lines[end:]
