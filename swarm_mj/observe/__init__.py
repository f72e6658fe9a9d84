"""Observers: sinks that watch a run (rerun recording, 2D and 3D videos, final picture).

The interface is in :mod:`swarm_mj.observe.base`; the CLI builds sinks with
:func:`swarm_mj.observe.factory.observers_from_args`. Importing this package picks a
headless OpenGL backend for MuJoCo when there is no display (see
:mod:`swarm_mj.observe.headless`); it imports neither MuJoCo nor rerun.
"""

from swarm_mj.observe.headless import ensure_headless_gl

ensure_headless_gl()
