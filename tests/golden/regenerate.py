"""Regenerate the goldens (only after checking a change of results by hand):

    .venv/bin/python tests/golden/regenerate.py

- ``scenarios.json``: short fixed-seed runs of the paper's scenarios (metrics and the final
  ``state_hash``), compared by ``tests/test_scenarios.py``;
- ``fingerprint.json``: the output of ``swarm-mj fingerprint`` (one sha256 per fixed case of
  the whole state after every tick), compared by ``tests/test_portable.py`` with numpy's
  CPU-dispatched functions made to raise.

Both record the versions they depend on (:func:`swarm_mj.sim.versions`) and the
platform; :mod:`golden_check` refuses to compare hashes made with other versions.
"""

import json
import platform
from pathlib import Path

from swarm_mj.config import load_experiment
from swarm_mj.sim import run_trial

ROOT = Path(__file__).parents[2]
HERE = Path(__file__).parent
#: (experiment, seed, fidelity): seeds chosen among 0-19 for short runs.
CASES = [
    ("fig4_creature", 18, "planar"),
    ("fig5_creature", 14, "planar"),
    ("fig5h_chain9", 9, "planar"),
    ("fig5i_t3p6", 7, "planar"),
    ("fig5_creature", 10, "wheeled"),
    ("fig4_creature", 0, "wheeled"),
]


def run_case(name: str, seed: int, fidelity: str) -> dict:
    cfg = load_experiment(ROOT / "experiments" / f"{name}.toml", [f"world.fidelity={fidelity}"])
    m = run_trial(cfg, seed)
    keep = ("experiment", "seed", "fidelity", "completed", "phenotype", "t_complete_s",
            "t_equilibrium_s", "sim_time_s", "links", "state_hash")
    return {k: m[k] for k in keep}


def provenance() -> dict:
    """What a golden hash depends on: the machine's architecture and the versions."""
    from swarm_mj.sim import versions

    return {"machine": platform.machine(), "platform": platform.platform(),
            "versions": versions()}


def main() -> None:
    out = {**provenance(), "cases": [run_case(*case) for case in CASES]}
    path = HERE / "scenarios.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {path}")

    from swarm_mj.commands.fingerprint import CASES as FP_CASES
    from swarm_mj.commands.fingerprint import run_case as fingerprint_case

    rows = [list(fingerprint_case(c)) for c in FP_CASES]
    path = HERE / "fingerprint.json"
    path.write_text(json.dumps({**provenance(), "cases": rows}, indent=1) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
