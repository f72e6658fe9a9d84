"""The typed config: sections are their components' dataclasses, every key says what it
needs, the key reference is generated from them, and ``swarm-mj migrate`` rewrites files of
the earlier layout into ones that load to the same config."""

import dataclasses
import math
import subprocess
import sys
from pathlib import Path

import pytest

from swarm_mj.config import load_experiment, validate
from swarm_mj.config.fields import REQUIRED
from swarm_mj.config.migrate import migrate_text
from swarm_mj.config.schema import MOVED, SCHEMA
from swarm_mj.config.sections import SECTIONS, LocomotionSettings, MotionSettings
from swarm_mj.errors import UserError

ROOT = Path(__file__).parents[1]
BASE = {"genome": {"preset": "chain"}, "world": {"n_robots": 4}}


def test_a_section_is_its_dataclass_with_every_key_and_its_default():
    cfg = validate(BASE, "exp.toml")
    for name, cls in SECTIONS.items():
        section = getattr(cfg, name)
        assert type(section) is cls and dataclasses.is_dataclass(section)
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(section, dataclasses.fields(section)[0].name, None)
        for key, spec in SCHEMA[name].items():
            if spec.default is not REQUIRED and key not in BASE.get(name, {}):
                assert getattr(section, key) == spec.to_si(spec.default), f"{name}.{key}"
    assert cfg.world.n_robots == 4 and cfg.raw["world"]["n_robots"] == 4


def test_every_key_has_a_doc_and_every_need_names_a_key():
    for name, keys in SCHEMA.items():
        assert SECTIONS[name].__doc__, name
        for key, spec in keys.items():
            assert len(spec.doc) > 8, f"{name}.{key} has no doc"
            for need in spec.needs:
                section, other = need.other.split(".")
                assert other in SCHEMA[section], f"{name}.{key} needs unknown {need.other}"


def test_the_controller_parameters_extend_the_motion_section():
    from swarm_mj.controller.motion_records import MotionParams

    assert issubclass(MotionParams, MotionSettings)
    assert {f.name for f in dataclasses.fields(MotionSettings)} <= {
        f.name for f in dataclasses.fields(MotionParams)}


def test_degrees_in_the_file_are_radians_in_the_section():
    cfg = load_experiment(ROOT / "experiments" / "push_box.toml")
    assert cfg.raw["locomotion"]["carry_turn"] == 10.0  # as written
    assert cfg.locomotion.carry_turn == 10.0 * math.pi / 180.0
    assert SCHEMA["locomotion"]["carry_turn"].unit == "deg"
    assert isinstance(cfg.locomotion, LocomotionSettings)


def _a_non_default(spec):
    if spec.kind == "bool":
        return not spec.default
    if spec.kind == "str" and spec.choices:
        return next(c for c in spec.choices if c != spec.default)
    if spec.kind == "str":
        return spec.default + "x"
    if spec.kind in ("float", "int"):
        return spec.default + 1 if spec.high is None or spec.default + 1 <= spec.high else \
            (spec.default + spec.high) / 2
    raise AssertionError(spec.kind)


def test_a_key_set_where_it_does_nothing_is_refused_naming_what_it_needs():
    checked = 0
    for name, keys in SCHEMA.items():
        for key, spec in keys.items():
            if not spec.needs:
                continue
            data = {**BASE, name: {key: _a_non_default(spec)}}
            with pytest.raises(UserError) as info:
                validate(data, "exp.toml")
            line = str(info.value)
            assert "\n" not in line and line.startswith(f"exp.toml: {name}.{key}: found ")
            assert all(need.describe() in line for need in spec.needs), line
            checked += 1
    assert checked >= 15  # the motion, locomotion and faults dependencies


def test_the_same_key_where_it_does_something_is_accepted():
    validate({**BASE, "motion": {"contact_stop": 0.01, "contact_stop_drift": False}}, "x")
    validate({**BASE, "motion": {"search": "alpha", "wait_time": 5.0}}, "x")
    validate({**BASE, "motion": {"unfold": True, "k_bend": 2.0, "unfold_straighten": 9.0}}, "x")
    validate({**BASE, "locomotion": {"goal": [1.0, 0.0], "speed": 0.1}}, "x")


def test_a_key_at_its_default_needs_nothing():
    validate({**BASE, "motion": {"contact_stop_drift": True, "wait_time": 3.0}}, "x")


