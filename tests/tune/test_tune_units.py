"""Objectives, spaces and --sensitivity on a fake executor (no simulation): fast checks of
the arithmetic around the trials."""

import math
from pathlib import Path

import pytest

from swarm_mj.errors import UserError
from swarm_mj.tune.objective import metric, parse_objective
from swarm_mj.tune.space import parse_space

TINY = Path(__file__).parent / "tiny.toml"


def row(ok=True, completed=True, phenotype="match", t=5.0, ext=0.5, sim=10.0):
    return {"status": "ok" if ok else "error", "completed": completed, "phenotype": phenotype,
            "t_complete_s": t, "sim_time_s": sim, "shape.body_extension": ext}


def test_metrics_and_expressions():
    rows = [row(t=4.0), row(t=6.0), row(completed=False, phenotype="partial", t=None, sim=30.0)]
    assert metric(rows, "success_rate") == pytest.approx(2 / 3)
    assert metric(rows, "match_rate") == pytest.approx(2 / 3)
    # a trial that never completed counts as its stop time
    assert metric(rows, "t_complete_s.median") == 6.0
    assert metric(rows, "t_complete_s.max") == 30.0
    obj = parse_objective("s.toml", "w", "success_rate - 0.01 * t_complete_s.median",
                          "maximize", "worst")
    assert obj.value([rows]) == pytest.approx(2 / 3 - 0.06)
    assert obj.value([rows, [row(t=1.0)]]) == pytest.approx(2 / 3 - 0.06)  # the worst
    dist = parse_objective("s.toml", "w", "abs(t_complete_s.median - 10) + max(1, 2)",
                           "minimize", "worst")
    assert dist.value([rows]) == 6.0
    assert math.isnan(metric([row(ok=False)], "shape.body_extension.median"))
    with pytest.raises(UserError, match="numbers, metrics"):
        parse_objective("s.toml", "w", "success_rate ** 2", "maximize", "worst")


def test_space_conditional_and_levels():
    space = parse_space("s.toml", {
        "motion.springs": {"choices": ["gamma", "delta"]},
        "motion.k_bend": {"low": 0.0, "high": 1.0, "when": {"motion.springs": "delta"}},
        "motion.L_att": {"low": 0.08, "high": 0.32, "log": True},
        "world.n_robots": {"low": 10, "high": 30, "step": 2}})
    assert [p.kind for p in space] == ["choice", "float", "float", "int"]
    assert not space[1].active({"motion.springs": "gamma"})
    assert space[2].levels() == pytest.approx([0.08, 0.16, 0.32])
    assert space[3].levels() == [10, 20, 30]
    with pytest.raises(UserError, match="an earlier"):
        parse_space("s.toml", {"motion.k_bend": {"low": 0.0, "high": 1.0,
                                                 "when": {"motion.springs": "delta"}}})


class FakeExecutor:
    """Records whose success depends on motion.k_att (> 0.7) and whose time is k_att * 10."""

    workers = 2
    warnings: list = []

    def run(self, tasks):
        for t in tasks:
            k = t.values.get("motion.k_att", 0.6)
            good = k > 0.7
            yield {"trial_id": t.trial_id, "point": t.point, "seed": t.seed, "status": "ok",
                   "error": None, "metrics": {"completed": good, "phenotype": "match",
                                              "t_complete_s": 10 * k, "sim_time_s": 3.0}}


def test_sensitivity_names_the_key_that_moves_the_objective(tmp_path):
    from swarm_mj.tune.sensitivity import run_sensitivity
    from swarm_mj.tune.spec import load_study

    study = load_study(TINY)
    page = run_sensitivity(study, tmp_path, FakeExecutor(), quiet=True).read_text()
    table = [line for line in page.splitlines() if line.startswith("| motion.")]
    assert table[0].startswith("| motion.k_att |") and table[0].endswith("| 1 |"), page
    assert table[1].startswith("| motion.search |") and table[1].endswith("| 0 |"), page
    assert (tmp_path / "sensitivity.csv").exists() and (tmp_path / "sensitivity.png").exists()


def test_a_candidate_evaluated_twice_runs_its_trials_once(tmp_path):
    from swarm_mj.tune.evaluate import evaluate
    from swarm_mj.tune.spec import load_study

    study = load_study(TINY)
    values = {"motion.k_att": 0.9, "motion.search": "beta"}
    first = evaluate(study, [(0, values), (1, dict(values))], study.seeds, tmp_path,
                     FakeExecutor())
    assert (first.ran, first.reused) == (2, 0)  # 2 seeds, the second candidate shares them
    again = evaluate(study, [(5, values)], study.seeds, tmp_path, FakeExecutor())
    assert (again.ran, again.reused) == (0, 2)
    assert [r["trial_id"] for r in again.rows[5][0]] == [r["trial_id"] for r in first.rows[0][0]]


def test_every_shipped_study_is_accepted_with_and_without_quick():
    from swarm_mj.tune.spec import load_study

    folder = Path(__file__).parents[2] / "experiments" / "studies"
    studies = [p for p in sorted(folder.glob("*.toml")) if "[tune]" in p.read_text()]
    assert len(studies) == 5
    for path in studies:
        for quick in (False, True):
            study = load_study(path, quick=quick)
            assert study.validate_seeds and not set(study.seeds) & set(study.validate_seeds)


@pytest.mark.parametrize("sampler", ["tpe", "random", "cmaes"])
def test_a_candidate_cut_short_while_asked_resumes_to_the_uninterrupted_study(tmp_path,
                                                                             sampler):
    """A kill between a candidate's creation in study.db and its last key: resumed, it gets
    the values the uninterrupted study gives it, and the study goes on the same."""
    import dataclasses

    import optuna

    from swarm_mj.tune.candidates import write_candidates
    from swarm_mj.tune.loop import make_sampler, open_study, run_study
    from swarm_mj.tune.spec import load_study

    study = load_study(TINY)
    if sampler == "cmaes":  # CMA-ES: numbers only
        study = dataclasses.replace(study, space=study.space[:1], sampler=sampler)
    else:
        study = dataclasses.replace(study, sampler=sampler)
    for d in ("clean", "cut"):
        (tmp_path / d).mkdir()
    clean = run_study(study, tmp_path / "clean", FakeExecutor(), quiet=True)["study"]
    cut = open_study(study, tmp_path / "cut")
    run_study(dataclasses.replace(study, candidates=2), tmp_path / "cut", FakeExecutor(),
              quiet=True)
    cut.sampler = make_sampler(study, 2)
    trial = cut.ask()  # candidate 2 created, its first key asked, then "killed"
    cut.sampler = make_sampler(study, 2, 0)
    study.space[0].suggest(trial)
    assert cut.get_trials()[2].state == optuna.trial.TrialState.RUNNING
    resumed = run_study(study, tmp_path / "cut", FakeExecutor(), quiet=True)["study"]
    assert [t.params for t in resumed.get_trials()] == [t.params for t in clean.get_trials()]
    for ost, d in ((clean, "clean"), (resumed, "cut")):
        write_candidates(ost, study, tmp_path / d)
    assert (tmp_path / "cut" / "candidates.csv").read_text() == \
        (tmp_path / "clean" / "candidates.csv").read_text()
