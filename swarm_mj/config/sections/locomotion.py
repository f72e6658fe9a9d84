"""``[objects]`` (movable objects and goal zones) and ``[locomotion]`` (the grown
structure travels to a goal, or pushes an object into it)."""

from __future__ import annotations

from dataclasses import dataclass

from swarm_mj.config.fields import Need, key

GOAL = Need("locomotion.goal", "set")
OBJECT = Need("locomotion.steer", "==", "object")


@dataclass(frozen=True, kw_only=True)
class ObjectsSettings:
    """``[objects]``: movable objects and goal zones."""

    items: tuple = key((), "movable objects: list of {kind = box | cylinder, pos, size = "
                           "[hx, hy, hz] | radius + height, mass, friction, yaw}", kind="items")
    goals: tuple = key((), "goal zones: list of {pos = [x, y], radius}", kind="goals")


@dataclass(frozen=True, kw_only=True)
class LocomotionSettings:
    """``[locomotion]``: every key but ``goal`` does something only when a goal is set.
    ``carry_turn`` is written in degrees and held in radians."""

    goal: tuple = key((), "the goal [x, y] the finished structure travels to; [] = off "
                          "(move_creature, push_box)", kind="pair", low=-1e6, unit="m")
    leader: str = key("head", "the role whose robots sense the goal's direction",
                      needs=(GOAL,))
    start: str = key("complete", "when the goal is lit: complete = once the run is settled "
                                 "and still (the grown structure), always = from the start",
                     choices=("complete", "always"), needs=(GOAL,))
    speed: float = key(0.05, "travel speed", low=0.0, high=1.0, needs=(GOAL,), unit="m/s")
    duration: float = key(120.0, "the travel lasts at most this long", low=0.0,
                          needs=(GOAL,), unit="s")
    travel: float = key(0.0, "success: the centroid travels this far towards the goal, m "
                             "(the run ends there; 0 = travel for the whole duration)",
                        low=0.0, needs=(GOAL,), unit="m")
    min_match: float = key(0.9, "success: phenotype match for at least this share of the "
                                "travel", low=0.0, high=1.0, needs=(GOAL,), unit="fraction")
    steer: str = key("goal", "leaders head for the goal, or push the first object into it "
                             "(they sense its position as they sense the goal)",
                     choices=("goal", "object"), needs=(GOAL,))
    arrive_radius: float = key(0.0, "a leader closer than this to the goal senses no "
                                    "heading", low=0.0, needs=(GOAL,), unit="m")
    carry: float = key(0.0, "a pushing leader closer than this to the object's centre keeps "
                            "pushing on any side of it and heads straight from the object "
                            "to the goal (0 = off; push_box)", low=0.0, high=10.0,
                       needs=(GOAL, OBJECT), unit="m")
    carry_turn: float = key(0.0, "a carrying leader's heading turns from the object-to-goal "
                                 "direction towards its aim beyond the object by at most "
                                 "this, degrees in the file (push_box)", low=0.0, high=90.0,
                            unit="deg", needs=(GOAL, OBJECT, Need("locomotion.carry", ">", 0.0)))
    approach: float = key(0.0, "a pushing leader aims at the point of the object-to-goal "
                               "line this far ahead of the point nearest to it (no farther "
                               "than its aim beyond the object; 0 = off: it aims beyond "
                               "the object; push_box)", low=0.0, high=10.0,
                          needs=(GOAL, OBJECT), unit="m")
    square: float = key(0.0, "a leader (steer object: a pushing leader) turns the structure "
                             "about itself so that the line through its linked connections "
                             "is square to its heading, at this rate per radian off, 1/s "
                             "(0 = off; push_box)", low=0.0, high=10.0, needs=(GOAL,), unit="1/s")
