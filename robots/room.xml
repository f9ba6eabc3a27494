<!--
  A bare room around the RoDyMan-like robot: floor, lights, cameras and a table. The objects on
  the table come from a scene file (ltm/*.scene.toml): sas.sim.scene_spec adds one body per
  object of the scene (its shape, size, mass, colour and parts) through MjSpec before
  compiling, and one weld per (hand, graspable object) pair, inactive at start, which the kitchen
  activates when a gripper closes within the grasp tolerance of that object.

  Table top at z = 0.75 m in front of the robot (x from 0.28 m to 0.88 m, y from -0.6 m to
  0.6 m); a scene's table_height_m must be this height.

  The robot comes in through the include below; sas.sim.scene_spec swaps it for the robot of
  the RobotDescription it is given. Collision bits: static scenery contype 1 / conaffinity 1;
  a scene's objects contype 1 / conaffinity 3, so they also touch the robot's hands (contype 2).
-->
<mujoco model="room">
  <include file="rodyman.xml"/>

  <visual>
    <global offwidth="1280" offheight="960"/>
    <quality shadowsize="0"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.75 0.82 0.9" rgb2="0.97 0.97 0.97"
             width="256" height="256"/>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.82 0.8 0.76" rgb2="0.7 0.68 0.64"
             width="256" height="256"/>
    <material name="floor" texture="floor" texrepeat="6 6"/>
  </asset>

  <worldbody>
    <light name="sun" pos="0.5 0 3" dir="0 0 -1" directional="true" castshadow="false"/>
    <light name="fill" pos="2 1 2.5" dir="-1 -0.5 -1" castshadow="false" diffuse="0.4 0.4 0.4"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="floor" contype="1" conaffinity="1"/>
    <camera name="overview" pos="1.9 0 1.75" xyaxes="0 1 0 -0.55 0 0.835" fovy="50"/>
    <camera name="top" pos="0.45 0 2.2" xyaxes="0 1 0 -1 0 0" fovy="45"/>

    <body name="table" pos="0.58 0 0.375">
      <geom name="table" type="box" size="0.3 0.6 0.375" rgba="0.6 0.45 0.3 1" contype="1"
            conaffinity="1"/>
    </body>
  </worldbody>

</mujoco>
