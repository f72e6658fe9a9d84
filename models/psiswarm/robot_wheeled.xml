<!--
  PsiSwarm-like disc robot, wheeled fidelity.  A template: swarm_mj.world.arena loads it with
  MjSpec.from_file and attaches one copy per robot (prefix "r<i>_").  Loadable on its own;
  view it with: python -m mujoco.viewer --mjcf models/psiswarm/scene.xml

  Body frame: origin on the floor under the disc centre, +x forward, z up.
  Shell: cylinder radius 0.054 m (diameter 0.108 m), spans z = 0.005 .. 0.040 m.
  Wheels: radius 0.015 m, axle track 0.090 m (wheel centres at y = +-0.045), inside the shell's
  footprint, so a horizontal ray at the IR height (z = 0.035) hits a robot's shell first.
  IR: 8 rangefinder sites on the rim (r = 0.054, z = 0.035, above the wheel tops at 0.030) pointing outward, at
  +18, +54, +90, +144, -144, -90, -54, -18 degrees (ir0..ir7, counter-clockwise from front-left);
  cutoff = IR range (0.05 m here; the arena builder rewrites it from WorldConfig.ir_range).
  Only the sensor's own body is skipped by a rangefinder, so the sites sit on the rim and all
  child bodies (wheels) are inside the rim, behind the ray's origin.
  Top speed 0.2 m/s = max wheel speed 13.333 rad/s x wheel radius 0.015 m.
  The chassis slides in x, y, z and turns about z (no roll, no pitch), on its two wheels alone;
  the casters are drawn only. The wheels collide with nothing by their bits: a scene pairs each
  with its floor (<contact><pair>, as scene.xml and swarm_mj.world.robot.add_floor_pairs do).
-->
<mujoco model="psiswarm_wheeled">
  <compiler angle="radian"/>
  <option timestep="0.01" integrator="implicitfast"/>
  <default>
    <default class="psiswarm">
      <geom contype="2" conaffinity="2" condim="3" friction="0.5 0.005 0.0001" rgba="0.15 0.15 0.18 1"/>
      <site type="sphere" size="0.002" rgba="1 0.2 0.2 1" group="4"/>
      <default class="ir">
        <site type="sphere" size="0.003" rgba="1 0.2 0.2 1" group="4"/>
      </default>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="1" mass="0"/>
      </default>
    </default>
    <default class="floor_contact">
      <!-- wheels touch the floor through explicit pairs only, never robots or walls -->
      <geom contype="0" conaffinity="0" rgba="0.05 0.05 0.05 1"/>
      <default class="wheel">
        <geom type="ellipsoid" size="0.015 0.015 0.004" friction="1.0 0.005 0.0001" mass="0.01"/>
      </default>
      <default class="caster">
        <geom type="sphere" size="0.005" group="1" mass="0"/>
      </default>
    </default>
  </default>
  <worldbody>
    <!-- Wheeled: a body that slides in x, y, z and turns about z, on two hinge wheels
         (velocity actuators) with friction contacts on the floor; the casters are drawn
         only (nothing to hold level without roll and pitch). -->
    <body name="robot" childclass="psiswarm">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="y" type="slide" axis="0 1 0"/>
      <joint name="z" type="slide" axis="0 0 1"/>
      <joint name="yaw" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0.02" mass="0.25" diaginertia="0.000205 0.000205 0.000365"/>
      <geom name="shell" type="cylinder" size="0.054 0.0175" pos="0 0 0.0225" mass="0"/>
      <geom name="top" class="visual" type="cylinder" size="0.05 0.001" pos="0 0 0.041" rgba="0.9 0.9 0.9 1"/>
      <geom name="heading" class="visual" type="box" size="0.015 0.004 0.0015" pos="0.03 0 0.042" rgba="0.9 0.2 0.1 1"/>
      <geom name="caster_front" class="caster" pos="0.04 0 0.005"/>
      <geom name="caster_back" class="caster" pos="-0.04 0 0.005"/>
      <site name="ir0" class="ir" pos="0.051357 0.016687 0.035" zaxis="0.951057 0.309017 0"/>
      <site name="ir1" class="ir" pos="0.031740 0.043687 0.035" zaxis="0.587785 0.809017 0"/>
      <site name="ir2" class="ir" pos="0.000000 0.054000 0.035" zaxis="0.000000 1.000000 0"/>
      <site name="ir3" class="ir" pos="-0.043687 0.031740 0.035" zaxis="-0.809017 0.587785 0"/>
      <site name="ir4" class="ir" pos="-0.043687 -0.031740 0.035" zaxis="-0.809017 -0.587785 0"/>
      <site name="ir5" class="ir" pos="0.000000 -0.054000 0.035" zaxis="0.000000 -1.000000 0"/>
      <site name="ir6" class="ir" pos="0.031740 -0.043687 0.035" zaxis="0.587785 -0.809017 0"/>
      <site name="ir7" class="ir" pos="0.051357 -0.016687 0.035" zaxis="0.951057 -0.309017 0"/>
      <body name="left_wheel" pos="0 0.045 0.015" zaxis="0 1 0">
        <joint name="left" type="hinge" axis="0 0 1" armature="0.0001"/>
        <geom name="left_wheel" class="wheel"/>
      </body>
      <body name="right_wheel" pos="0 -0.045 0.015" zaxis="0 1 0">
        <joint name="right" type="hinge" axis="0 0 1" armature="0.0001"/>
        <geom name="right_wheel" class="wheel"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <velocity name="left" joint="left" kv="0.02" ctrlrange="-13.333333 13.333333"/>
    <velocity name="right" joint="right" kv="0.02" ctrlrange="-13.333333 13.333333"/>
  </actuator>
  <sensor>
    <rangefinder name="ir0" site="ir0" cutoff="0.05"/>
    <rangefinder name="ir1" site="ir1" cutoff="0.05"/>
    <rangefinder name="ir2" site="ir2" cutoff="0.05"/>
    <rangefinder name="ir3" site="ir3" cutoff="0.05"/>
    <rangefinder name="ir4" site="ir4" cutoff="0.05"/>
    <rangefinder name="ir5" site="ir5" cutoff="0.05"/>
    <rangefinder name="ir6" site="ir6" cutoff="0.05"/>
    <rangefinder name="ir7" site="ir7" cutoff="0.05"/>
  </sensor>
</mujoco>
