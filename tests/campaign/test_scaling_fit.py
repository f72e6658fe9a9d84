"""Power-law fits of times against structure size, and the report's Scaling section."""

import json
import math
import subprocess
import sys
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

from swarm_mj.campaign.report import build_report
from swarm_mj.campaign.scaling import fit_power_law, point_structures
from swarm_mj.campaign.spec import load_sweep
from swarm_mj.campaign.store import write_tables

ROOT = Path(__file__).parents[2]


def test_an_exact_power_law_is_recovered_with_a_zero_width_interval():
    n = [9, 19, 37, 73]
    fit = fit_power_law(n, [2.0 * x**1.5 for x in n])
    assert fit.exponent == pytest.approx(1.5, abs=1e-12)
    assert fit.prefactor == pytest.approx(2.0, rel=1e-12)
    assert fit.high - fit.low == pytest.approx(0.0, abs=1e-6)
    assert (fit.trials, fit.sizes) == (4, 4)


def test_the_interval_is_the_t_interval_of_the_slope():
    # hand computation: x = log(1, e, e^2) twice, y = x + (+-0.1 alternating)
    x = np.log([1.0, math.e, math.e**2] * 2)
    noise = np.array([0.1, -0.1, 0.1, -0.1, 0.1, -0.1])
    fit = fit_power_law(np.exp(x), np.exp(x + noise))
    # slope = 1 + sum((x - xm) noise) / sxx with xm = 1, sxx = 4; the residuals' squares
    # over 4 degrees of freedom give the slope's standard error
    xm = x.mean()
    slope = ((x - xm) * (noise - noise.mean())).sum() / ((x - xm) ** 2).sum() + 1.0
    assert fit.exponent == pytest.approx(slope, abs=1e-12)
    resid = (x + noise) - ((x + noise).mean() + slope * (x - xm))
    se = math.sqrt((resid**2).sum() / 4 / ((x - xm) ** 2).sum())
    assert fit.high - fit.exponent == pytest.approx(2.776445 * se, rel=1e-5)  # t(0.975, 4)


def test_noisy_seeds_give_an_interval_that_holds_the_true_exponent():
    rng = np.random.default_rng(0)
    n = np.repeat([9, 19, 37, 73, 151], 20)
    t = 0.5 * n**1.2 * np.exp(rng.normal(0, 0.3, n.size))
    fit = fit_power_law(n, t)
    assert fit.low < 1.2 < fit.high
    assert 0.05 < fit.high - fit.low < 0.3


def test_fewer_than_three_sizes_or_no_positive_time_give_no_fit():
    assert fit_power_law([9, 9, 37, 37], [1, 2, 3, 4]) is None
    assert fit_power_law([9, 37, 73], [0.0, 0.0, 5.0]) is None


def test_the_scaling_sweep_sizes_are_its_documented_structures():
    manifest = load_sweep(ROOT / "experiments" / "sweeps" / "scaling.toml").manifest()
    got = [point_structures(manifest)[p["index"]] for p in manifest["points"]]
    assert got == [("chain", 9), ("chain", 19), ("chain", 37), ("chain", 73), ("chain", 100),
                   ("creature", 9), ("creature", 37), ("creature", 73), ("creature", 151)]


