"""The PsiSwarm-like robot: how one copy is added to an ``MjSpec``.

The robot is built in code (one ``add_body`` per robot is ~100x faster than ``MjSpec.attach``
of a template, which took 12 s for 1000 robots). ``models/psiswarm/robot_planar.xml`` and
``robot_wheeled.xml`` are the same robot written as MJCF, for viewing and for reading; a test
(tests/world/test_models.py) keeps them and this module in agreement.

The robot's numbers (dimensions, IR sensors, gains, collision bits; the table there) are
in :mod:`swarm_mj.world.robot_specs`, which imports no MuJoCo.

Body frame: origin on the floor under the disc centre, +x forward, z up.

The wheeled robot's chassis slides in x, y and z and turns about z (it cannot roll or pitch),
and rides on its two wheels alone: the casters of the real robot, which only keep it level,
are drawn but do not touch the floor (docs/performance.md, "A lighter wheeled robot": two
floor contacts per robot instead of four, 6 dofs instead of 8, a third of the physics time).

A rangefinder skips only its own body's geoms, so the sites sit exactly on the rim: the own
shell is skipped and the own wheels (child bodies) lie behind the ray's origin.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from swarm_mj import fpmath
from swarm_mj.world.robot_specs import (
    AXLE_TRACK,
    BODY_BIT,
    CASTER_RADIUS,
    CASTER_X,
    INERTIA,
    IR_ANGLES,
    IR_HEIGHT,
    KV_PLANAR_XY,
    KV_PLANAR_YAW,
    KV_WHEEL,
    MASS,
    MAX_WHEEL_SPEED,
    ROBOT_RADIUS,
    SHELL_Z,
    WHEEL_ARMATURE,
    WHEEL_FRICTION,
    WHEEL_HALF_WIDTH,
    WHEEL_RADIUS,
)

_SHELL_RGBA = (0.15, 0.15, 0.18, 1.0)
_BLACK = (0.05, 0.05, 0.05, 1.0)


def _quat_z(yaw: float) -> list[float]:
    return [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]


def _quat_zaxis(direction) -> list[float]:
    """Unit quaternion whose frame's z axis points along the unit vector ``direction``."""
    z = np.array([0.0, 0.0, 1.0])
    d = np.asarray(direction, dtype=float)
    d = d / math.sqrt(fpmath.dot(d, d))
    axis = np.cross(z, d)
    s = math.sqrt(fpmath.dot(axis, axis))
    c = float(fpmath.dot(z, d))
    if s < 1e-12:
        return [1.0, 0.0, 0.0, 0.0] if c > 0 else [0.0, 1.0, 0.0, 0.0]
    angle = math.atan2(s, c)
    axis = axis / s
    return [math.cos(angle / 2), *(math.sin(angle / 2) * axis)]


#: Site orientations (z axis outward, horizontal) and the wheel orientation (z axis = +y).
_IR_DIRS = [[math.cos(a), math.sin(a), 0.0] for a in IR_ANGLES]
_IR_QUATS = [_quat_zaxis(d) for d in _IR_DIRS]
_WHEEL_QUAT = _quat_zaxis([0.0, 1.0, 0.0])


def _visual(body, name, **kw):
    return body.add_geom(name=name, contype=0, conaffinity=0, group=1, mass=0, **kw)


