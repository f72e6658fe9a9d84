"""Configurations that cannot work, refused with one line before anything runs.

:func:`check_feasible` is the last step of :func:`swarm_mj.config.load_experiment`:

* a cutoff ``medium.cutoff`` shorter than a robot's diameter: two robots' centres are never
  closer than one diameter, so no two robots could ever be connected;
* a target structure (the genome's, :func:`~swarm_mj.growth.target_structure`) of more
  robots than the flock has: it can never be complete;
* a spring rest length ``motion.L_att`` or ``motion.L_rep`` shorter than a robot's
  diameter: the spring would push two robots into each other for ever (they can never
  reach it), and a flock at rest could not exist;
* the closing-link motion (``motion.closing_pull``, ``motion.closing_make_way``) with a
  genome that closes no loop: it would do nothing.
"""

from __future__ import annotations

import math

from swarm_mj.errors import UserError


def robot_diameter() -> float:
    """The robot's diameter, m (the PsiSwarm-like robot of :mod:`swarm_mj.world.robot_specs`)."""
    from swarm_mj.world.robot_specs import ROBOT_RADIUS  # no MuJoCo

    return 2.0 * ROBOT_RADIUS


def experiment_genome(cfg):
    """The genome of the config's ``[genome]`` section; its errors name the experiment's
    keys (``genome.params.xN``), or the genome file for errors inside it."""
    from swarm_mj.growth import load_genome

    try:
        return load_genome(cfg.genome_ref(), dict(cfg.genome.params))
    except UserError as err:  # load_genome speaks of the grow command's arguments
        key = {"--param": "genome.params", "--genome": "genome.preset"}.get(err.source)
        if key is None:
            raise  # an error inside the genome file: it names that file
        where = f"{key}.{err.where}" if err.where else key
        raise UserError(cfg.source, where, err.found, err.expected) from None


def check_feasible(cfg) -> None:
    """Raise :class:`UserError` if ``cfg`` (an ExperimentConfig) cannot work (module doc)."""
    from swarm_mj.growth import target_structure

    d = robot_diameter()
    src = cfg.source
    if cfg.medium.cutoff < d:
        raise UserError(src, "medium.cutoff", f"{cfg.medium.cutoff:g} m, less than a robot's "
                        f"diameter (no two robots could ever be connected)",
                        f"a cutoff >= {d:g} m")
    for key in ("L_att", "L_rep"):
        length = getattr(cfg.motion, key)
        if length < d:
            raise UserError(src, f"motion.{key}", f"{length:g} m, less than a robot's diameter",
                            f"a spring rest length >= {d:g} m")
    genome = experiment_genome(cfg)
    size = len(target_structure(genome))
    if size > cfg.world.n_robots:
        raise UserError(src, "world.n_robots", f"{cfg.world.n_robots} robots for a target "
                        f"structure of {size}", f"at least {size} robots")
    check_locomotion(cfg, genome)
    check_closing(cfg, genome)
    if cfg.objects.items:
        from swarm_mj.world.object_specs import check_placement

        check_placement(src, cfg.objects.items, cfg.world.arena_size, cfg.world.obstacles)


def check_closing(cfg, genome) -> None:
    """``motion.closing_pull`` and ``motion.closing_make_way`` act on the closing links of
    a genome that closes loops (``closing = {...}``); with any other genome they do nothing."""
    if genome.closing:
        return
    mo = cfg.motion
    for key, value, default in (("closing_pull", mo.closing_pull, "off"),
                                ("closing_make_way", mo.closing_make_way, 0.0)):
        if value != default:
            shown = repr(value) if isinstance(value, str) else f"{value:g}"
            raise UserError(cfg.source, f"motion.{key}",
                            f"{shown} with the genome {genome.name!r}, which closes no loop",
                            "a genome with closing ports (closing = {...}), or "
                            f"{key} = {default!r}")


def check_locomotion(cfg, genome) -> None:
    """``[locomotion]`` on (a goal set): its leader must be a role of the genome
    (``[[role]]``, :mod:`swarm_mj.growth.roles`), or no robot would ever sense the goal."""
    lo = cfg.locomotion
    if lo.goal and lo.leader not in genome.role_names:
        roles = ", ".join(genome.role_names) or "none: the genome has no [[role]]"
        raise UserError(cfg.source, "locomotion.leader", repr(lo.leader),
                        f"a role of the genome {genome.name!r} ({roles})")
    if lo.goal and lo.steer == "object" and not cfg.objects.items:
        raise UserError(cfg.source, "locomotion.steer", "'object' without objects",
                        "an [objects] items list, or steer = \"goal\"")
    if lo.goal and lo.steer == "object" and cfg.objects.goals:
        # success is judged at the first goal zone: the leaders must push towards it
        zone = cfg.objects.goals[0]
        gap = math.hypot(lo.goal[0] - zone["pos"][0], lo.goal[1] - zone["pos"][1])
        if gap > zone["radius"]:
            raise UserError(cfg.source, "locomotion.goal",
                            f"[{lo.goal[0]:g}, {lo.goal[1]:g}], {gap:.3g} m from the centre "
                            "of objects.goals[0]",
                            f"a goal inside that zone (radius {zone['radius']:g} m), where "
                            "the pushed object is judged")