OLD_EXPERIMENT = """\
# an experiment in the earlier layout
[genome]
preset = "creature"

[world]
n_robots = 20

[motion]
k_att = 0.6
call_drift = 0.1              # an addition to the paper
recruit_order = "outward"
structure_L_rep = 0.2

[stop]
max_time = 60.0
"""


def test_migrate_moves_keys_with_their_comments_and_comments_out_removed_ones():
    new, changes = migrate_text(OLD_EXPERIMENT, "old.toml")
    assert changes == ["line 10: motion.call_drift -> recruit.call_drift",
                       "line 11: motion.recruit_order -> recruit.order",
                       "line 12: motion.structure_L_rep removed (measured no better: "
                       "docs/settling.md), commented out"]
    assert "[recruit]\ncall_drift = 0.1              # an addition to the paper\n" \
           'order = "outward"\n' in new
    assert "# structure_L_rep = 0.2  # removed: measured no better" in new
    import tomllib

    cfg = validate(tomllib.loads(new), "new.toml")
    assert (cfg.recruit.call_drift, cfg.recruit.order, cfg.motion.k_att) == (0.1, "outward", 0.6)
    assert migrate_text(new)[1] == []  # already current


def test_migrate_renames_a_sweeps_dotted_keys_and_adds_to_an_existing_table():
    sweep = '[sweep]\nbase = "x.toml"\n\n[sweep.grid]\n"motion.call_drift" = [0.0, 0.1]\n' \
            'motion.recruit_no_cross = [true]\n'
    new, changes = migrate_text(sweep)
    assert '"recruit.call_drift" = [0.0, 0.1]' in new
    assert "recruit.no_cross = [true]" in new and len(changes) == 2
    both = "[motion]\ncall_guidance = true\n\n[recruit]\norder = \"id\"\n\n[stop]\n"
    new, _ = migrate_text(both)
    assert new == "[motion]\n\n[recruit]\norder = \"id\"\ncall_guidance = true\n\n[stop]\n"


def test_migrate_refuses_what_it_cannot_rewrite_in_one_line():
    text = "[motion]\ncall_drift = [\n  0.1,\n]\n"
    with pytest.raises(UserError, match="^old.toml: line 2: found a moved key whose value "
                                        "spans lines"):
        migrate_text(text, "old.toml")


def test_every_shipped_file_is_in_the_current_layout():
    files = sorted((ROOT / "experiments").rglob("*.toml"))
    assert len(files) > 20
    for path in files:
        assert migrate_text(path.read_text(), str(path))[1] == [], path
    assert set(MOVED.values()) <= {f"{s}.{k}" for s, keys in SCHEMA.items() for k in keys}


def test_the_migrate_command_rewrites_in_place(tmp_path):
    path = tmp_path / "old.toml"
    path.write_text(OLD_EXPERIMENT)
    run = [sys.executable, "-m", "swarm_mj.cli", "migrate"]
    dry = subprocess.run([*run, "--dry-run", str(path)], capture_output=True, text=True)
    assert dry.returncode == 0 and "motion.call_drift -> recruit.call_drift" in dry.stdout
    assert path.read_text() == OLD_EXPERIMENT
    done = subprocess.run([*run, str(path)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert load_experiment(path).recruit.order == "outward"
    again = subprocess.run([*run, str(path)], capture_output=True, text=True)
    assert again.stdout.strip() == f"{path}: already in the current layout"


def test_the_key_reference_lists_every_key_with_its_unit():
    from swarm_mj.config.reference import key_reference_markdown

    doc = key_reference_markdown()
    for name, keys in SCHEMA.items():
        assert f"## [{name}]" in doc
        for key, spec in keys.items():
            row = next(line for line in doc.splitlines() if line.startswith(f"| `{key}` |"))
            assert spec.unit in row
    assert "| `motion.call_drift` | moved to `recruit.call_drift` |" in doc


def test_the_recruit_orders_are_the_growth_engines():
    from swarm_mj.growth.recruit_order import RECRUIT_ORDERS

    assert SCHEMA["recruit"]["order"].choices == tuple(RECRUIT_ORDERS)


def test_the_growth_engine_receives_the_recruit_section():
    from swarm_mj.sim.trial import Trial

    cfg = validate({**BASE, "recruit": {"order": "outward", "no_cross": True}}, "x.toml")
    trial = Trial(cfg, seed=0)
    assert (trial.growth.recruit_order, trial.growth.recruit_no_cross) == ("outward", True)
