"""Running plugins: determinism, their own generators, the radio, the batched form, and one
clear error naming the plugin, the robot and the tick."""

import numpy as np
import pytest
from conftest import experiment

import swarm_mj as sm
from swarm_mj.sim.plugin_stage import PluginError


def test_a_plugin_run_is_a_pure_function_of_config_and_seed(plugin_module):
    exp = experiment(f"{plugin_module}:Spinner", jitter=True)
    a, b = sm.Simulation(exp, 3), sm.Simulation(exp, 3)
    assert a.run()["state_hash"] == b.run()["state_hash"]
    c = sm.Simulation(exp, 4)
    assert c.run()["state_hash"] != a.state_hash()


def test_each_robot_has_its_own_generator(plugin_module):
    sim = sm.Simulation(experiment(f"{plugin_module}:Spinner", jitter=True), 0)
    draws = [p.rng.random() for p in sim.trial._stage("motion").plugins]
    assert len(set(draws)) == len(draws)


def test_messages_travel_between_connections_over_the_lossy_radio(plugin_module):
    sim = sm.Simulation(experiment(f"{plugin_module}:Spinner"), 0)
    sim.step(3)
    stage = sim.trial._stage("motion")
    m = sim.messages
    assert m["plugin_sent"] > 0 and m["plugin_delivered"] > 0
    views = stage.views(sim.trial.last_state)  # (delivers tick 3's messages)
    for v in views:
        assert {s for s, _ in v.messages} <= set(v.nbr_id.tolist())
        assert all(s == payload for s, payload in v.messages)  # Spinner sends its id
    lossy = sm.Simulation(experiment(f"{plugin_module}:Spinner"), 0, {"medium.loss": 0.99})
    lossy.step(20)
    got = lossy.messages
    assert got["plugin_sent"] > 100 and got["plugin_delivered"] < 0.05 * got["plugin_sent"]


def test_the_batched_form(plugin_module):
    sim = sm.Simulation(experiment(f"{plugin_module}:Batched", n=8), 0)
    sim.step(20)
    assert np.isfinite(sim.poses).all() and sim.messages["plugin_sent"] > 0
    assert abs(sim.wheels).max() > 0


@pytest.mark.parametrize("how, what", [
    ("raise", "raised ValueError: boom"),
    ("shape", "wheels of shape (3,), expected (2,)"),
    ("nan", "wheels [nan  0.], expected finite numbers"),
    ("message", "a message to 1000000000, expected a connection's id"),
])
def test_a_failing_plugin_is_one_clear_error(plugin_module, how, what):
    exp = experiment(f"{plugin_module}:Bad", how=how)
    sim = sm.Simulation(exp, 0)
    with pytest.raises(PluginError) as err:
        sim.step(10)
    assert str(err.value).startswith(f"controller {plugin_module}:Bad: robot 2, tick 3: ")
    assert what in str(err.value) and "\n" not in str(err.value)
    metrics = sm.run(exp, 0)  # a trial: its metrics say so
    assert metrics["error"] == str(err.value)


@pytest.mark.parametrize("settings", [
    {"faults.kill_time": 0.5, "faults.kill_count": 2, "faults.kill_from": "any",
     "faults.stall_time": 0.5, "faults.stall_count": 1, "faults.mute_time": 0.5,
     "faults.mute_count": 1},
    {"world.fidelity": "wheeled"},
    {"tracking.position_sigma": 0.01, "noise.wheel_sigma": 0.1, "medium.latency": 2},
])
def test_plugins_run_with_faults_noise_and_both_fidelities(plugin_module, settings):
    exp = experiment(f"{plugin_module}:Spinner", max_time=1.5)
    metrics = sm.run(exp, 0, settings)
    assert "error" not in metrics and metrics["sim_time_s"] == pytest.approx(1.5)
