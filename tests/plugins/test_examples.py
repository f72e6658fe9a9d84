"""The example plugins, one fixed seed each, against their checks' thresholds
(:mod:`swarm_mj.plugins.checks`; 20 seeds: ``make controllers-check``)."""

import multiprocessing
import sys

import pytest

from swarm_mj.plugins.checks import EXPERIMENTS, ROOT, THRESHOLD, measure


@pytest.mark.parametrize("name", ["aggregation", "dispersion", "beacon"])
def test_an_example_passes_its_threshold_on_seed_0(name):
    r = measure(name, 0)
    assert r["passed"], r
    assert r["value"] >= THRESHOLD


def _tick_with_raising_numpy(cls: str) -> str:
    """(In a spawned worker whose numpy's CPU-dispatched math raises.)"""
    sys.path.insert(0, str(ROOT / "tests" / "portable"))
    import raising_numpy

    import swarm_mj as sm

    exp = sm.load(EXPERIMENTS[cls.split(".")[2].split(":")[0]], {"stop.max_time": 3.0})
    sm.Simulation(exp, 1).step(3)  # numba compiles with numpy intact
    raising_numpy.start_worker()
    sim = sm.Simulation(exp, 0)
    sim.step(30)
    return sim.state_hash()


@pytest.mark.parametrize("name", ["aggregation", "dispersion", "beacon"])
def test_examples_call_no_cpu_dispatched_math(name):
    """Same bits on every machine: the plugin stage and the examples use swarm_mj.fpmath
    (tests/test_portable.py's check, for the plugins' path)."""
    cls = f"swarm_mj.plugins.{name}:X"
    ctx = multiprocessing.get_context("spawn")
    with ctx.Pool(1) as pool:
        got = pool.apply(_tick_with_raising_numpy, (cls,))
    assert len(got) == 64
