"""The PsiSwarm-like robot's numbers: dimensions, IR sensors, speed, mass, actuator
gains and collision bits. Plain Python and numpy, no MuJoCo: the config's checks
(:mod:`swarm_mj.config.feasibility`) read them, and so does the MuJoCo builder
(:mod:`swarm_mj.world.robot`).

Body frame: origin on the floor under the disc centre, +x forward, z up.

=============  ====================================================================
shell          cylinder, radius 0.054 m (diameter 0.108 m), z = 0.005 .. 0.040 m
wheels         radius 0.015 m, axle track 0.090 m (centres at y = +-0.045, z = 0.015):
               inside the shell's footprint, so a horizontal ray at IR height hits the
               shell of another robot before anything else
IR sensors     8 rangefinder sites on the rim (r = 0.054, z = 0.035), pointing outward at
               +18, +54, +90, +144, -144, -90, -54, -18 degrees (ir0..ir7,
               counter-clockwise from front-left): a quasi-regular ring, denser at the front
top speed      0.2 m/s = max wheel speed 13.333 rad/s x wheel radius 0.015 m
mass           0.25 kg chassis (+ 2 x 0.01 kg wheels when wheeled)
=============  ====================================================================
"""

from __future__ import annotations

import numpy as np

ROBOT_RADIUS = 0.054
SHELL_Z = (0.005, 0.040)
WHEEL_RADIUS = 0.015
WHEEL_HALF_WIDTH = 0.004
AXLE_TRACK = 0.090
TOP_SPEED = 0.2
MAX_WHEEL_SPEED = TOP_SPEED / WHEEL_RADIUS
IR_HEIGHT = 0.035  # above the wheels (top at 0.030), below the shell top (0.040)
IR_ANGLES_DEG = (18.0, 54.0, 90.0, 144.0, -144.0, -90.0, -54.0, -18.0)
IR_ANGLES = np.radians(np.array(IR_ANGLES_DEG))
N_IR = len(IR_ANGLES_DEG)
IR_RANGE_DEFAULT = 0.05  # m, the cutoff written in the templates
MASS = 0.25
INERTIA = (0.000205, 0.000205, 0.000365)  # ~ uniform disc, m r^2 / 2 about z
CASTER_RADIUS = 0.005
CASTER_X = 0.04

#: Velocity-actuator gains. Planar: N/(m/s) on the slides, N m/(rad/s) on yaw.
#: Wheeled: N m/(rad/s) on each wheel hinge.
KV_PLANAR_XY = 25.0
KV_PLANAR_YAW = 0.04
KV_WHEEL = 0.02
#: Wheel hinge armature, kg m^2. With KV_WHEEL the wheel servo's time constant is
#: (armature + wheel inertia) / KV_WHEEL ~ 5.5 ms: well under the 0.1 s control period, and
#: not far under the 0.01 s wheeled timestep (at 1e-5, 0.55 ms, the servo made the robots
#: creep at 0.01 s; they came to rest only at 0.004 s).
WHEEL_ARMATURE = 1e-4

#: Collision bits: contype/conaffinity 1 = floor contacts, 2 = robot/wall/obstacle contacts.
#: The wheels have neither: each touches the floor through an explicit contact pair
#: (:func:`swarm_mj.world.robot.add_floor_pairs`), so the 2 N wheel bodies stay out of
#: MuJoCo's broad phase.
FLOOR_BIT = 1
BODY_BIT = 2
#: Wheel-floor friction (sliding, torsional, rolling): the pairs' friction, and the wheel
#: geoms' (which collide with nothing by themselves).
WHEEL_FRICTION = (1.0, 0.005, 0.0001)
