"""The locality test, for every plugin: a robot's wheels and messages depend on its own
local view only. A real tick's state; every robot that is neither robot ``i`` nor one of
its connections is moved and its IR redrawn (the camera's centre held, as camera
information); robot ``i``'s view is the same, and so is what the plugin does with it.
The batched form: row ``i`` of its wheels is the same."""

import copy

import numpy as np
import pytest
from conftest import experiment

import swarm_mj as sm

EXAMPLES = ["swarm_mj.plugins.aggregation:Aggregation",
            "swarm_mj.plugins.dispersion:Dispersion", "swarm_mj.plugins.beacon:Beacon"]


class _FixedCentre:
    def __init__(self, camera):
        self.camera = camera

    def centre(self, poses, inside, callers):
        return np.array([0.1, -0.2])


def _views_before_and_after(cls, seed, i):
    sim = sm.Simulation(experiment(cls, n=12, max_time=10.0), seed)
    sim.step(15)
    stage = sim.trial._stage("motion")
    stage.camera = _FixedCentre(stage.camera)
    s = sim.trial.last_state
    e = s.edges
    keep = np.zeros(sim.n, bool)
    keep[i] = True
    keep[e[e[:, 0] == i, 1]] = True
    keep[e[e[:, 1] == i, 0]] = True
    medium = copy.deepcopy(stage.medium)
    before = stage.views(s)
    stage.medium = medium  # the same messages delivered again
    other = copy.copy(s)
    rng = np.random.default_rng(seed)
    other.poses = s.poses.copy()
    other.ir = s.ir.copy()
    far = ~keep
    other.poses[far, :2] += rng.uniform(5.0, 6.0, (far.sum(), 2))  # far away: no edge to i
    other.ir[far] = rng.uniform(0, 0.05, (far.sum(), 8))
    other.edges = e[keep[e[:, 0]] | keep[e[:, 1]]]
    # (the Delaunay edges i sees are kept: it cannot tell the others moved)
    after = stage.views(other)
    return stage, before, after


@pytest.mark.parametrize("cls", EXAMPLES + ["<tmp>:Spinner"])
def test_a_plugins_output_depends_on_its_local_view_only(cls, plugin_module):
    cls = cls.replace("<tmp>", plugin_module)
    for seed in range(3):
        i = 3 + seed
        stage, before, after = _views_before_and_after(cls, seed, i)
        a, b = before[i], after[i]
        for field in ("ir", "rel", "nbr_id", "wheels", "odometry", "centre"):
            assert getattr(a, field).tobytes() == getattr(b, field).tobytes(), field
        assert a.messages == b.messages
        outs = []
        for view in (a, b):
            plugin = copy.deepcopy(stage.plugins[i])
            w, msgs = plugin.step(view)
            outs.append((np.asarray(w).tobytes(), list(msgs)))
        assert outs[0] == outs[1]


def test_a_view_holds_data_only(plugin_module):
    sim = sm.Simulation(experiment(f"{plugin_module}:Spinner"), 0)
    sim.step(2)
    view = sim.trial._stage("motion").views(sim.trial.last_state)[0]
    for value in vars(view).values():
        assert isinstance(value, int | float | np.ndarray | list | type(None)), type(value)


def test_the_batched_forms_row_depends_on_that_robots_view_only(plugin_module):
    cls = f"{plugin_module}:Batched"
    i = 4
    stage, before, after = _views_before_and_after(cls, 0, i)
    plugin = stage.plugins[0]
    w0, _ = plugin.step(stage.batch(before))
    w1, _ = plugin.step(stage.batch(after))
    assert w0[i].tobytes() == w1[i].tobytes()
