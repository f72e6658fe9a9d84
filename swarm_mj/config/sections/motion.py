"""``[motion]`` (the springs, the search and the drive of every robot) and ``[recruit]``
(whom a recruiter asks, and how free robots answer recruiters' calls).

The controller's parameters (:class:`~swarm_mj.controller.motion_records.MotionParams`)
extend :class:`MotionSettings` with the robot's geometry: a new motion key is one field
here, the code that reads it, and its test.
"""

from __future__ import annotations

from dataclasses import dataclass

from swarm_mj.config.fields import Need, key

ALPHA = (Need("motion.search", "==", "alpha"),)


@dataclass(frozen=True, kw_only=True)
class MotionSettings:
    """``[motion]``: lengths m, times s, speeds m/s, stiffnesses per s."""

    springs: str = key("delta", "free robots: gamma = no spring, delta = repulsion spring",
                       choices=("gamma", "delta"))
    search: str = key("beta", "search of free robots: alpha = every free robot searches, "
                              "beta = those the connected-component flag did not reach",
                      choices=("alpha", "beta"))
    k_att: float = key(0.6, "attraction stiffness between linked robots", low=0.0)
    L_att: float = key(0.11, "attraction free length", low=0.0, unit="m")
    k_rep: float = key(0.42, "repulsion stiffness", low=0.0)
    L_rep: float = key(0.324, "repulsion free length", low=0.0, unit="m")
    gain: float = key(2.0, "G: commanded speed = G * k * extension", low=0.0, unit="1/s")
    speed_max: float = key(0.15, "commanded speed cap", low=0.0, unit="m/s")
    deadband: float = key(0.01, "commanded speeds below this stop", low=0.0, unit="m/s")
    turn_gain: float = key(3.0, "yaw rate per heading error", low=0.0, unit="1/s")
    search_speed: float = key(0.1, "speed of homing and following", low=0.0, unit="m/s")
    follow_distance: float = key(0.02, "kept to the obstacle a searching robot follows",
                                 low=0.0, unit="m")
    wait_time: float = key(3.0, "alpha: stand still after a link request", low=0.0,
                           needs=ALPHA, unit="s")
    follow_timeout: float = key(
        20.0, "a searching robot that has followed obstacles this long without a request "
              "leaves for 3 s, homing with its IR ignored (0 = never, the paper's); on in "
              "every experiment: fig4_creature 20/20 with it, 19/20 without "
              "(sweeps/ablation.toml)", low=0.0, unit="s")
    closing_pull: str = key(
        "off", "closing links: springs pull unlinked structure connections like links -- "
               "structure: of a robot with an open closing port; partners: an open closing "
               "C_out to an open C_in. morph_ring uses structure (with the make-way "
               "drift 0.3: ring 20/20; the drift at 0.2 without the pull: 14/20)",
        choices=("off", "structure", "partners"))
    closing_make_way: float = key(
        0.0, "closing links: a robot standing between two closing partners (inside the "
             "circle on them) drifts off their line at this speed (0 = off); "
             "morph_ring and morph_ladder use it (ring 20/20 at 0.3, 15/20 with the pull "
             "alone; docs/genome.md)", low=0.0, unit="m/s")
    cutoff_band: float = key(
        0.0, "springs that are not links fade to zero over this band below D (0 = cut "
             "at D); fig4_creature uses 0.1 to come to rest on wheels, and the settling "
             "profiles", low=0.0, unit="m")
    structure_ignores_free: bool = key(
        False, "robots in the structure feel no spring from free robots; move_creature, "
               "push_box and the settling profiles (docs/settling.md)")
    structure_repulsion_only: bool = key(
        False, "two unlinked robots of the structure only repel (no pull beyond L_rep); "
               "the settling profiles")
    unfold: bool = key(
        False, "once no robot recruits, the structure drives without deadband or bending; "
               "the settling-large profile (creatures of 151 and 301)")
    unfold_straighten: float = key(
        0.0, "for this many s after unfolding starts, bending takes no reaction on a "
             "chain's robots: each inner robot drives to its partners' midpoint (0 = off); "
             "settling-large uses 300 (151 robots: median body extension 0.32 -> 0.48)",
        low=0.0, unit="s",
        needs=(Need("motion.unfold", "==", True), Need("motion.k_bend", ">", 0.0)))
    k_bend: float = key(
        0.0, "bending stiffness: a robot inside a chain moves to its two partners' "
             "midpoint; the settling profiles use 2", low=0.0)
    spring_range: bool = key(
        False, "springs act between every pair closer than D, not only over connections; "
               "the settling profiles")
    contact_stop: float = key(
        0.0, "springs do not push towards an IR reading closer than this (0 = off); "
             "settling-large uses 0.015", low=0.0, high=0.05, unit="m")
    contact_stop_drift: bool = key(
        True, "contact_stop also holds back the drifts (call drift, ...); false = springs "
              "only (sweeps/scaling_large.toml)", needs=(Need("motion.contact_stop", ">", 0.0),))
    home: str = key(
        "flock", "where searching robots head: the flock's centre, the structure's, or the "
                 "recruiting robots' (the structure's once none recruits); settling-large "
                 "uses recruiters", choices=("flock", "structure", "recruiters"))


@dataclass(frozen=True, kw_only=True)
class RecruitSettings:
    """``[recruit]``: whom a recruiter asks, and how free robots answer the calls."""

    order: str = key(
        "id", "whom a recruiter asks first: id = round-robin in id order, clearance = the "
              "free neighbour farthest from it and from the structure robots it sees, "
              "outward = the free neighbour furthest out along its growth direction "
              "(settling-large)", choices=("id", "clearance", "outward"))
    no_cross: bool = key(
        False, "a recruiter does not ask a neighbour whose link would cross a link of one "
               "of its connections; the settling profile (chains of 100: crossings in 10 "
               "of 20 seeds without it)")
    call_drift: float = key(
        0.0, "beta: free robots drift towards recruiters' calls at this speed (0 = "
             "off); every beta experiment uses 0.1 (sweeps/ablation.toml: the beta "
             "scenarios 20/20 with it, 15-18/20 without)", low=0.0, unit="m/s")
    call_guidance: bool = key(
        False, "HOME heads for the lowest recruiters' call, not the centre; fig4_creature "
               "(median t_complete 45.5 -> 28.8 s, sweeps/ablation.toml)")
