<?xml version="1.0"?>
<!--
  Franka Emika Panda (arm + hand), bundled with praxis.

  Sources of every number (see crates/praxis-robot/src/bundled/README.md for the full table):
  * Joint origins, axes and the fixed frames (link8 at 0.107 m, hand yawed by -pi/4, fingers at 0.0584 m,
    grasp target at 0.105 m): the standard Franka description, identical to the panda.urdf PyBullet ships
    in pybullet_data/franka_panda (checked to 1e-9 m by tests/fixtures/panda_fk_pybullet.csv).
  * Position and velocity limits: Table 2.1 of the thesis (seed 001), which lists the limits of the
    PyBullet file; finger velocity 20 mm/s as in Table 2.1. Efforts: 87 N·m (joints 1-4), 12 N·m (5-7),
    20 N (fingers), as in the Franka description.
  * Link masses, centres of mass and inertia tensors of links 0-7: Franka's published dynamic
    identification (Gaz, Cognetti, Oliva, Robuffo Giordano, De Luca, "Dynamic Identification of the
    Franka Emika Panda Robot With Retrieval of Feasible Parameters Using Penalty-Based Optimization",
    IEEE RA-L 4(4), 2019), in the link frames of the Franka description. Hand and fingers: the
    franka_description hand (0.73 kg; fingers 0.015 kg each).
  * link8 and panda_grasptarget are virtual frames with no body of their own; they carry a nominal
    1 g so that no body of the physics is massless (0.1 % of the hand's mass).
  * Collision geometry: hand-tuned capsules/boxes after Franka's self-collision model (cylinders
    capped by spheres), trimmed so the rest pose is collision-free and no link can reach below the
    floor while the arm stands upright.
  * The second finger is an independent joint (PyBullet's file marks it as a mimic, which PyBullet
    ignores; the thesis actuates 9 DoF).
-->
<robot name="panda">
  <link name="panda_link0">
    <inertial>
      <origin xyz="-0.041018 -0.00014 0.049974" rpy="0 0 0"/>
      <mass value="0.629769"/>
      <inertia ixx="0.00315" ixy="8.2904e-07" ixz="0.00015" iyy="0.00388" iyz="8.2299e-06" izz="0.004285"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.075 0 0.07" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.06" length="0.03"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint1" type="revolute">
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" velocity="2.175" effort="87"/>
  </joint>
  <link name="panda_link1">
    <inertial>
      <origin xyz="0.003875 0.002081 -0.04762" rpy="0 0 0"/>
      <mass value="4.970684"/>
      <inertia ixx="0.70337" ixy="-0.000139" ixz="0.006772" iyy="0.70661" iyz="0.019169" izz="0.009117"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><capsule radius="0.06" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint2" type="revolute">
    <origin xyz="0 0 0" rpy="-1.57079632679 0 0"/>
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.8326" upper="1.8326" velocity="2.175" effort="87"/>
  </joint>
  <link name="panda_link2">
    <inertial>
      <origin xyz="-0.003141 -0.02872 0.003495" rpy="0 0 0"/>
      <mass value="0.646926"/>
      <inertia ixx="0.007962" ixy="-0.003925" ixz="0.010254" iyy="0.02811" iyz="0.000704" izz="0.025995"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><capsule radius="0.06" length="0.12"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint3" type="revolute">
    <origin xyz="0 -0.316 0" rpy="1.57079632679 0 0"/>
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" velocity="2.175" effort="87"/>
  </joint>
  <link name="panda_link3">
    <inertial>
      <origin xyz="0.027518 0.039252 -0.066502" rpy="0 0 0"/>
      <mass value="3.228604"/>
      <inertia ixx="0.037242" ixy="-0.004761" ixz="-0.011396" iyy="0.036155" iyz="-0.012805" izz="0.01083"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.145" rpy="0 0 0"/>
      <geometry><capsule radius="0.06" length="0.15"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint4" type="revolute">
    <origin xyz="0.0825 0 0" rpy="1.57079632679 0 0"/>
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1416" upper="0.0" velocity="2.175" effort="87"/>
  </joint>
  <link name="panda_link4">
    <inertial>
      <origin xyz="-0.05317 0.104419 0.027454" rpy="0 0 0"/>
      <mass value="3.587895"/>
      <inertia ixx="0.025853" ixy="0.007796" ixz="-0.001332" iyy="0.019552" iyz="0.008641" izz="0.028323"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><capsule radius="0.06" length="0.12"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint5" type="revolute">
    <origin xyz="-0.0825 0.384 0" rpy="-1.57079632679 0 0"/>
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" velocity="2.61" effort="12"/>
  </joint>
  <link name="panda_link5">
    <inertial>
      <origin xyz="-0.011953 0.041065 -0.038437" rpy="0 0 0"/>
      <mass value="1.225946"/>
      <inertia ixx="0.035549" ixy="-0.002117" ixz="-0.004037" iyy="0.029474" iyz="0.000229" izz="0.008627"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.27" rpy="0 0 0"/>
      <geometry><capsule radius="0.06" length="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.08 -0.13" rpy="0 0 0"/>
      <geometry><capsule radius="0.025" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint6" type="revolute">
    <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0873" upper="3.8223" velocity="2.61" effort="12"/>
  </joint>
  <link name="panda_link6">
    <inertial>
      <origin xyz="0.060149 -0.014117 -0.010517" rpy="0 0 0"/>
      <mass value="1.666555"/>
      <inertia ixx="0.001964" ixy="0.000109" ixz="-0.001158" iyy="0.004354" iyz="0.000341" izz="0.005433"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><capsule radius="0.05" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint7" type="revolute">
    <origin xyz="0.088 0 0" rpy="1.57079632679 0 0"/>
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" velocity="2.61" effort="12"/>
  </joint>
  <link name="panda_link7">
    <inertial>
      <origin xyz="0.010517 -0.004252 0.061597" rpy="0 0 0"/>
      <mass value="0.735522"/>
      <inertia ixx="0.012516" ixy="-0.000428" ixz="-0.001196" iyy="0.010027" iyz="-0.000741" izz="0.004815"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><capsule radius="0.04" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint8" type="fixed">
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
  </joint>
  <link name="panda_link8">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>
  <joint name="panda_hand_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 -0.785398163397"/>
    <parent link="panda_link8"/>
    <child link="panda_hand"/>
  </joint>
  <link name="panda_hand">
    <inertial>
      <origin xyz="-0.01 0 0.03" rpy="0 0 0"/>
      <mass value="0.73"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0025" iyz="0" izz="0.0017"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.035" rpy="1.5707963267948966 0 0"/>
      <geometry><capsule radius="0.03" length="0.1"/></geometry>
    </collision>
  </link>
  <joint name="panda_finger_joint1" type="prismatic">
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="0.04" velocity="0.02" effort="20"/>
  </joint>
  <link name="panda_leftfinger">
    <inertial>
      <origin xyz="0 0.01 0.027" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.375e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="7.5e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0.01 0.027" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.054"/></geometry>
    </collision>
  </link>
  <joint name="panda_finger_joint2" type="prismatic">
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.0" upper="0.04" velocity="0.02" effort="20"/>
  </joint>
  <link name="panda_rightfinger">
    <inertial>
      <origin xyz="0 -0.01 0.027" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.375e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="7.5e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.01 0.027" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.054"/></geometry>
    </collision>
  </link>
  <joint name="panda_grasptarget_hand" type="fixed">
    <origin xyz="0 0 0.105" rpy="0 0 0"/>
    <parent link="panda_hand"/>
    <child link="panda_grasptarget"/>
  </joint>
  <link name="panda_grasptarget">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>
</robot>
