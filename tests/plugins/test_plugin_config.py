"""The [controller] section: the class by its dotted path, its Params validated, one-line
errors; without [genome] the plugin runs alone, with one the growth service runs too."""

import pytest
from conftest import experiment

import swarm_mj as sm
from swarm_mj.errors import UserError


def test_params_are_filled_and_checked(plugin_module):
    cfg = sm.load(experiment(f"{plugin_module}:Spinner", speed=2))
    assert cfg.raw["controller"] == {"class": f"{plugin_module}:Spinner", "speed": 2.0,
                                     "jitter": False}
    assert cfg.genome_ref().endswith("solo_genome.toml")


@pytest.mark.parametrize("params, message", [
    ({"sped": 1.0}, "controller.sped: found an unknown key, expected one of class, speed, "
                    "jitter (did you mean 'speed'?)"),
    ({"speed": "fast"}, "controller.speed: found 'fast' (str), expected a number"),
    ({"jitter": 1}, "controller.jitter: found 1 (int), expected true or false"),
])
def test_bad_params_are_one_line_errors(plugin_module, params, message):
    with pytest.raises(UserError) as err:
        sm.load(experiment(f"{plugin_module}:Spinner", **params))
    assert str(err.value) == f"<dict>: {message}"
    assert "\n" not in str(err.value)


@pytest.mark.parametrize("path, found", [
    ("nope", "'nope', expected 'package.module:Name'"),
    ("no_such_module_h28:X", "'no_such_module_h28:X' (ModuleNotFoundError"),
    ("swarm_mj.plugins.base:Nothing", "(no class 'Nothing' in swarm_mj.plugins.base)"),
])
def test_bad_class_paths(path, found):
    with pytest.raises(UserError, match="controller.class") as err:
        sm.load(experiment(path))
    assert found in str(err.value)


def test_an_experiment_without_controller_is_unchanged():
    cfg = sm.load("experiments/fig4_creature.toml")
    assert "controller" not in cfg.raw


def test_without_a_genome_the_plugin_runs_alone(plugin_module):
    sim = sm.Simulation(experiment(f"{plugin_module}:Spinner"), seed=0)
    stage = sim.trial._stage("motion")
    sim.step(3)
    views = stage.views(sim.trial.last_state)
    assert all(v.growth is None for v in views)
    assert len(sim.links) == 0
    assert abs(sim.velocities[:, 2]).max() > 0.1  # spinning


def test_with_a_genome_the_growth_service_runs_beside_it(plugin_module):
    exp = experiment(f"{plugin_module}:Spinner", n=4, speed=0.0)
    exp["genome"] = {"preset": "chain", "params": {"xN": 4}}
    exp["world"]["placement_size"] = [0.4, 0.4]
    sim = sm.Simulation(exp, seed=0)
    sim.step(30)
    view = sim.trial._stage("motion").views(sim.trial.last_state)[0]
    assert view.growth is not None and view.growth.in_structure
    assert view.growth.in_ports.shape == (1,) and view.growth.grad.shape == (1,)
    assert sim.messages["sent"] > 0  # the growth protocol talks
