"""What every field of ``metrics.json`` and of the campaign tables means, for the manual's
*Reference > Result fields* page (``scripts/gen_docs.py``).

The code does not carry per-field docstrings, so the explanations live here; the page build
fails when :class:`swarm_mj.sim.metrics.TrialMetrics` or :mod:`swarm_mj.campaign.store`
gains a field this file does not list, and ``tests/test_docs.py`` checks that every field
of real runs (a plain run, a faulted run, a locomotion run) is listed.
"""

from __future__ import annotations

#: metrics.json, top level: field -> (JSON type, meaning). ``faults`` and the travel figures
#: are written flat at the top level, so their keys are listed, not their dicts.
METRICS_FIELDS: dict[str, tuple[str, str]] = {
    "experiment": ("string", "experiment name (`[experiment] name`, or the file name)"),
    "seed": ("integer", "trial seed"),
    "fidelity": ("string", "`planar` or `wheeled`"),
    "n_robots": ("integer", "flock size N"),
    "genome": ("string", "the genome's name"),
    "target_size": ("integer", "robots in the target structure"),
    "completed": ("boolean", "the stop rule was reached before `stop.max_time`"),
    "phenotype": ("string", "`match`, `partial` or `invalid`: the final structure against "
                  "the genome's target"),
    "t_complete_s": ("number or null", "first time the structure matched its target, s"),
    "t_equilibrium_s": ("number or null", "time the stop rule judged the flock at rest, s"),
    "t_local_stop_s": ("number or null", "time every robot had judged from its own view that "
                       "nothing changed around it, s"),
    "robots_done": ("integer", "robots whose local stop rule had fired at the end"),
    "sim_time_s": ("number", "simulated time at the end of the trial, s"),
    "killed": ("list", "robots killed by `[faults]`, each `{robot, time}`"),
    "stalled": ("list", "robots whose wheels `[faults]` stalled, each `{robot, time}`"),
    "muted": ("list", "robots whose radio `[faults]` silenced, each `{robot, time}`"),
    "t_repaired_s": ("number or null", "time the structure matched its target again after "
                     "the last death, s"),
    "wall_time_s": ("number", "wall-clock time of the trial, s (machine-dependent)"),
    "links": ("list", "the final links, each `{parent, child, port}`"),
    "shape": ("table", "the structure's layout (below)"),
    "state_hash": ("string", "sha256 of the final poses and growth state (and faults)"),
    "versions": ("table", "versions of swarm_mj, mujoco, numpy, numba, scipy and Python"),
    "error": ("string", "only when the run failed or was interrupted: why"),
    "interrupted": ("boolean", "only when the run was interrupted (Ctrl-C): `true`"),
}

#: metrics.json ``shape`` (:func:`swarm_mj.sim.shape.shape_metrics`).
SHAPE_FIELDS: dict[str, tuple[str, str]] = {
    "link_crossings": ("integer", "pairs of crossing links"),
    "extension": ("table", "per port type with a chain of >= 2 links: `chains`, `median`, "
                  "`min` and `longest` extension (end-to-end distance / contour length)"),
    "body_extension": ("number or null", "extension of the longest chain of the first port "
                       "type (the body); 1 = straight"),
    "link_length_m": ("table or null", "`min`, `median`, `max` link length, m"),
    "link_length_over_L_att": ("number or null", "median link length / `motion.L_att`"),
    "links_beyond_cutoff": ("integer", "links longer than the cutoff D"),
}

#: metrics.json travel figures (:meth:`swarm_mj.sim.travel.Travel.metrics`).
TRAVEL_FIELDS: dict[str, tuple[str, str]] = {
    "t_travel_start_s": ("number or null", "time the goal was lit, s"),
    "centroid_travel_m": ("number", "distance the structure's centroid travelled, m"),
    "centroid_speed_mps": ("number", "mean speed of the centroid while travelling, m/s"),
    "match_fraction_moving": ("number", "fraction of the travel's ticks with phenotype "
                              "`match`"),
    "links_lost": ("integer", "links present at the start of the travel and gone at its end"),
    "link_length_max_m": ("number", "longest link seen during the travel, m"),
    "locomotion_success": ("boolean", "travel, match fraction (and object in goal) reached"),
    "object_goal_distance_m": ("number", "with an object: its final distance to the goal, m"),
    "t_object_in_goal_s": ("number or null", "with an object: time it entered the goal "
                           "zone, s"),
}

#: Fixed columns of the campaign tables (:data:`swarm_mj.campaign.store.LEADING`,
#: :data:`~swarm_mj.campaign.store.TRAILING`).
CAMPAIGN_COLUMNS: dict[str, str] = {
    "trial_id": "hash of the trial's resolved config and seed: its identity when resuming",
    "point": "index of the grid point (0-based)",
    "seed": "trial seed",
    "status": "`ok` or `error`",
    "error": "the error's message, for a failed trial",
    "experiment": "experiment name",
    "fidelity": "`planar` or `wheeled`",
    "n_robots": "flock size",
    "completed": "the stop rule was reached",
    "phenotype": "`match`, `partial` or `invalid`",
    "t_complete_s": "as in metrics.json",
    "t_equilibrium_s": "as in metrics.json",
    "sim_time_s": "as in metrics.json",
    "wall_time_s": "as in metrics.json",
    "n_links": "number of final links",
    "state_hash": "as in metrics.json",
    "swarm_mj_version": "`versions.swarm_mj`",
    "mujoco_version": "`versions.mujoco`",
}


def documented(key: str) -> bool:
    """Whether a top-level metrics.json key is on the page."""
    return key in METRICS_FIELDS or key in TRAVEL_FIELDS
