"""The locality test of the controller interface (:mod:`swarm_mj.controller.interface`):
a robot's wheels depend on its own local view only. For every implementation listed in
``CONTROLLERS``: random scenes, one robot ``i``; everything about the robots that are
neither ``i`` nor one of its connections (poses, IR, flags, requests, membership, calls,
their own connections) is redrawn, and ``i``'s wheel speeds and search state stay the same
bit for bit."""

import numpy as np
import pytest
from test_flock import params  # tests/controller is on sys.path (rootdir imports)

from swarm_mj.controller import FlockController, Sensing
from swarm_mj.controller.interface import Controller

#: Controllers under test: (name, factory(n) -> Controller).
CONTROLLERS = [
    ("paper-gamma-alpha", lambda n: FlockController(params(springs="gamma", search="alpha",
                                                           call_guidance=True), n)),
    ("paper-delta-beta", lambda n: FlockController(params(springs="delta", search="beta",
                                                          call_drift=0.05, contact_stop=0.02),
                                                   n)),
]


def _scene(rng, n):
    poses = np.column_stack([rng.uniform(0, 2, (n, 2)), rng.uniform(-np.pi, np.pi, n)])
    edges = np.array([(a, b) for a in range(n) for b in range(a + 1, n) if rng.random() < 0.15],
                     dtype=np.int64).reshape(-1, 2)
    return dict(poses=poses, edges=edges, linked=rng.random(len(edges)) < 0.5,
                in_structure=rng.random(n) < 0.5,
                ir=np.where(rng.random((n, 8)) < 0.3, rng.uniform(0, 0.05, (n, 8)), 0.05),
                requests=rng.random(n) < 0.2, flags=rng.random(n) < 0.5,
                centre=np.array([1.0, 1.0]), calls=rng.integers(0, 5, n))


def _redraw_outside(rng, scene, keep):
    """``scene`` with every robot not in ``keep`` (bool (N,)) redrawn, and the edges among
    them replaced."""
    n = len(keep)
    other = _scene(rng, n)
    out = {k: v.copy() for k, v in scene.items()}
    for key in ("poses", "ir", "requests", "flags", "in_structure", "calls"):
        out[key][~keep] = other[key][~keep]
    mine = keep[scene["edges"][:, 0]] & keep[scene["edges"][:, 1]] if len(scene["edges"]) \
        else np.zeros(0, bool)
    near = np.zeros(len(scene["edges"]), bool)
    if len(scene["edges"]):
        near = mine | keep[scene["edges"][:, 0]] | keep[scene["edges"][:, 1]]
    theirs = ~(keep[other["edges"][:, 0]] | keep[other["edges"][:, 1]]) if len(other["edges"]) \
        else np.zeros(0, bool)
    out["edges"] = np.concatenate([scene["edges"][near], other["edges"][theirs]])
    out["linked"] = np.concatenate([scene["linked"][near], other["linked"][theirs]])
    order = np.lexsort((out["edges"][:, 1], out["edges"][:, 0]))
    out["edges"], out["linked"] = out["edges"][order], out["linked"][order]
    return out


@pytest.mark.parametrize("name, make", CONTROLLERS, ids=[c[0] for c in CONTROLLERS])
def test_a_robots_wheels_depend_on_its_local_view_only(name, make):
    rng = np.random.default_rng(11)
    for _ in range(15):
        n = int(rng.integers(6, 25))
        scene = _scene(rng, n)
        i = int(rng.integers(n))
        e = scene["edges"]
        keep = np.zeros(n, bool)
        keep[i] = True
        keep[e[e[:, 0] == i, 1]] = True
        keep[e[e[:, 1] == i, 0]] = True
        first = make(n)
        assert isinstance(first, Controller)
        mode = rng.integers(0, 4, n).astype(np.int8)
        timer = rng.uniform(0, 5, n)
        wheels = []
        for sc in (scene, _redraw_outside(rng, scene, keep)):
            c = make(n)
            c.mode, c.timer = mode.copy(), timer.copy()
            w, _ = c.step(Sensing(**sc))
            wheels.append((w[i].copy(), int(c.mode[i]), float(c.timer[i])))
        assert wheels[0][0].tobytes() == wheels[1][0].tobytes(), name
        assert wheels[0][1:] == wheels[1][1:]
