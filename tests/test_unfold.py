"""``motion.unfold``: once nobody recruits, the structure drives without deadband or bending."""

import numpy as np

from swarm_mj.config import load_experiment
from swarm_mj.sim import UNFOLD_HOLD_S, Trial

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


def _placed_arc_extension(reaction: bool, seconds: float = 40.0) -> float:
    """End-to-end extension of a chain of 25 robots placed on an arc (radius 1 m, links of
    0.178 m at their rest length, extension 0.396) after ``seconds`` of the scaling
    creature's controller in MuJoCo, every robot undamped and bending on: with its reaction
    (as during growth) or without (``motion.unfold_straighten``)."""
    from swarm_mj.controller import Sensing
    from swarm_mj.controller.bending import chain_triples
    from swarm_mj.sim.shape import extension

    n, radius, link = 25, 1.0, 0.178
    cfg = load_experiment("experiments/scaling_creature.toml",
                          ["genome.params={xN=5,yN=3}", f"world.n_robots={n}",
                           "world.arena_size=[6,6]", "world.placement_size=[]",
                           f"motion.L_att={link}"])
    tr = Trial(cfg, 0)
    angle = (np.arange(n) - (n - 1) / 2) * link / radius
    tr.world.place(np.column_stack([radius * np.cos(angle), radius * np.sin(angle),
                                    angle + np.pi / 2]))
    links = np.array([(i, i + 1, 0) for i in range(n - 1)])
    everyone = np.ones(n, dtype=bool)
    for _ in range(int(round(seconds / cfg.world.control_period))):
        poses = tr.world.poses
        wheels, _ = tr.controller.step(Sensing(
            poses=poses, edges=links[:, :2], linked=np.ones(n - 1, dtype=bool),
            in_structure=everyone, ir=tr.world.ir_ranges(), requests=~everyone, flags=everyone,
            centre=poses[:, :2].mean(axis=0), bend=chain_triples(links), undamped=everyone,
            bend_reaction=reaction))
        tr.world.step(wheels)
    return extension(tr.world.poses[:, :2], np.arange(n))


def test_straightening_opens_a_placed_arc_that_bending_with_its_reaction_leaves_curled():
    """A constructed curl, not one seed's trajectory: with the reaction only the chain's
    ends feel a net bend term (0.396 -> 0.487 in 40 s, measured); without it every inner
    robot drives towards its partners' midpoint (0.396 -> 0.632)."""
    with_reaction, without = _placed_arc_extension(True), _placed_arc_extension(False)
    assert with_reaction < 0.52
    assert without > 0.58
    assert without - with_reaction > 0.1