def add_robot(
    spec: mujoco.MjSpec,
    index: int,
    x: float,
    y: float,
    yaw: float,
    fidelity: str,
    ir_range: float,
    prefix: str | None = None,
    visuals: bool = True,
    sites: bool = True,
    simple: bool = False,
) -> None:
    """Add robot ``index`` (names prefixed ``r<index>_``) to ``spec`` at pose (x, y, yaw).

    ``prefix`` replaces the name prefix ``r<index>_`` (``arena.build_spec`` builds robots
    in small specs named ``<index>_...`` and attaches them with the prefix ``r``).

    planar: the body carries slide x, slide y (world axes) and hinge yaw joints whose ``ref``
    is the placement, so ``qpos`` of the three joints is the absolute pose (x, y, yaw); three
    joint velocity actuators ``vx``, ``vy``, ``wz`` take world-frame targets.
    wheeled: the same joints plus a slide ``z`` (between y and yaw; gravity on), no roll or
    pitch, and two hinge wheels ``left``/``right`` with friction contacts on the floor and
    velocity actuators on them (ctrl = wheel angular speed, rad/s).

    What the dynamics never read can be left out (the physics model ``World`` steps;
    ``World.visual`` is the full one): ``visuals=False`` drops the visual-only geoms (top,
    heading, the planar robot's two wheel discs; contype = conaffinity = 0, mass 0) and the
    8 rangefinders; ``sites=False`` (only with ``visuals=False``) also drops the 8 IR sites.
    The body's mass and inertia are explicit, so the dynamics are the same.

    ``simple=True`` (planar only) builds a stand-in that is *not* the robot: inertial frame
    at the body origin, slides along the body axes and a slide for the yaw. MuJoCo
    compiles it as a "simple" body, whose compile-time constants take no linear solve;
    ``fast_compile`` compiles scenes of such stand-ins and writes the real robot's fields
    back (the result is byte-for-byte the real robot's model).
    """
    p = f"r{index}_" if prefix is None else prefix
    R = ROBOT_RADIUS
    pose = pose_fields(x, y, yaw, simple)
    body = spec.worldbody.add_body(name=p + "robot", pos=pose["pos"], quat=pose["quat"])
    body.explicitinertial = True
    body.mass = MASS
    body.ipos = [0.0, 0.0, 0.0 if simple else 0.02]
    body.inertia = list(INERTIA)
    body.add_joint(name=p + "x", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=pose["x_axis"],
                   ref=pose["x_ref"])
    body.add_joint(name=p + "y", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=pose["y_axis"],
                   ref=pose["y_ref"])
    if fidelity != "planar":
        body.add_joint(name=p + "z", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, 1])
    yaw_type = mujoco.mjtJoint.mjJNT_SLIDE if simple else mujoco.mjtJoint.mjJNT_HINGE
    body.add_joint(name=p + "yaw", type=yaw_type, axis=[0, 0, 1], ref=pose["yaw_ref"])
    hz = (SHELL_Z[1] - SHELL_Z[0]) / 2
    body.add_geom(
        name=p + "shell",
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[R, hz, 0],
        pos=[0, 0, SHELL_Z[0] + hz],
        contype=BODY_BIT,
        conaffinity=BODY_BIT,
        condim=3,
        friction=[0.5, 0.005, 0.0001],
        mass=0,
        rgba=_SHELL_RGBA,
    )
    if visuals or sites:
        _add_visuals_and_ir(spec, body, p, fidelity, ir_range, visuals)
    if fidelity == "planar":
        for name, joint, kv in (("vx", "x", KV_PLANAR_XY), ("vy", "y", KV_PLANAR_XY),
                                ("wz", "yaw", KV_PLANAR_YAW)):
            act = spec.add_actuator(name=p + name, target=p + joint,
                                    trntype=mujoco.mjtTrn.mjTRN_JOINT)
            act.set_to_velocity(kv=kv)
        return
    _add_wheels(spec, body, p)


def pose_fields(x: float, y: float, yaw: float, simple: bool = False) -> dict:
    """What of a robot's spec depends on its pose (x, y in m, yaw in rad): the body's
    ``pos`` and ``quat``, the x and y slides' ``axis`` and ``ref``, the yaw joint's ``ref``
    (joint axes are in the body frame, rotated by yaw: chosen so that they are world x and
    y; a ``simple`` stand-in's are the body axes)."""
    c, s = math.cos(yaw), math.sin(yaw)
    ax, ay = ([1, 0, 0], [0, 1, 0]) if simple else ([c, -s, 0], [s, c, 0])
    return {"pos": [x, y, 0.0], "quat": _quat_z(yaw), "x_axis": ax, "x_ref": x,
            "y_axis": ay, "y_ref": y, "yaw_ref": yaw}


