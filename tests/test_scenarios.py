"""The paper's four scenarios, end to end: frozen fixed-seed regressions, and the
20-seed success-rate check (>= 19/20 planar, >= 18/20 in wheeled fidelity, for all four)."""

import json
import sys
from pathlib import Path

import pytest

from swarm_mj.campaign import load_sweep, make_executor, run_campaign

ROOT = Path(__file__).parents[1]
GOLDEN = json.loads((ROOT / "tests" / "golden" / "scenarios.json").read_text())

sys.path.insert(0, str(ROOT / "tests" / "golden"))
from golden_check import require_comparable  # noqa: E402
from regenerate import run_case  # noqa: E402


@pytest.mark.parametrize("case", GOLDEN["cases"],
                         ids=lambda c: f"{c['experiment']}-{c['fidelity']}-seed{c['seed']}")
def test_fixed_seed_regression(case):
    require_comparable(GOLDEN, "tests/golden/scenarios.json")
    got = run_case(case["experiment"], case["seed"], case["fidelity"])
    assert got["phenotype"] == "match" and got["completed"]
    assert got["links"] == case["links"]
    for key in ("t_complete_s", "t_equilibrium_s", "sim_time_s"):
        assert got[key] == case[key], key
    assert got["state_hash"] == case["state_hash"]  # bit-identical final state, any x86-64


@pytest.mark.parametrize(
    "experiment, fidelity, required",
    [("fig4_creature", "planar", 19), ("fig5_creature", "planar", 19),
     ("fig5h_chain9", "planar", 19), ("fig5i_t3p6", "planar", 19),
     ("fig4_creature", "wheeled", 18), ("fig5_creature", "wheeled", 18),
     ("fig5h_chain9", "wheeled", 18), ("fig5i_t3p6", "wheeled", 18)],
)
def test_twenty_seeds_succeed(tmp_path, experiment, fidelity, required):
    sweep = load_sweep(ROOT / "experiments" / f"{experiment}.toml",
                       [f"world.fidelity={fidelity}"], seeds=range(20))
    result = run_campaign(sweep, tmp_path, make_executor(2, None), quiet=True, report=False)
    summary = result.summaries[0]
    assert summary.errors == 0 and summary.trials == 20
    assert summary.successes >= required, summary
    assert all(r["sim_time_s"] <= 600.0 for r in result.rows)
