"""Bad study files: each gets one line naming the file, the key, what was found and what
was expected, and exit code 2; nothing runs."""

from pathlib import Path

import pytest

from swarm_mj.cli import main

ROOT = Path(__file__).parents[2]
FIG5 = (ROOT / "experiments" / "fig5_creature.toml").as_posix()

STUDY = f"""\
[tune]
base = "{FIG5}"
seeds = "0-1"
validate_seeds = "100"
candidates = 2
sampler = "tpe"
[tune.space]
"motion.k_att" = {{ low = 0.3, high = 1.2 }}
"motion.search" = {{ choices = ["alpha", "beta"] }}
[tune.objective]
maximize = "success_rate"
then_minimize = "t_complete_s.median"
"""

#: (replace this, by this) -> a piece of the one line the user reads.
CASES = [
    (('"motion.k_att" =', '"motion.k_atx" ='),
     "tune.space: found the key 'motion.k_atx', expected a dotted experiment key"),
    (("low = 0.3", "low = -0.5"),
     "tune.space.'motion.k_att'.low: found -0.5, outside motion.k_att's bounds, expected a "
     "value in [0, inf]"),
    (('"motion.k_att" = { low = 0.3, high = 1.2 }', '"medium.loss" = { low = 0.1, high = 1.5 }'),
     "found 1.5, outside medium.loss's bounds, expected a value in [0, 0.99]"),
    (('["alpha", "beta"]', '["alpha", "gamma"]'), "found 'gamma', expected one of 'alpha', 'beta'"),
    (('maximize = "success_rate"', 'maximize = "sucess_rate"'),
     "tune.objective.maximize: found the metric 'sucess_rate' (did you mean 'success_rate'?)"),
    (('then_minimize = "t_complete_s.median"', 'then_minimize = "t_complete_s.mode"'),
     "found the metric 't_complete_s.mode'"),
    (('"motion.k_att" = { low = 0.3, high = 1.2 }\n"motion.search" = { choices = ["alpha", '
      '"beta"] }\n', ''), "tune.space: found an empty space"),
    (('sampler = "tpe"', 'sampler = "tpee"'),
     "tune.sampler: found 'tpee', expected one of tpe, cmaes, random (did you mean 'tpe'?)"),
    (('candidates = 2', 'candidate = 2'), "tune.candidate: found an unknown key"),
    (('validate_seeds = "100"', 'validate_seeds = "1-3"'),
     "tune.validate_seeds: found seeds also in tune.seeds"),
    (('sampler = "tpe"', 'sampler = "cmaes"'), None),  # cmaes with a Pareto front
    (('[tune.objective]', 'sampler_seed = 1\n[tune.objective]'), None),  # in [tune.space]
    (('low = 0.3, high = 1.2', 'low = 1.3, high = 1.2'), "found low 1.3 >= high 1.2"),
    (('maximize = "success_rate"', 'maximize = "success_rate + __import__"'),
     "found the metric '__import__'"),
]


@pytest.mark.parametrize(("change", "want"), CASES, ids=[c[0][1][:24] for c in CASES])
def test_bad_study_file_is_one_line_and_exit_2(tmp_path, capsys, change, want):
    text = STUDY.replace(*change)
    if want is None and "cmaes" in change[1]:
        text = text.replace('maximize = "success_rate"\nthen_minimize = "t_complete_s.median"',
                            'pareto = [{ maximize = "success_rate" }, '
                            '{ minimize = "t_complete_s.median" }]')
        want = "tune.sampler: found 'cmaes' with several objectives, expected tpe or random"
    elif want is None:  # a study setting written under [tune.space] (as in the sketch)
        text = STUDY.replace('"motion.search"', 'sampler_seed = 1\n"motion.search"')
        want = "tune.space.sampler_seed: found a study setting inside [tune.space]"
    assert text != STUDY
    path = tmp_path / "study.toml"
    path.write_text(text)
    rc = main(["tune", str(path), "--out", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err
    assert rc == 2, err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert err.startswith(f"swarm-mj tune: error: {path}: "), err
    assert want in err, err
    assert not (tmp_path / "out" / "study.db").exists()


def test_a_folder_of_another_study_is_refused(tmp_path, capsys):
    """A changed study resumed into the folder of another is one line, exit 2."""
    from swarm_mj.tune.loop import open_study
    from swarm_mj.tune.spec import load_study

    path = tmp_path / "study.toml"
    path.write_text(STUDY)
    open_study(load_study(path), tmp_path)
    path.write_text(STUDY.replace("high = 1.2", "high = 1.1"))
    rc = main(["tune", str(path), "--out", str(tmp_path), "--quiet"])
    err = capsys.readouterr().err
    assert rc == 2 and "which holds another study" in err and err.count("\n") == 1, err