def _add_visuals_and_ir(spec, body, p, fidelity, ir_range, visuals) -> None:
    """The 8 IR sites of one robot; with ``visuals``, its visual-only geoms and its 8
    rangefinders too (in the order of the full robot: top, heading, sites and sensors, the
    planar robot's wheel discs or the wheeled robot's casters)."""
    R = ROBOT_RADIUS
    if not visuals:
        for k, (d, quat) in enumerate(zip(_IR_DIRS, _IR_QUATS, strict=True)):
            body.add_site(name=f"{p}ir{k}", type=mujoco.mjtGeom.mjGEOM_SPHERE,
                          size=[0.003, 0, 0], pos=[R * d[0], R * d[1], IR_HEIGHT], quat=quat,
                          rgba=[1, 0.2, 0.2, 1], group=4)
        return
    _visual(body, p + "top", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.05, 0.001, 0],
            pos=[0, 0, SHELL_Z[1] + 0.001], rgba=[0.9, 0.9, 0.9, 1])
    _visual(body, p + "heading", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.015, 0.004, 0.0015],
            pos=[0.03, 0, SHELL_Z[1] + 0.002], rgba=[0.9, 0.2, 0.1, 1])
    for k, (d, quat) in enumerate(zip(_IR_DIRS, _IR_QUATS, strict=True)):
        body.add_site(name=f"{p}ir{k}", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.003, 0, 0],
                      pos=[R * d[0], R * d[1], IR_HEIGHT], quat=quat,
                      rgba=[1, 0.2, 0.2, 1], group=4)
        sensor = spec.add_sensor(name=f"{p}ir{k}", type=mujoco.mjtSensor.mjSENS_RANGEFINDER,
                                 objtype=mujoco.mjtObj.mjOBJ_SITE, objname=f"{p}ir{k}",
                                 cutoff=ir_range)
        sensor.intprm[0] = 1  # data="dist"; compile fails without it
    if fidelity == "planar":
        for side, sy in (("left", 1), ("right", -1)):
            _visual(body, f"{p}{side}_wheel", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                    size=[WHEEL_RADIUS, WHEEL_HALF_WIDTH, 0], pos=[0, sy * AXLE_TRACK / 2,
                    WHEEL_RADIUS], quat=_WHEEL_QUAT, rgba=_BLACK)
    else:  # drawn only: the chassis cannot tilt, so nothing holds it level
        for cx, name in ((CASTER_X, "caster_front"), (-CASTER_X, "caster_back")):
            _visual(body, p + name, type=mujoco.mjtGeom.mjGEOM_SPHERE,
                    size=[CASTER_RADIUS, 0, 0], pos=[cx, 0, CASTER_RADIUS], rgba=_BLACK)


def _add_wheels(spec, body, p) -> None:
    """The wheeled robot's wheel bodies, hinges and wheel actuators (the casters are
    visual-only: :func:`_add_visuals_and_ir`)."""
    wheel_quat = _WHEEL_QUAT
    for side, sy in (("left", 1), ("right", -1)):
        wheel = body.add_body(name=f"{p}{side}_wheel", pos=[0, sy * AXLE_TRACK / 2,
                              WHEEL_RADIUS], quat=wheel_quat)
        wheel.add_joint(name=p + side, type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1],
                        armature=WHEEL_ARMATURE)
        wheel.add_geom(name=f"{p}{side}_wheel", type=mujoco.mjtGeom.mjGEOM_ELLIPSOID,
                       size=[WHEEL_RADIUS, WHEEL_RADIUS, WHEEL_HALF_WIDTH],
                       contype=0, conaffinity=0, condim=3,
                       friction=list(WHEEL_FRICTION), mass=0.01, rgba=_BLACK)
        act = spec.add_actuator(name=p + side, target=p + side,
                                trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_velocity(kv=KV_WHEEL)
        act.ctrllimited = 1
        act.ctrlrange = [-MAX_WHEEL_SPEED, MAX_WHEEL_SPEED]


def add_floor_pairs(spec: mujoco.MjSpec, n: int, floor: str = "floor") -> None:
    """The wheel-floor contacts of wheeled robots 0..n-1 (names ``r<i>_``) in ``spec``: an
    explicit pair ``r<i>_<side>_floor`` per wheel, condim 3, friction :data:`WHEEL_FRICTION`
    (what MuJoCo's mixing of the floor's default friction (1, 0.005, 0.0001) and the wheel's
    gave when both had contype 1), MuJoCo's default solref/solimp, as the geom defaults.

    Explicit pairs skip the broad phase: with the wheels collidable by bits, the 2 N wheel
    bodies were broad-phase candidates (sweep and prune over 3 N bodies, ~1 ms per step at
    N = 1000) though a wheel touches nothing but the floor."""
    slide, spin, roll = WHEEL_FRICTION
    for i in range(n):
        for side in ("left", "right"):
            spec.add_pair(name=f"r{i}_{side}_floor", geomname1=floor,
                          geomname2=f"r{i}_{side}_wheel", condim=3,
                          friction=[slide, slide, spin, roll, roll])
