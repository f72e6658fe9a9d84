"""``DIR/candidates.csv``: one row per candidate of the stored study (number, state,
values, objective(s), tie-break, successes and trials per scenario)."""

from __future__ import annotations

import csv
from pathlib import Path


def write_candidates(ost, study_or_manifest, out: Path) -> Path:
    """``DIR/candidates.csv`` from the stored study."""
    manifest = study_or_manifest if isinstance(study_or_manifest, dict) else \
        study_or_manifest.manifest()
    keys = [p["key"] for p in manifest["space"]]
    objs = [o["text"] for o in manifest["objectives"]]
    path = Path(out) / "candidates.csv"
    tmp = path.with_name(".candidates.csv.tmp")
    with open(tmp, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["candidate", "state", *keys, *objs, "tiebreak", "successes", "trials"])
        for t in ost.get_trials(deepcopy=False):
            values = t.values or [None] * len(objs)
            w.writerow([t.number, t.state.name.lower(), *(t.params.get(k, "") for k in keys),
                        *values, t.user_attrs.get("tiebreak"),
                        "/".join(map(str, t.user_attrs.get("successes", []))),
                        "/".join(map(str, t.user_attrs.get("trials", [])))])
    tmp.replace(path)
    return path
