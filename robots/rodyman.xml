<!--
  A RoDyMan-like dual-arm humanoid written for sas (not the real robot's CAD).

  Kinematics follow the paper's retargeting values (Section III-A): the torso frame sits on a fixed
  pedestal, with 2 DoF (yaw about z, then pitch about y); each shoulder is at
  p_s = [0, +-0.1081, 0.254] m from the torso frame; upper arm l_a = 0.350 m, forearm
  l_fa = 0.305 m; 7-DoF arms (shoulder pitch/roll/yaw, elbow, wrist yaw/pitch/roll); a 2-DoF head
  with a camera; one parallel two-finger gripper per hand (two slide joints, two position
  actuators that open and close together).

  Frames used by sas (bodies, not sites: Pinocchio's MJCF parser is checked on bodies):
    <arm>_hand_tcp   tool centre point between the fingertips; x = approach direction,
                     y = finger closing direction, z = x cross y
    <arm>_forearm    its origin is the elbow (used by the elbow-sphere task)
    torso            the torso frame (after yaw and pitch)

  The robot base is the world origin facing +x; the left arm is on +y. Masses and inertias are
  those of light aluminium links; every robot body has gravity compensation and every joint some
  armature, so that the position actuators track to sub-millimetre at dt = 2 ms. Collision
  geometry is light: robot geoms collide only with movable objects (contype 2), never with the
  robot itself or the table.
-->
<mujoco model="rodyman">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast"/>

  <default>
    <default class="robot">
      <joint armature="0.05" damping="1.0"/>
      <geom contype="0" conaffinity="0" rgba="0.75 0.77 0.8 1" density="0"/>
      <position kp="4000" kv="120"/>
      <default class="link">
        <geom type="capsule" size="0.04"/>
      </default>
      <default class="wrist">
        <joint armature="0.02" damping="0.3"/>
        <position kp="800" kv="20"/>
      </default>
      <default class="torso">
        <joint armature="0.2" damping="5"/>
        <position kp="20000" kv="1000"/>
      </default>
      <default class="head">
        <joint armature="0.01" damping="0.5"/>
        <position kp="100" kv="5"/>
      </default>
      <default class="finger">
        <joint type="slide" armature="0.01" damping="2" range="0 0.02"/>
        <geom type="box" size="0.006 0.008 0.04" contype="2" conaffinity="0" friction="1.5 0.02 0.001"
              rgba="0.2 0.2 0.22 1"/>
        <position kp="400" kv="15" ctrlrange="0 0.02"/>
      </default>
      <default class="hand">
        <geom type="box" contype="2" conaffinity="0" rgba="0.3 0.3 0.33 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="pedestal" childclass="robot">
      <geom name="pedestal" type="cylinder" size="0.11 0.39" pos="0 0 0.39" rgba="0.35 0.35 0.4 1"/>
      <body name="torso_yaw_link" pos="0 0 0.80" gravcomp="1">
        <inertial pos="0 0 0" mass="2.0" diaginertia="0.01 0.01 0.01"/>
        <joint name="torso_yaw" class="torso" axis="0 0 1" range="-1.3 1.3"/>
        <geom type="cylinder" size="0.10 0.02" rgba="0.35 0.35 0.4 1"/>
        <body name="torso" gravcomp="1">
          <inertial pos="0 0 0.15" mass="8.0" diaginertia="0.15 0.12 0.06"/>
          <joint name="torso_pitch" class="torso" axis="0 1 0" range="-0.3 0.8"/>
          <geom name="chest" type="capsule" fromto="0 0 0.06 0 0 0.24" size="0.1"/>
          <geom name="shoulders" type="capsule" fromto="0 -0.1081 0.254 0 0.1081 0.254" size="0.05"/>
          <body name="head_yaw_link" pos="0 0 0.36" gravcomp="1">
            <inertial pos="0 0 0" mass="0.3" diaginertia="0.001 0.001 0.001"/>
            <joint name="head_yaw" class="head" axis="0 0 1" range="-1.2 1.2"/>
            <geom type="cylinder" size="0.025 0.03" pos="0 0 -0.03"/>
            <body name="head" pos="0 0 0.05" gravcomp="1">
              <inertial pos="0 0 0" mass="1.0" diaginertia="0.004 0.004 0.004"/>
              <joint name="head_pitch" class="head" axis="0 1 0" range="-0.4 1.0"/>
              <geom name="head" type="sphere" size="0.09" rgba="0.85 0.86 0.9 1"/>
              <geom name="visor" type="box" size="0.02 0.07 0.025" pos="0.08 0 0.01" rgba="0.1 0.1 0.15 1"/>
              <camera name="head_camera" pos="0.1 0 0.01" xyaxes="0 -1 0 0 0 1" fovy="70"/>
            </body>
          </body>

          <body name="left_shoulder_link" pos="0 0.1081 0.254" gravcomp="1">
            <inertial pos="0 0 0" mass="0.8" diaginertia="0.002 0.002 0.002"/>
            <joint name="left_shoulder_pitch" axis="0 1 0" range="-3.0 1.0"/>
            <body name="left_shoulder_roll_link" gravcomp="1">
              <inertial pos="0 0 0" mass="0.5" diaginertia="0.001 0.001 0.001"/>
              <joint name="left_shoulder_roll" axis="1 0 0" range="-1.3 2.6"/>
              <geom type="sphere" size="0.055"/>
              <body name="left_upper_arm" gravcomp="1">
                <inertial pos="0 0 -0.175" mass="1.8" diaginertia="0.02 0.02 0.002"/>
                <joint name="left_shoulder_yaw" axis="0 0 1" range="-2.6 2.6"/>
                <geom class="link" fromto="0 0 0 0 0 -0.35"/>
                <body name="left_forearm" pos="0 0 -0.35" gravcomp="1">
                  <inertial pos="0 0 -0.15" mass="1.2" diaginertia="0.01 0.01 0.001"/>
                  <joint name="left_elbow" axis="0 1 0" range="-2.6 0.0"/>
                  <geom class="link" fromto="0 0 0 0 0 -0.305" size="0.035"/>
                  <body name="left_wrist_yaw_link" pos="0 0 -0.305" gravcomp="1">
                    <inertial pos="0 0 0" mass="0.2" diaginertia="0.0002 0.0002 0.0002"/>
                    <joint name="left_wrist_yaw" class="wrist" axis="0 0 1" range="-2.8 2.8"/>
                    <body name="left_wrist_pitch_link" gravcomp="1">
                      <inertial pos="0 0 0" mass="0.2" diaginertia="0.0002 0.0002 0.0002"/>
                      <joint name="left_wrist_pitch" class="wrist" axis="0 1 0" range="-1.5 1.5"/>
                      <geom type="sphere" size="0.035"/>
                      <body name="left_hand" gravcomp="1">
                        <inertial pos="0 0 -0.05" mass="0.4" diaginertia="0.0008 0.0008 0.0004"/>
                        <joint name="left_wrist_roll" class="wrist" axis="1 0 0" range="-2.8 2.8"/>
                        <geom class="hand" name="left_palm" size="0.03 0.05 0.015" pos="0 0 -0.045"/>
                        <body name="left_finger_a" pos="0 0.05 -0.10" gravcomp="1">
                          <inertial pos="0 0 0" mass="0.05" diaginertia="0.00003 0.00003 0.00003"/>
                          <joint name="left_finger_a" class="finger" axis="0 -1 0"/>
                          <geom class="finger" name="left_finger_a"/>
                        </body>
                        <body name="left_finger_b" pos="0 -0.05 -0.10" gravcomp="1">
                          <inertial pos="0 0 0" mass="0.05" diaginertia="0.00003 0.00003 0.00003"/>
                          <joint name="left_finger_b" class="finger" axis="0 1 0"/>
                          <geom class="finger" name="left_finger_b"/>
                        </body>
                        <body name="left_hand_tcp" pos="0 0 -0.10" quat="0.70710678 0 0.70710678 0">
                          <inertial pos="0 0 0" mass="0.001" diaginertia="1e-7 1e-7 1e-7"/>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>

          <body name="right_shoulder_link" pos="0 -0.1081 0.254" gravcomp="1">
            <inertial pos="0 0 0" mass="0.8" diaginertia="0.002 0.002 0.002"/>
            <joint name="right_shoulder_pitch" axis="0 1 0" range="-3.0 1.0"/>
            <body name="right_shoulder_roll_link" gravcomp="1">
              <inertial pos="0 0 0" mass="0.5" diaginertia="0.001 0.001 0.001"/>
              <joint name="right_shoulder_roll" axis="1 0 0" range="-2.6 1.3"/>
              <geom type="sphere" size="0.055"/>
              <body name="right_upper_arm" gravcomp="1">
                <inertial pos="0 0 -0.175" mass="1.8" diaginertia="0.02 0.02 0.002"/>
                <joint name="right_shoulder_yaw" axis="0 0 1" range="-2.6 2.6"/>
                <geom class="link" fromto="0 0 0 0 0 -0.35"/>
                <body name="right_forearm" pos="0 0 -0.35" gravcomp="1">
                  <inertial pos="0 0 -0.15" mass="1.2" diaginertia="0.01 0.01 0.001"/>
                  <joint name="right_elbow" axis="0 1 0" range="-2.6 0.0"/>
                  <geom class="link" fromto="0 0 0 0 0 -0.305" size="0.035"/>
                  <body name="right_wrist_yaw_link" pos="0 0 -0.305" gravcomp="1">
                    <inertial pos="0 0 0" mass="0.2" diaginertia="0.0002 0.0002 0.0002"/>
                    <joint name="right_wrist_yaw" class="wrist" axis="0 0 1" range="-2.8 2.8"/>
                    <body name="right_wrist_pitch_link" gravcomp="1">
                      <inertial pos="0 0 0" mass="0.2" diaginertia="0.0002 0.0002 0.0002"/>
                      <joint name="right_wrist_pitch" class="wrist" axis="0 1 0" range="-1.5 1.5"/>
                      <geom type="sphere" size="0.035"/>
                      <body name="right_hand" gravcomp="1">
                        <inertial pos="0 0 -0.05" mass="0.4" diaginertia="0.0008 0.0008 0.0004"/>
                        <joint name="right_wrist_roll" class="wrist" axis="1 0 0" range="-2.8 2.8"/>
                        <geom class="hand" name="right_palm" size="0.03 0.05 0.015" pos="0 0 -0.045"/>
                        <body name="right_finger_a" pos="0 0.05 -0.10" gravcomp="1">
                          <inertial pos="0 0 0" mass="0.05" diaginertia="0.00003 0.00003 0.00003"/>
                          <joint name="right_finger_a" class="finger" axis="0 -1 0"/>
                          <geom class="finger" name="right_finger_a"/>
                        </body>
                        <body name="right_finger_b" pos="0 -0.05 -0.10" gravcomp="1">
                          <inertial pos="0 0 0" mass="0.05" diaginertia="0.00003 0.00003 0.00003"/>
                          <joint name="right_finger_b" class="finger" axis="0 1 0"/>
                          <geom class="finger" name="right_finger_b"/>
                        </body>
                        <body name="right_hand_tcp" pos="0 0 -0.10" quat="0.70710678 0 0.70710678 0">
                          <inertial pos="0 0 0" mass="0.001" diaginertia="1e-7 1e-7 1e-7"/>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position class="torso" name="torso_yaw" joint="torso_yaw" ctrlrange="-1.3 1.3"/>
    <position class="torso" name="torso_pitch" joint="torso_pitch" ctrlrange="-0.3 0.8"/>
    <position class="head" name="head_yaw" joint="head_yaw" ctrlrange="-1.2 1.2"/>
    <position class="head" name="head_pitch" joint="head_pitch" ctrlrange="-0.4 1.0"/>
    <position class="robot" name="left_shoulder_pitch" joint="left_shoulder_pitch" ctrlrange="-3.0 1.0"/>
    <position class="robot" name="left_shoulder_roll" joint="left_shoulder_roll" ctrlrange="-1.3 2.6"/>
    <position class="robot" name="left_shoulder_yaw" joint="left_shoulder_yaw" ctrlrange="-2.6 2.6"/>
    <position class="robot" name="left_elbow" joint="left_elbow" ctrlrange="-2.6 0.0"/>
    <position class="wrist" name="left_wrist_yaw" joint="left_wrist_yaw" ctrlrange="-2.8 2.8"/>
    <position class="wrist" name="left_wrist_pitch" joint="left_wrist_pitch" ctrlrange="-1.5 1.5"/>
    <position class="wrist" name="left_wrist_roll" joint="left_wrist_roll" ctrlrange="-2.8 2.8"/>
    <position class="finger" name="left_finger_a" joint="left_finger_a"/>
    <position class="finger" name="left_finger_b" joint="left_finger_b"/>
    <position class="robot" name="right_shoulder_pitch" joint="right_shoulder_pitch" ctrlrange="-3.0 1.0"/>
    <position class="robot" name="right_shoulder_roll" joint="right_shoulder_roll" ctrlrange="-2.6 1.3"/>
    <position class="robot" name="right_shoulder_yaw" joint="right_shoulder_yaw" ctrlrange="-2.6 2.6"/>
    <position class="robot" name="right_elbow" joint="right_elbow" ctrlrange="-2.6 0.0"/>
    <position class="wrist" name="right_wrist_yaw" joint="right_wrist_yaw" ctrlrange="-2.8 2.8"/>
    <position class="wrist" name="right_wrist_pitch" joint="right_wrist_pitch" ctrlrange="-1.5 1.5"/>
    <position class="wrist" name="right_wrist_roll" joint="right_wrist_roll" ctrlrange="-2.8 2.8"/>
    <position class="finger" name="right_finger_a" joint="right_finger_a"/>
    <position class="finger" name="right_finger_b" joint="right_finger_b"/>
  </actuator>
</mujoco>
