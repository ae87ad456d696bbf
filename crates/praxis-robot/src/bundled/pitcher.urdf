<?xml version="1.0"?>
<!--
  The pitcher: a teen-sized humanoid's upper body for the pitching game of seed 000
  (the paper's robot is 95 cm tall, 9.6 kg, 26 DoF; the pitch uses four motors).

  Only the joints a pitch moves are modelled, with simple primitives:
  * pitcher_waist       yaw (z) of the torso on the fixed legs/pelvis: "angle 1", the waist
                        turning angle w of the paper; positive turns the robot to its left.
  * pitcher_shoulder    pitch (y) of the right arm: at 0 the arm points straight up; positive
                        swings it forward. The overhand swing runs from the wind-up angle
                        (arm behind the head) forward at the commanded "velocity"; the ball is
                        released when it passes "angle 2".
  * pitcher_elbow       pitch (y) of the forearm relative to the upper arm, held during the
                        swing at "angle 3" (negative: the forearm trails the upper arm).
  The hand and the ball seat (centre of the held ball) are fixed frames.

  Dimensions follow a 95 cm robot: pelvis/waist axis at 0.50 m, shoulder at 0.76 m and
  0.15 m to the right of the waist axis, upper arm 0.20 m, forearm 0.17 m, ball seat 0.05 m
  beyond the wrist (0.42 m from the shoulder with the elbow straight). Masses (torso 2.6 kg,
  upper arm 0.35 kg, forearm 0.22 kg, hand 0.10 kg) are those of aluminium servo brackets with
  their motors; inertias are those of the collision primitives with these masses.
  Limits: waist +-40 deg, shoulder +-160 deg, elbow -100..0 deg; speeds and efforts of
  high-torque hobby servos driven at 2-3 times their nominal speed, which a pitch needs.
-->
<robot name="pitcher">
  <link name="pitcher_base">
    <inertial>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.128" ixy="0" ixz="0" iyy="0.115" iyz="0" izz="0.035"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><box size="0.16 0.26 0.48"/></geometry>
    </collision>
  </link>
  <joint name="pitcher_waist" type="revolute">
    <origin xyz="0 0 0.50" rpy="0 0 0"/>
    <parent link="pitcher_base"/>
    <child link="pitcher_torso"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6981" upper="0.6981" velocity="4.0" effort="25"/>
  </joint>
  <link name="pitcher_torso">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="2.6"/>
      <inertia ixx="0.0295" ixy="0" ixz="0" iyy="0.0201" iyz="0" izz="0.0156"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.14" rpy="0 0 0"/>
      <geometry><box size="0.12 0.24 0.28"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.36" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>
  <joint name="pitcher_shoulder" type="revolute">
    <origin xyz="0 -0.15 0.26" rpy="0 0 0"/>
    <parent link="pitcher_torso"/>
    <child link="pitcher_upper_arm"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.7925" upper="2.7925" velocity="18.0" effort="14"/>
  </joint>
  <link name="pitcher_upper_arm">
    <inertial>
      <origin xyz="0 0 0.10" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.00128" ixy="0" ixz="0" iyy="0.00128" iyz="0" izz="0.00016"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.10" rpy="0 0 0"/>
      <geometry><capsule radius="0.03" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="pitcher_elbow" type="revolute">
    <origin xyz="0 0 0.20" rpy="0 0 0"/>
    <parent link="pitcher_upper_arm"/>
    <child link="pitcher_forearm"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.7453" upper="0.0" velocity="8.0" effort="8"/>
  </joint>
  <link name="pitcher_forearm">
    <inertial>
      <origin xyz="0 0 0.085" rpy="0 0 0"/>
      <mass value="0.22"/>
      <inertia ixx="0.00058" ixy="0" ixz="0" iyy="0.00058" iyz="0" izz="0.00007"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.085" rpy="0 0 0"/>
      <geometry><capsule radius="0.025" length="0.12"/></geometry>
    </collision>
  </link>
  <joint name="pitcher_wrist" type="fixed">
    <origin xyz="0 0 0.17" rpy="0 0 0"/>
    <parent link="pitcher_forearm"/>
    <child link="pitcher_hand"/>
  </joint>
  <link name="pitcher_hand">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.10"/>
      <inertia ixx="0.00005" ixy="0" ixz="0" iyy="0.00005" iyz="0" izz="0.00005"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
  <joint name="pitcher_grip" type="fixed">
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <parent link="pitcher_hand"/>
    <child link="pitcher_ball_seat"/>
  </joint>
  <link name="pitcher_ball_seat">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-7" ixy="0" ixz="0" iyy="1e-7" iyz="0" izz="1e-7"/>
    </inertial>
  </link>
</robot>
