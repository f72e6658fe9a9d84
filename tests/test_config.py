"""Experiment files: every shipped file validates; every mistake is one precise error."""

from pathlib import Path

import pytest

from swarm_mj.config import apply_overrides, load_experiment, validate
from swarm_mj.errors import UserError

ROOT_EXPERIMENTS = Path(__file__).parents[1] / "experiments"

EXPERIMENTS = sorted(Path(__file__).parents[1].joinpath("experiments").glob("*.toml"))
BASE = {"genome": {"preset": "chain"}, "world": {"n_robots": 4}}


def test_the_paper_experiments_are_shipped_and_valid():
    names = {p.stem for p in EXPERIMENTS}
    assert {"fig4_creature", "fig5_creature", "fig5h_chain9", "fig5i_t3p6"} <= names
    for path in EXPERIMENTS:
        cfg = load_experiment(path)
        assert cfg.world.n_robots >= 9
        assert cfg.name == path.stem


def test_paper_parameters_at_psiswarm_scale():
    d = 0.108
    fig4 = load_experiment("experiments/fig4_creature.toml")
    assert fig4.medium.cutoff == pytest.approx(3.56 * d)
    assert fig4.motion.L_att == pytest.approx(1.8 * d)
    assert fig4.motion.L_rep == pytest.approx(5.4 * d)
    assert (fig4.motion.k_att, fig4.motion.k_rep) == (1.0, 0.5)
    assert (fig4.motion.search, fig4.motion.springs) == ("alpha", "gamma")
    fig5 = load_experiment("experiments/fig5_creature.toml")
    assert (fig5.medium.cutoff, fig5.motion.L_att, fig5.motion.L_rep) == (0.432, 0.11, 0.324)
    assert (fig5.motion.k_att, fig5.motion.k_rep) == (0.6, 0.42)
    assert fig5.world.arena_size == (1.70, 1.80)


def _error(data, source="exp.toml") -> str:
    with pytest.raises(UserError) as info:
        validate(data, source)
    return str(info.value)


@pytest.mark.parametrize(
    "patch, where, expected",
    [
        ({"world": {"n_robots": 4, "speed": 1}}, "world.speed", "one of"),
        ({"wrold": {}}, "wrold", "one of"),
        ({"world": {"n_robots": "4"}}, "world.n_robots", "an integer"),
        ({"world": {"n_robots": 0}}, "world.n_robots", "in [1"),
        ({"world": {"n_robots": 4, "fidelity": "toy"}}, "world.fidelity", "planar"),
        ({"motion": {"k_att": -1}}, "motion.k_att", ">= 0"),
        ({"world": {"n_robots": 4, "arena_size": [1]}}, "world.arena_size", "pair"),
        ({"genome": {"preset": "chain", "params": {"xN": 1.5}}}, "genome.params.xN", "integer"),
        ({"genome": {}}, "genome", "exactly one"),
        ({"world": {"n_robots": 4, "obstacles": [{"kind": "cone"}]}}, "world.obstacles[0].kind",
         "'box'"),
    ],
)
def test_each_mistake_names_file_key_found_and_expected(patch, where, expected):
    data = {**BASE, **patch}
    msg = _error(data)
    assert msg.startswith(f"exp.toml: {where}: found ")
    assert expected in msg
    assert "\n" not in msg


def test_missing_required_key():
    assert "world.n_robots" in _error({"genome": {"preset": "chain"}})


def test_set_overrides_by_dotted_path_and_are_validated():
    data = apply_overrides(BASE, ["motion.k_att=0.25", "motion.search=alpha",
                                  "world.arena_size=[2.0, 2.5]"])
    cfg = validate(data, "x.toml")
    assert cfg.motion.k_att == 0.25 and cfg.motion.search == "alpha"
    assert cfg.world.arena_size == (2.0, 2.5)
    with pytest.raises(UserError, match="motion.k_atx"):
        validate(apply_overrides(BASE, ["motion.k_atx=1"]), "x.toml")
    with pytest.raises(UserError, match="--set"):
        apply_overrides(BASE, ["motion.k_att"])


