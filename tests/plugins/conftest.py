"""A plugin module written outside the package, in a test's temporary folder, importable
by its dotted path (the folder on sys.path and PYTHONPATH, for worker processes)."""

import os
import sys
import textwrap

import pytest

PLUGIN_SOURCE = textwrap.dedent('''
    from dataclasses import dataclass

    import numpy as np


    class Spinner:
        """Turns on the spot at ``speed`` rad/s; tells its connections its id."""

        @dataclass(frozen=True)
        class Params:
            speed: float = 1.0
            jitter: bool = False

        def __init__(self, params, spec, rng):
            self.p, self.spec, self.rng = params, spec, rng

        def step(self, view):
            w = self.p.speed + (self.rng.normal(0, 0.1) if self.p.jitter else 0.0)
            return np.array([-w, w]), [(None, view.id)]


    class Bad:
        """Fails in the way ``how`` says, at robot 2, tick 3."""

        @dataclass(frozen=True)
        class Params:
            how: str = "raise"

        def __init__(self, params, spec, rng):
            self.how = params.how

        def step(self, view):
            if view.id == 2 and view.tick == 3:
                if self.how == "raise":
                    raise ValueError("boom")
                if self.how == "shape":
                    return np.zeros(3), ()
                if self.how == "nan":
                    return np.array([np.nan, 0.0]), ()
                if self.how == "message":
                    return np.zeros(2), [(10**9, 1)]
            return np.zeros(2), ()


    class Batched:
        """The batched form: every robot drives to its connections' centroid."""

        batched = True

        def __init__(self, params, spec, rngs):
            self.spec = spec

        def step(self, b):
            n = len(b.ir)
            k = np.maximum(b.mask.sum(axis=1), 1)
            aim = (b.rel * b.mask[..., None]).sum(axis=1) / k[:, None]
            turn = np.arctan2(aim[:, 1], aim[:, 0])
            fwd = np.where(b.mask.any(axis=1), 0.05, 0.0)
            half = 0.5 * self.spec.axle_track * 2.0 * turn
            w = np.stack([fwd - half, fwd + half], axis=1) / self.spec.wheel_radius
            return w, [(i, None, 1) for i in range(n)]
''')


@pytest.fixture
def plugin_module(tmp_path, monkeypatch):
    """The dotted name of a fresh plugin module in ``tmp_path``."""
    name = f"tmp_plugins_{os.getpid()}_{abs(hash(str(tmp_path))) % 10**8}"
    (tmp_path / f"{name}.py").write_text(PLUGIN_SOURCE)
    monkeypatch.syspath_prepend(str(tmp_path))
    old = os.environ.get("PYTHONPATH", "")
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(p for p in (str(tmp_path), old) if p))
    yield name
    sys.modules.pop(name, None)


def experiment(cls: str, n: int = 6, max_time: float = 2.0, **params) -> dict:
    """A small experiment dict running plugin ``cls``, no genome."""
    return {"controller": {"class": cls, **params},
            "world": {"n_robots": n, "arena_size": [1.5, 1.5], "placement_size": [0.8, 0.8]},
            "medium": {"cutoff": 0.5}, "stop": {"max_time": max_time}}
