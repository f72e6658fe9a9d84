"""Config keys as dataclass fields: each section of an experiment file is a frozen dataclass
(:mod:`swarm_mj.config.sections`) whose fields are made by :func:`key`, and each field
carries its :class:`Key` (type, default, bounds, choices, unit, doc and the keys it needs).

Validation (:mod:`swarm_mj.config`), its error messages, the key reference
(:mod:`swarm_mj.config.reference`) and ``config.json`` all read these fields; nothing
about a key is written twice.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

#: The default of a key that has none: the file must set it.
REQUIRED: Any = object()

#: Units a file may be written in, with the factor to SI applied once when the file is read:
#: unit -> (the SI unit the dataclass holds, factor).
TO_SI: dict[str, tuple[str, float]] = {"deg": ("rad", math.pi / 180.0)}


@dataclass(frozen=True)
class Need:
    """A key's dependency: the key does something only while ``other op value`` holds
    (``op`` one of ``"=="``, ``">"``, ``"set"`` for a non-empty list). A file that sets the
    key away from its default while the condition fails is refused, naming both keys."""

    other: str  # dotted key, e.g. "motion.unfold"
    op: str
    value: Any = None

    def holds(self, other_value: Any) -> bool:
        if self.op == "==":
            return other_value == self.value
        if self.op == ">":
            return other_value > self.value
        if self.op == "set":
            return bool(other_value)
        raise AssertionError(self.op)

    def describe(self) -> str:
        """``"motion.unfold = true"``, ``"motion.k_bend > 0"``, ``"locomotion.goal set"``."""
        if self.op == "set":
            return f"{self.other} set"
        sign = "=" if self.op == "==" else self.op
        return f"{self.other} {sign} {show(self.value)}"


@dataclass(frozen=True)
class Key:
    """One config key: its type, default (:data:`REQUIRED` if none) and allowed values.

    ``kind`` is one of ``float``, ``int``, ``bool``, ``str``, ``pair`` (``[x, y]`` or
    ``[]``), ``params`` (a table of integers), ``obstacles``, ``items``, ``goals``.
    ``unit`` is the unit the file is written in (``"deg"`` is converted to radians when the
    file is read, :data:`TO_SI`); ``needs`` the conditions under which the key does anything.
    """

    kind: str
    default: Any
    low: float | None = None  # inclusive lower bound for numbers
    high: float | None = None  # inclusive upper bound for numbers
    choices: tuple[str, ...] | None = None
    doc: str = ""
    unit: str = ""
    needs: tuple[Need, ...] = ()

    def to_si(self, value: Any) -> Any:
        """``value`` as written in the file -> the value the section's dataclass holds."""
        if self.unit in TO_SI:
            return value * TO_SI[self.unit][1]
        return value


def _kind_of(default: Any) -> str:
    for kind, types in (("bool", bool), ("int", int), ("float", float), ("str", str),
                        ("params", dict)):
        if isinstance(default, types):
            return kind
    raise TypeError(f"give the kind of a key whose default is {default!r}")


def key(default: Any, doc: str, *, kind: str | None = None, low: float | None = None,
        high: float | None = None, choices: tuple[str, ...] | None = None, unit: str = "",
        needs: tuple[Need, ...] = ()) -> Any:
    """A dataclass field that is a config key (:class:`Key`); ``kind`` defaults to the
    default's type."""
    spec = Key(kind or _kind_of(default), default, low, high, choices, doc, unit, needs)
    meta = {"key": spec}
    if default is REQUIRED:
        return dataclasses.field(metadata=meta)
    if isinstance(default, dict):
        return dataclasses.field(default_factory=lambda: dict(default), metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def keys_of(section_class: type) -> dict[str, Key]:
    """The :class:`Key` of every field of a section's dataclass, in field order."""
    return {f.name: f.metadata["key"] for f in dataclasses.fields(section_class)
            if "key" in f.metadata}


def values_of(section: Any) -> dict[str, Any]:
    """A section dataclass's field values by name (shallow: no copies)."""
    return {f.name: getattr(section, f.name) for f in dataclasses.fields(section)}


def show(value: Any) -> str:
    """A value as a file would write it: ``true``, ``0.5``, ``"outward"``, ``[1, 2]``."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, (tuple, list)):
        return "[" + ", ".join(show(v) for v in value) + "]"
    return str(value)