def test_bad_toml_and_missing_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[world\nn_robots = 3\n")
    with pytest.raises(UserError, match="bad.toml: found invalid TOML"):
        load_experiment(bad)
    with pytest.raises(UserError, match="no such file"):
        load_experiment(tmp_path / "missing.toml")
    latin1 = tmp_path / "latin1.toml"
    latin1.write_bytes("[experiment]\nname = 'caf\u00e9'\n".encode("latin-1"))
    with pytest.raises(UserError, match="latin1.toml: found bytes that are not UTF-8, "
                                        "expected a UTF-8 TOML file"):
        load_experiment(latin1)
    with pytest.raises(UserError, match="found an unreadable file"):
        load_experiment(tmp_path)  # a folder


def test_every_key_is_documented():
    """The manual's key reference is generated (swarm_mj.config.reference; tests/test_docs.py
    checks the built page against it): every key has its row and a meaning."""
    from swarm_mj.config import SCHEMA
    from swarm_mj.config.reference import key_reference_markdown

    doc = key_reference_markdown()
    for section, keys in SCHEMA.items():
        assert f"## [{section}]" in doc
        for key, spec in keys.items():
            assert f"| `{key}` |" in doc, f"{section}.{key} is not in the key reference"
            assert spec.doc, f"{section}.{key} has no doc"


def test_a_removed_key_or_value_is_refused_saying_so():
    from swarm_mj.config import SCHEMA
    from swarm_mj.config.reference import key_reference_markdown
    from swarm_mj.config.schema import REMOVED, REMOVED_CHOICES

    doc = key_reference_markdown()
    for dotted, why in REMOVED.items():
        section, key = dotted.split(".")
        assert key not in SCHEMA[section] and f"| `{key}` |" not in doc
        assert _error({**BASE, section: {key: 1}}) == (
            f"exp.toml: {dotted}: found a key that was removed ({why}), expected none of it")
        with pytest.raises(UserError, match=f"^x.toml: {dotted}: found a key that was removed"):
            validate(apply_overrides(BASE, [f"{dotted}=1"]), "x.toml")
    for (dotted, value), why in REMOVED_CHOICES.items():
        section, key = dotted.split(".")
        choices = SCHEMA[section][key].choices
        assert value not in choices
        assert _error({**BASE, section: {key: value}}) == (
            f"exp.toml: {dotted}: found {value!r}, expected one of {', '.join(choices)} "
            f"({value!r} was removed, {why})")


def test_a_profile_sets_its_keys_and_each_stays_overridable(tmp_path):
    from swarm_mj.campaign.identity import trial_id
    from swarm_mj.config.profiles import PROFILES

    exp = ROOT_EXPERIMENTS / "fig5_creature.toml"
    plain = load_experiment(exp)
    large = load_experiment(exp, ["experiment.profile=settling-large"])
    for dotted, value in PROFILES["settling-large"].items():
        section, key = dotted.split(".")
        assert getattr(getattr(large, section), key) == value
        assert getattr(getattr(plain, section), key) != value
    # a key set beside the profile wins over it, in the file or by --set
    own = load_experiment(exp, ["experiment.profile=settling-large", "motion.k_bend=0.5",
                                "motion.home=flock"])
    assert (own.motion.k_bend, own.motion.home, own.motion.unfold) == (0.5, "flock", True)
    # the trial's identity is that of the expanded keys, not of the profile's name
    spelt = load_experiment(exp, [f"{k}={str(v).lower() if isinstance(v, bool) else repr(v)}"
                                  for k, v in PROFILES["settling-large"].items()])
    assert trial_id(spelt, 3) == trial_id(large, 3) != trial_id(plain, 3)


def test_the_scaling_sweep_rows_get_their_profiles():
    from swarm_mj.campaign import load_sweep

    sweep = load_sweep(ROOT_EXPERIMENTS / "sweeps" / "scaling.toml", [], seeds=range(1))
    chains = [c for c in sweep.configs if c.genome.preset == "chain"]
    creatures = [c for c in sweep.configs if c.genome.preset == "creature"]
    assert len(chains) == 5 and len(creatures) == 4
    for c in chains:
        assert c.motion.recruit_no_cross and c.motion.home == "flock" and not c.motion.unfold
        assert c.motion.spring_range and c.motion.k_bend == 2.0
    for c in creatures:
        assert not c.motion.recruit_no_cross and c.motion.home == "recruiters"
        assert c.motion.unfold and c.motion.unfold_straighten == 300.0
        assert c.motion.recruit_order == "outward" and c.motion.contact_stop == 0.015
