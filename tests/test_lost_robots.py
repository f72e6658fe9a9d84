"""Free robots that lose the flock find it again (``motion.follow_timeout``, on by default).

A constructed state, not one seed's trajectory: 18 robots of the Fig. 5 experiment in a
grid at one end of a 3 m arena, two more 0.8 m away from them, facing each other. The flag
never reaches the two; both home to the flock's centre, see each other first, and with the
paper's search (``follow_timeout = 0``) follow each other in a circle for ever. With the
default, after 20 s of following each leaves for 3 s with its IR ignored, reaches the
flock's connections and rests under the springs (measured: both flagged by t = 30 s).
"""

import numpy as np

from swarm_mj.config import load_experiment
from swarm_mj.sim import Trial

LOST = [18, 19]


def _placed_trial(follow_timeout: float | None) -> Trial:
    keys = ["world.arena_size=[3.0,1.8]", "world.placement_size=[]"]
    if follow_timeout is not None:
        keys.append(f"motion.follow_timeout={follow_timeout}")
    trial = Trial(load_experiment("experiments/fig5_creature.toml", keys), 0)
    grid = [(-1.2 + 0.2 * (k % 6), -0.2 + 0.2 * (k // 6), 0.0) for k in range(18)]
    trial.world.place(np.array(grid + [(1.0, 0.0, np.pi), (0.88, 0.0, 0.0)]))
    return trial


def _run(trial: Trial, seconds: float) -> tuple[bool, float]:
    """Tick ``seconds``; (whether both lost robots ever got the flag, how far they moved
    in the last 10 s, m)."""
    ticks = int(round(seconds / trial.cfg.world.control_period))
    flagged, before = False, None
    for k in range(ticks):
        trial.tick()
        flagged |= bool(trial.flags[LOST].all())
        if k == ticks - 100:
            before = trial.world.poses[LOST, :2].copy()
    moved = np.hypot(*(trial.world.poses[LOST, :2] - before).T)
    return flagged, float(moved.max())


def test_two_lost_robots_circle_for_ever_with_the_papers_search():
    flagged, moved = _run(_placed_trial(0.0), 60.0)
    assert not flagged and moved > 0.05


def test_two_lost_robots_find_the_flock_and_rest_by_default():
    trial = _placed_trial(None)
    assert trial.cfg.motion.follow_timeout == 20.0
    flagged, moved = _run(trial, 45.0)
    assert flagged and moved < 0.01