def sizes_folder(folder: Path, experiment: str, recorded: bool) -> Path:
    """A campaign over chains of 9, 19 and 37 robots, 4 seeds each (the fourth fails);
    ``recorded``: the trials carry ``genome`` and ``target_size``, as they do since they
    record them (else the results of an older store)."""
    sizes = [9, 19, 37]
    points = [{"index": i, "values": {"genome.params": {"xN": x}}, "experiment": experiment,
               "label": None} for i, x in enumerate(sizes)]
    rows = []
    for i, x in enumerate(sizes):
        for s in range(4):
            ok = s < 3  # the fourth seed fails and is left out of the fit
            t = 0.25 * x**2 * (1 + 0.05 * s) if ok else None
            rows.append({"trial_id": f"{i}{s}", "point": i, "seed": s, "status": "ok",
                         "error": None, "completed": ok,
                         "phenotype": "match" if ok else "partial", "t_complete_s": t,
                         "t_equilibrium_s": None if t is None else 2 * t, "sim_time_s": 9.0,
                         "wall_time_s": 1.0, "n_links": x - 1, "state_hash": "h",
                         "genome.params": json.dumps({"xN": x}),
                         **({"genome": "chain", "target_size": x} if recorded else {})})
    manifest = {"name": "sizes", "source": "s.toml", "description": "", "seeds": [0, 1, 2, 3],
                "overrides": [], "set": {}, "points": points,
                "dimensions": [{"keys": ["genome.params"],
                                "values": [[{"xN": x}] for x in sizes], "labels": None}]}
    (folder / "sweep.json").write_text(json.dumps(manifest))
    write_tables(rows, folder, ["genome.params"])
    return folder


#: t = 0.25 n^2 (1 + 0.05 s) for s = 0, 1, 2: the slope is 2 exactly (the seed factor is
#: the same at every size). By hand: residuals log(1.00, 1.05, 1.10) - 0.04803 at each
#: size, squares 0.004543 x 3 sizes / 7 dof = 0.001947; sxx = 3 x 1.0003 (log 9, 19, 37);
#: se = sqrt(0.001947 / 3.001) = 0.02547; t(0.975, 7) = 2.3646 -> half-width 0.060;
#: a = 0.25 x the geometric mean of (1, 1.05, 1.1) = 0.262
SIZES_FITS = ("| chain | t_complete_s | 9, 19, 37 | 9 | 2.00 (1.94 to 2.06) | 0.262 |",
              "| chain | t_equilibrium_s | 9, 19, 37 | 9 | 2.00 (1.94 to 2.06) | 0.525 |")


def test_a_campaign_over_sizes_gets_a_scaling_section_and_plot(tmp_path):
    """Results of an older store (no genome and target size in the trials): the sizes
    come from the points' experiment files."""
    exp = ROOT / "experiments" / "scaling_chain.toml"
    text = build_report(sizes_folder(tmp_path, str(exp), recorded=False)).read_text()
    assert "## Scaling" in text
    for line in SIZES_FITS:
        assert line in text
    image = iio.imread(tmp_path / "scaling.png")
    assert image.shape[1] > 800 and image[..., :3].std() > 10


def test_the_scaling_section_comes_from_the_results_alone_without_mujoco(tmp_path):
    """Trials that record their genome and target size: the report reads neither the
    experiment files (here long gone) nor the genomes, and imports no MuJoCo."""
    folder = sizes_folder(tmp_path, str(tmp_path / "gone.toml"), recorded=True)
    code = ("import sys\nfrom swarm_mj.cli import main\n"
            f"assert main(['report', {str(folder)!r}]) == 0\n"
            "assert 'mujoco' not in sys.modules, 'mujoco imported'\n")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    text = (folder / "report.md").read_text()
    assert "## Scaling" in text and "Not computed" not in text
    for line in SIZES_FITS:
        assert line in text


def test_a_campaign_that_does_not_vary_the_genome_has_no_scaling_section(tmp_path):
    manifest = {"name": "loss", "source": "s.toml", "description": "", "seeds": [0],
                "overrides": [], "set": {},
                "points": [{"index": 0, "values": {"medium.loss": 0.1},
                            "experiment": "missing.toml", "label": None}],
                "dimensions": [{"keys": ["medium.loss"], "values": [[0.1]], "labels": None}]}
    (tmp_path / "sweep.json").write_text(json.dumps(manifest))
    write_tables([{"trial_id": "a", "point": 0, "seed": 0, "status": "ok", "error": None,
                   "completed": True, "phenotype": "match", "t_complete_s": 3.0,
                   "t_equilibrium_s": 5.0, "sim_time_s": 7.0, "wall_time_s": 1.0,
                   "n_links": 8, "state_hash": "h", "medium.loss": 0.1}],
                 tmp_path, ["medium.loss"])
    assert "Scaling" not in build_report(tmp_path).read_text()
