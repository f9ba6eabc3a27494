<!--
  The pizza-topping kitchen of the paper's case study (Section IV) around the RoDyMan-like robot.

  Table top at z = 0.75 m in front of the robot (x from 0.28 m to 0.88 m). Work areas on the table:
  left y in [0.20, 0.45], central y in [-0.12, 0.12], right y in [-0.45, -0.20], all with
  x in [0.35, 0.55]. The pizza (a fixed flat disc, r = 0.12 m) sits in the central area; four
  bottles (free bodies, r = 0.03 m, h = 0.18 m) stand in the left and right areas. The positions
  written here are placeholders: sas.sim.kitchen moves the pizza and the bottles to the positions
  its caller gives (through MjSpec) before compiling.

  The robot comes in through the include below; sas.sim.kitchen swaps it for the robot of the
  RobotDescription it is given, and adds one weld per (hand, bottle) pair, inactive at start,
  which it activates when a gripper closes within the grasp tolerance of a bottle, with the
  relative pose taken at that instant.
  Each bottle has a topping geom on the pizza, invisible until its topping has been poured.
  Collision bits: static scenery contype 1 / conaffinity 1; movable objects contype 1 /
  conaffinity 3, so they also touch the robot's hands (contype 2).
-->
<mujoco model="kitchen">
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

  <default>
    <default class="bottle">
      <geom type="cylinder" size="0.03 0.09" contype="1" conaffinity="3" density="600"
            friction="1.2 0.02 0.001"/>
    </default>
    <default class="topping">
      <geom type="cylinder" contype="0" conaffinity="0" group="1"/>
    </default>
  </default>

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

    <body name="pizza" pos="0.45 0 0.755">
      <geom name="pizza" type="cylinder" size="0.12 0.005" rgba="0.93 0.8 0.55 1" contype="1"
            conaffinity="3"/>
      <geom name="tomato_topping" class="topping" size="0.105 0.0015" pos="0 0 0.006"
            rgba="0.8 0.1 0.05 0"/>
      <geom name="cheese_topping" class="topping" size="0.09 0.0015" pos="0 0 0.008"
            rgba="1 0.95 0.6 0"/>
      <geom name="oil_topping" class="topping" size="0.07 0.0015" pos="0 0 0.010"
            rgba="0.75 0.7 0.1 0"/>
      <geom name="basil_topping" class="topping" size="0.04 0.0015" pos="0 0 0.012"
            rgba="0.1 0.55 0.15 0"/>
    </body>

    <body name="tomato" pos="0.45 0.3 0.84">
      <freejoint name="tomato"/>
      <geom name="tomato" class="bottle" rgba="0.85 0.12 0.08 1"/>
      <geom name="tomato_cap" class="bottle" size="0.012 0.01" pos="0 0 0.1" rgba="1 1 1 1"/>
    </body>
    <body name="oil" pos="0.45 -0.3 0.84">
      <freejoint name="oil"/>
      <geom name="oil" class="bottle" rgba="0.85 0.75 0.15 1"/>
      <geom name="oil_cap" class="bottle" size="0.012 0.01" pos="0 0 0.1" rgba="1 1 1 1"/>
    </body>
    <body name="cheese" pos="0.5 0.4 0.84">
      <freejoint name="cheese"/>
      <geom name="cheese" class="bottle" rgba="0.97 0.93 0.75 1"/>
      <geom name="cheese_cap" class="bottle" size="0.012 0.01" pos="0 0 0.1" rgba="0.3 0.3 0.3 1"/>
    </body>
    <body name="basil" pos="0.5 -0.4 0.84">
      <freejoint name="basil"/>
      <geom name="basil" class="bottle" rgba="0.15 0.6 0.2 1"/>
      <geom name="basil_cap" class="bottle" size="0.012 0.01" pos="0 0 0.1" rgba="1 1 1 1"/>
    </body>
  </worldbody>

</mujoco>
