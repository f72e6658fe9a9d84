"""The example plugins, one fixed seed each, against their checks' thresholds
(:mod:`swarm_mj.plugins.checks`; 20 seeds: ``make controllers-check``)."""

import pytest

from swarm_mj.plugins.checks import THRESHOLD, measure


@pytest.mark.parametrize("name", ["aggregation", "dispersion", "beacon"])
def test_an_example_passes_its_threshold_on_seed_0(name):
    r = measure(name, 0)
    assert r["passed"], r
    assert r["value"] >= THRESHOLD
