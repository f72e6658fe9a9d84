"""Sweep files: the grid is the product of its lists, the zip varies together, and every
mistake is one line naming the file and the key."""

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from swarm_mj.campaign import load_sweep, parse_seeds
from swarm_mj.errors import UserError

ROOT = Path(__file__).parents[2]
FIG5 = ROOT / "experiments" / "fig5_creature.toml"


def write(tmp_path, text, name="s.toml"):
    path = tmp_path / name
    path.write_text(text.replace("BASE", str(FIG5)))
    return path


def test_grid_times_zip_gives_every_combination_in_order(tmp_path):
    sweep = load_sweep(write(tmp_path, """
[sweep]
base = "BASE"
seeds = "0-2"
[sweep.grid]
"medium.loss" = [0.0, 0.1, 0.2]
[sweep.zip]
"world.n_robots" = [12, 20]
"world.arena_size" = [[1.3, 1.4], [1.7, 1.8]]
"""))
    assert sweep.seeds == (0, 1, 2)
    assert sweep.keys == ["medium.loss", "world.n_robots", "world.arena_size"]
    got = [(p.values["medium.loss"], p.values["world.n_robots"]) for p in sweep.points]
    assert got == [(0.0, 12), (0.0, 20), (0.1, 12), (0.1, 20), (0.2, 12), (0.2, 20)]
    # the zip keys vary together, and reach the validated configs
    for point, cfg in zip(sweep.points, sweep.configs, strict=True):
        assert cfg.medium.loss == point.values["medium.loss"]
        assert cfg.world.n_robots == point.values["world.n_robots"]
        assert cfg.world.arena_size == ((1.3, 1.4) if cfg.world.n_robots == 12 else (1.7, 1.8))


def test_unquoted_dotted_keys_set_values_and_several_bases(tmp_path):
    other = ROOT / "experiments" / "fig5h_chain9.toml"
    sweep = load_sweep(write(tmp_path, f"""
[sweep]
base = ["BASE", "{other}"]
seeds = [3, 1]
[sweep.grid]
motion.k_att = [0.3, 0.6]
[sweep.set]
stop.max_time = 30.0
"genome.params" = {{xN = 5}}
"""))
    assert sweep.seeds == (1, 3)
    assert [p.values["experiment"] for p in sweep.points] == [
        "fig5_creature", "fig5_creature", "fig5h_chain9", "fig5h_chain9"]
    assert all(c.stop.max_time == 30.0 for c in sweep.configs)
    assert [c.motion.k_att for c in sweep.configs] == [0.3, 0.6, 0.3, 0.6]
    assert [c.name for c in sweep.configs] == ["fig5_creature"] * 2 + ["fig5h_chain9"] * 2


def test_zip_labels_name_the_points(tmp_path):
    sweep = load_sweep(write(tmp_path, """
[sweep]
base = "BASE"
zip_labels = ["paper", "drift"]
[sweep.grid]
"medium.loss" = [0.0, 0.1]
[sweep.zip]
"recruit.call_drift" = [0.0, 0.1]
"""))
    assert [p.label for p in sweep.points] == ["paper", "drift", "paper", "drift"]
    assert sweep.keys == ["medium.loss", "zip_label", "recruit.call_drift"]
    assert sweep.manifest()["dimensions"][1]["labels"] == ["paper", "drift"]


def test_an_experiment_file_is_a_one_point_sweep():
    sweep = load_sweep(FIG5, ["medium.loss=0.2"], seeds=[4, 5])
    assert len(sweep.points) == 1 and sweep.dimensions == () and sweep.seeds == (4, 5)
    assert sweep.configs[0].medium.loss == 0.2


