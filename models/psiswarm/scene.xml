<!-- One PsiSwarm-like robot alone on a floor:
     python -m mujoco.viewer --mjcf models/psiswarm/scene.xml -->
<mujoco model="psiswarm_scene">
  <include file="robot_wheeled.xml"/>
  <visual>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.8 0.8 0.8" rgb2="0.7 0.7 0.7" width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="8 8"/>
  </asset>
  <worldbody>
    <geom name="floor" type="plane" size="0.5 0.5 0.05" material="grid" contype="1" conaffinity="1"/>
    <light pos="0 0 1" dir="0 0 -1"/>
    <camera name="top" pos="0 0 0.6" xyaxes="1 0 0 0 1 0"/>
  </worldbody>
  <contact>
    <pair geom1="floor" geom2="left_wheel" condim="3" friction="1 1 0.005 0.0001 0.0001"/>
    <pair geom1="floor" geom2="right_wheel" condim="3" friction="1 1 0.005 0.0001 0.0001"/>
  </contact>
</mujoco>
