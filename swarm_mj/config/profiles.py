"""Named profiles: bundles of experiment keys that an experiment selects in one line
(``[experiment] profile = "settling"``).

A profile is expanded before validation: each of its keys is set where neither the
experiment file nor an override (``--set``, a sweep's grid) sets it, so every key stays
overridable on its own. The trial's identity (``campaign/identity.py``) hashes the expanded
keys, not the profile's name.

- ``settling``: the options that let large chains come to rest straight
  (``docs/settling.md``; ``experiments/scaling_chain.toml``): springs between every pair
  within D that fade to zero over the last 10 cm, structure robots that ignore free
  robots' springs and only repel each other, bending of chains, and recruiters that do not
  ask for a link across a link they see (chains of 100: crossings in 10 of 20 seeds
  without it).
- ``settling-large``: the settling springs and bending for creatures in large flocks
  (``experiments/scaling_creature.toml``): searching robots head for the recruiters, a
  recruiter asks the free robot furthest out first, springs do not push into contacts,
  and once nobody recruits the structure unfolds and for 300 s straightens (151 robots:
  median body extension 0.32 -> 0.48 over seeds 0-19).
"""

from __future__ import annotations

from typing import Any

_SPRINGS = {
    "motion.spring_range": True,
    "motion.cutoff_band": 0.1,
    "motion.structure_ignores_free": True,
    "motion.structure_repulsion_only": True,
    "motion.k_bend": 2.0,
}

#: Profile name -> {dotted key: value}.
PROFILES: dict[str, dict[str, Any]] = {
    "settling": {**_SPRINGS, "recruit.no_cross": True},
    "settling-large": {**_SPRINGS, "motion.home": "recruiters",
                       "recruit.order": "outward", "motion.contact_stop": 0.015,
                       "motion.unfold": True, "motion.unfold_straighten": 300.0},
}


def expand_profile(data: dict) -> dict:
    """``data`` (the nested dict of an experiment, overrides applied) with the keys of its
    ``experiment.profile`` set where ``data`` does not set them; ``data`` is not changed.
    An unknown profile is left to validation (a one-line error naming the choices)."""
    experiment = data.get("experiment")
    name = experiment.get("profile", "") if isinstance(experiment, dict) else ""
    if not isinstance(name, str) or name not in PROFILES:
        return data
    out = {section: dict(keys) if isinstance(keys, dict) else keys
           for section, keys in data.items()}
    for dotted, value in PROFILES[name].items():
        section, key = dotted.split(".")
        table = out.setdefault(section, {})
        if isinstance(table, dict):
            table.setdefault(key, value)
    return out
