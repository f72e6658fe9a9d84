"""The keys of an experiment file, derived from the sections' dataclasses
(:mod:`swarm_mj.config.sections`): :data:`SCHEMA` maps each section to its keys'
:class:`~swarm_mj.config.fields.Key`; :data:`REMOVED` and :data:`MOVED` name the keys of
earlier layouts, so that a file that sets one is told what happened to it.
"""

from __future__ import annotations

from swarm_mj.config.fields import REQUIRED, Key, keys_of
from swarm_mj.config.sections import SECTIONS

#: Section -> key -> its :class:`Key`, in file order.
SCHEMA: dict[str, dict[str, Key]] = {name: keys_of(cls) for name, cls in SECTIONS.items()}

#: Keys that were removed, dotted -> why: a file that sets one is told so, not "unknown key".
REMOVED: dict[str, str] = {
    "motion.branch_side": "measured no better: docs/settling.md",
    "motion.connection_memory": "measured worse: docs/settling.md",
    "motion.recruit_cone": "measured no better: docs/settling.md",
    "motion.recruit_patience": "measured no better: docs/settling.md",
    "motion.structure_L_rep": "measured no better: docs/settling.md",
}

#: Values of a ``choices`` key that were removed, (dotted key, value) -> why.
REMOVED_CHOICES: dict[tuple[str, str], str] = {
    ("motion.home", "body"): "measured worse: docs/settling.md",
}

#: Keys that moved, old dotted key -> new dotted key (``swarm-mj migrate`` rewrites them).
MOVED: dict[str, str] = {
    "motion.recruit_order": "recruit.order",
    "motion.recruit_no_cross": "recruit.no_cross",
    "motion.call_drift": "recruit.call_drift",
    "motion.call_guidance": "recruit.call_guidance",
}

__all__ = ["MOVED", "REMOVED", "REMOVED_CHOICES", "REQUIRED", "SCHEMA", "Key"]