@pytest.mark.parametrize("body, needle", [
    ('[sweep]\nseeds = "0-1"', "s.toml: sweep.base: found nothing, expected an experiment"),
    ('[sweep]\nbase = "nope.toml"', "s.toml: sweep.base: found 'nope.toml' (no such file)"),
    ('[sweep]\nbase = "BASE"\nseeds = "3-1"', "s.toml: sweep.seeds: found '3-1'"),
    ('[sweep]\nbase = "BASE"\nseedz = "0-1"',
     "s.toml: sweep.seedz: found an unknown key, expected one of name, description, base, "
     "seeds, grid, zip, zip_labels, set (did you mean 'seeds'?)"),
    ('[sweep]\nbase = "BASE"\nzip_labels = ["a", "b"]\n[sweep.zip]\n"medium.loss" = [0.1]',
     "s.toml: sweep.zip_labels: found ['a', 'b'], expected a list of 1 distinct names"),
    ('[sweep]\nbase = "BASE"\nzip_labels = ["a"]',
     "s.toml: sweep.zip_labels: found labels without a sweep.zip"),
    ('[sweep]\nbase = "BASE"\n[sweep.grid]\n"medium.los" = [0.1]',
     "s.toml: sweep.grid: found the key 'medium.los', expected a dotted experiment key like "
     "medium.loss or genome.params.xN (did you mean 'medium.loss'?)"),
    ('[sweep]\nbase = "BASE"\n[sweep.grid]\n"medium.loss" = []',
     "sweep.grid.'medium.loss': found [], expected a non-empty list of values"),
    ('[sweep]\nbase = "BASE"\n[sweep.zip]\n"world.n_robots" = [12, 20]\n'
     '"medium.loss" = [0.1]', "sweep.zip: found lists of lengths world.n_robots: 2, "
     "medium.loss: 1, expected lists of one length"),
    ('[sweep]\nbase = "BASE"\n[sweep.grid]\n"medium.loss" = [0.1, 7]',
     "s.toml: point 1 (medium.loss=7): medium.loss: found 7, expected a number in [0.0, 0.99]"),
    ('[sweep]\nbase = "BASE"\n[sweep.grid]\n"medium.loss" = [0.1]\n[sweep.set]\n'
     '"medium.loss" = 0.2', "sweep.set.'medium.loss': found a key the grid varies"),
    ('[sweep]\nbase = "BASE"\n[other]\nx = 1', "s.toml: other: found an unknown section"),
    ('[sweep\nbase = "BASE"', "s.toml: found invalid TOML"),
])
def test_bad_sweep_files_are_one_line(tmp_path, body, needle):
    with pytest.raises(UserError) as err:
        load_sweep(write(tmp_path, body))
    assert needle in str(err.value) and "\n" not in str(err.value)


def test_set_on_a_grid_key_is_refused(tmp_path):
    path = write(tmp_path, '[sweep]\nbase = "BASE"\n[sweep.grid]\n"medium.loss" = [0.1]')
    with pytest.raises(UserError, match="--set: found 'medium.loss=0.3', expected a key that"):
        load_sweep(path, ["medium.loss=0.3"])


def test_parse_seeds():
    assert parse_seeds("0-3,7,9-10") == [0, 1, 2, 3, 7, 9, 10]
    for bad in ("a", "3-1", "-2", ""):
        with pytest.raises(UserError):
            parse_seeds(bad)


def test_every_sweep_key_is_documented():
    from swarm_mj.campaign.spec import _SWEEP_KEYS

    doc = (ROOT / "docs" / "experiments.md").read_text()
    for key in _SWEEP_KEYS:
        assert f"| `sweep.{key}` |" in doc, key


def test_every_shipped_sweep_file_loads():
    files = sorted((ROOT / "experiments" / "sweeps").glob("*.toml"))
    assert files
    for path in files:
        sweep = load_sweep(path)
        assert sweep.points and len(sweep.seeds) >= 5, path


VALID = f'''[sweep]
base = "{FIG5}"
seeds = "0-2"
[sweep.grid]
"medium.loss" = [0.0, 0.1]
[sweep.zip]
"world.n_robots" = [12, 20]
"world.arena_size" = [[1.3, 1.4], [1.7, 1.8]]
[sweep.set]
"stop.max_time" = 30.0
'''


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(edits=st.lists(st.tuples(st.integers(0, len(VALID)), st.integers(0, 6),
                                st.text(alphabet='[]"=.,-01x{} \n', max_size=4)),
                      min_size=1, max_size=4))
def test_a_mangled_sweep_file_loads_or_is_one_line(tmp_path_factory, edits):
    text = VALID
    for pos, cut, insert in edits:
        pos = min(pos, len(text))
        text = text[:pos] + insert + text[pos + cut:]
    path = tmp_path_factory.mktemp("fuzz") / "s.toml"
    path.write_text(text)
    try:
        load_sweep(path)
    except UserError as err:
        assert "\n" not in str(err) and str(err).startswith((str(path), str(FIG5)))
