"""``motion.unfold``: once nobody recruits, the structure drives without deadband or bending."""

import numpy as np

from swarm_mj.config import load_experiment
from swarm_mj.simulation import UNFOLD_HOLD_S, Trial

SMALL = ["genome.params={xN=5,yN=3}", "world.n_robots=20", "world.arena_size=[1.7,1.8]"]


def trial(unfold: bool, straighten: float = 0.0) -> Trial:
    cfg = load_experiment("experiments/scaling_creature.toml",
                          SMALL + [f"motion.unfold={str(unfold).lower()}",
                                   f"motion.unfold_straighten={straighten}"])
    return Trial(cfg, 1)


def record(tr: Trial, what) -> list:
    """The list that ``what(sensing)`` fills, one entry per controller step of ``tr``."""
    seen = []
    step = tr.controller.step

    def spy(s):
        seen.append(what(s))
        return step(s)

    tr.controller.step = spy
    return seen


def test_unfolding_starts_once_nobody_has_recruited_for_the_hold_and_spares_the_growth():
    tr, plain = trial(True), trial(False)
    seen = record(tr, lambda s: (s.undamped is not None, s.bend is None,
                                 None if s.undamped is None else s.undamped.copy(),
                                 s.in_structure.copy()))
    t_match = None
    while t_match is None or tr.sim_time < t_match + UNFOLD_HOLD_S + 1.0:
        info = tr.tick()
        plain.tick()
        if info.phenotype == "match" and t_match is None:
            t_match = tr.sim_time
        assert tr.sim_time < 200.0
    on = np.array([u for u, _, _, _ in seen])
    assert on.any()  # it unfolds after the growth
    first = int(np.argmax(on))
    hold = int(round(UNFOLD_HOLD_S / tr.cfg.world.control_period))
    assert first >= hold and not on[:first].any()
    # the growth is the same as without the key until the structure unfolds
    assert tr.growth.links().tolist() == plain.growth.links().tolist()
    for k in range(first, len(seen)):
        unfolding, no_bend, undamped, inside = seen[k]
        assert unfolding and no_bend and np.array_equal(undamped, inside)
    assert not np.array_equal(tr.world.poses, plain.world.poses)


def test_straightening_bends_without_reaction_for_its_window_then_stops_bending():
    window = 1.5
    tr, plain = trial(True, straighten=window), trial(True)
    seen = record(tr, lambda s: (s.undamped is not None, s.bend is not None, s.bend_reaction))
    enough = round((window + 1.0) / tr.cfg.world.control_period)  # unfolding ticks to see
    while sum(u for u, _, _ in seen) < enough:
        tr.tick()
        plain.tick()
        assert tr.sim_time < 200.0
    on = np.array([u for u, _, _ in seen])
    first = int(np.argmax(on))
    ticks = int(round(window / tr.cfg.world.control_period))
    # before unfolding: bending with its reaction, as without the key
    assert all(b and r for _, b, r in seen[:first])
    # the first `window` s of unfolding: bending without reaction; then no bending
    assert all(u and b and not r for u, b, r in seen[first:first + ticks])
    assert all(u and not b and r for u, b, r in seen[first + ticks:])
    # the same growth as with unfold alone; the straightening moves the structure
    assert tr.growth.links().tolist() == plain.growth.links().tolist()
    assert not np.array_equal(tr.world.poses, plain.world.poses)


def test_straightening_opens_a_curled_73_robot_body_that_unfolding_alone_leaves_curled():
    from swarm_mj.simulation import run_trial

    size = ["genome.params={xN=25,yN=5}", "world.n_robots=146",
            "world.arena_size=[4.593,4.863]", "motion.unfold=true"]
    base = load_experiment("experiments/scaling_creature.toml", size)
    straight = load_experiment("experiments/scaling_creature.toml",
                               size + ["motion.unfold_straighten=300"])
    before, after = run_trial(base, 3), run_trial(straight, 3)
    for m in (before, after):  # both grow the same creature and come to rest
        assert m["phenotype"] == "match" and m["t_equilibrium_s"] is not None
        assert m["shape"]["link_crossings"] == 0
    assert after["t_complete_s"] == before["t_complete_s"]
    # seed 3 (docs/settling.md): 0.40 with unfold alone, 0.70 straightened
    assert before["shape"]["body_extension"] < 0.45
    assert after["shape"]["body_extension"] > 0.65
