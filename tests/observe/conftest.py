"""Fixtures of the observer tests (helpers live in observe_synth.py)."""

from __future__ import annotations

import pytest
from observe_synth import make_frames, make_scene


@pytest.fixture
def scene():
    return make_scene(10)


@pytest.fixture
def frames(scene):
    return make_frames(scene, 30)
