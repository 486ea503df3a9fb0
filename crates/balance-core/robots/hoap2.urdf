<?xml version="1.0"?>
<!-- HOAP-2-like small humanoid (25 DoF, 7 kg) for balance-control experiments.
     Generated from a table of link boxes; every inertia is that of a solid box
     (mass m, edges a, b, c: Ixx = m(b^2+c^2)/12, ...) about the box centre.
     Not Fujitsu data: see README.md next to this file for every number. -->
<robot name="hoap2">
  <link name="pelvis">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="1.537500e-03" ixy="0" ixz="0" iyy="7.500000e-04" iyz="0" izz="1.747500e-03"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.13 0.06"/></geometry>
    </visual>
  </link>
  <link name="torso">
    <inertial>
      <origin xyz="-0.005 0 0.06" rpy="0 0 0"/>
      <mass value="1.73"/>
      <inertia ixx="4.180833e-03" ixy="0" ixz="0" iyy="2.667083e-03" iyz="0" izz="3.359083e-03"/>
    </inertial>
    <visual>
      <origin xyz="-0.005 0 0.06" rpy="0 0 0"/>
      <geometry><box size="0.08 0.13 0.11"/></geometry>
    </visual>
  </link>
  <link name="neck_link">
    <inertial>
      <origin xyz="0 0 0.0075" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="3.541667e-06" ixy="0" ixz="0" iyy="3.541667e-06" iyz="0" izz="5.208333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0075" rpy="0 0 0"/>
      <geometry><box size="0.025 0.025 0.015"/></geometry>
    </visual>
  </link>
  <link name="head">
    <inertial>
      <origin xyz="0.005 0 0.03" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="2.356250e-04" ixy="0" ixz="0" iyy="1.981250e-04" iyz="0" izz="2.825000e-04"/>
    </inertial>
    <visual>
      <origin xyz="0.005 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.07 0.08 0.055"/></geometry>
    </visual>
  </link>
  <link name="l_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="1.200000e-05" ixy="0" ixz="0" iyy="1.200000e-05" iyz="0" izz="1.200000e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.03"/></geometry>
    </visual>
  </link>
  <link name="l_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="2.500000e-05" ixy="0" ixz="0" iyy="2.500000e-05" iyz="0" izz="3.200000e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.03"/></geometry>
    </visual>
  </link>
  <link name="l_thigh">
    <inertial>
      <origin xyz="0 0 -0.0525" rpy="0 0 0"/>
      <mass value="0.45"/>
      <inertia ixx="5.071875e-04" ixy="0" ixz="0" iyy="5.071875e-04" iyz="0" izz="1.875000e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0525" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.105"/></geometry>
    </visual>
  </link>
  <link name="l_shank">
    <inertial>
      <origin xyz="0 0 -0.0525" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="3.944792e-04" ixy="0" ixz="0" iyy="3.806250e-04" iyz="0" izz="1.319792e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0525" rpy="0 0 0"/>
      <geometry><box size="0.045 0.05 0.105"/></geometry>
    </visual>
  </link>
  <link name="l_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="2.083333e-05" ixy="0" ixz="0" iyy="1.500000e-05" iyz="0" izz="2.083333e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.04 0.03"/></geometry>
    </visual>
  </link>
  <link name="l_foot">
    <inertial>
      <origin xyz="0.009 0 -0.0325" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="8.737500e-05" ixy="0" ixz="0" iyy="2.047708e-04" iyz="0" izz="2.827708e-04"/>
    </inertial>
    <visual>
      <origin xyz="0.009 0 -0.0325" rpy="0 0 0"/>
      <geometry><box size="0.098 0.063 0.015"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.009 0 -0.0325" rpy="0 0 0"/>
      <geometry><box size="0.098 0.063 0.015"/></geometry>
    </collision>
  </link>
  <link name="l_shoulder_link">
    <inertial>
      <origin xyz="0 0.01 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="1.200000e-05" ixy="0" ixz="0" iyy="1.200000e-05" iyz="0" izz="1.200000e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0.01 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.03"/></geometry>
    </visual>
  </link>
  <link name="l_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="3.531250e-05" ixy="0" ixz="0" iyy="3.531250e-05" iyz="0" izz="3.062500e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.035 0.035 0.04"/></geometry>
    </visual>
  </link>
  <link name="l_elbow_link">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="4.656250e-05" ixy="0" ixz="0" iyy="4.656250e-05" iyz="0" izz="3.062500e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.035 0.035 0.05"/></geometry>
    </visual>
  </link>
  <link name="l_lower_arm">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.18"/>
      <inertia ixx="1.143750e-04" ixy="0" ixz="0" iyy="1.143750e-04" iyz="0" izz="3.675000e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.035 0.035 0.08"/></geometry>
    </visual>
  </link>
  <link name="l_hand">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="2.733333e-05" ixy="0" ixz="0" iyy="2.266667e-05" iyz="0" izz="1.666667e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.03 0.04 0.05"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.03 0.04 0.05"/></geometry>
    </collision>
  </link>
  <link name="l_finger">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2.833333e-06" ixy="0" ixz="0" iyy="2.833333e-06" iyz="0" izz="3.333333e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.04"/></geometry>
    </visual>
  </link>
  <link name="l_ankle"/>
  <link name="l_hand_contact"/>
  <link name="l_sole"/>
  <link name="r_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="1.200000e-05" ixy="0" ixz="0" iyy="1.200000e-05" iyz="0" izz="1.200000e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.03"/></geometry>
    </visual>
  </link>
  <link name="r_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="2.500000e-05" ixy="0" ixz="0" iyy="2.500000e-05" iyz="0" izz="3.200000e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.03"/></geometry>
    </visual>
  </link>
  <link name="r_thigh">
    <inertial>
      <origin xyz="0 0 -0.0525" rpy="0 0 0"/>
      <mass value="0.45"/>
      <inertia ixx="5.071875e-04" ixy="0" ixz="0" iyy="5.071875e-04" iyz="0" izz="1.875000e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0525" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.105"/></geometry>
    </visual>
  </link>
  <link name="r_shank">
    <inertial>
      <origin xyz="0 0 -0.0525" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="3.944792e-04" ixy="0" ixz="0" iyy="3.806250e-04" iyz="0" izz="1.319792e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0525" rpy="0 0 0"/>
      <geometry><box size="0.045 0.05 0.105"/></geometry>
    </visual>
  </link>
  <link name="r_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="2.083333e-05" ixy="0" ixz="0" iyy="1.500000e-05" iyz="0" izz="2.083333e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.04 0.03"/></geometry>
    </visual>
  </link>
  <link name="r_foot">
    <inertial>
      <origin xyz="0.009 0 -0.0325" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="8.737500e-05" ixy="0" ixz="0" iyy="2.047708e-04" iyz="0" izz="2.827708e-04"/>
    </inertial>
    <visual>
      <origin xyz="0.009 0 -0.0325" rpy="0 0 0"/>
      <geometry><box size="0.098 0.063 0.015"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.009 0 -0.0325" rpy="0 0 0"/>
      <geometry><box size="0.098 0.063 0.015"/></geometry>
    </collision>
  </link>
  <link name="r_shoulder_link">
    <inertial>
      <origin xyz="0 -0.01 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="1.200000e-05" ixy="0" ixz="0" iyy="1.200000e-05" iyz="0" izz="1.200000e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.01 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.03"/></geometry>
    </visual>
  </link>
  <link name="r_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="3.531250e-05" ixy="0" ixz="0" iyy="3.531250e-05" iyz="0" izz="3.062500e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.035 0.035 0.04"/></geometry>
    </visual>
  </link>
  <link name="r_elbow_link">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="4.656250e-05" ixy="0" ixz="0" iyy="4.656250e-05" iyz="0" izz="3.062500e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.035 0.035 0.05"/></geometry>
    </visual>
  </link>
  <link name="r_lower_arm">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.18"/>
      <inertia ixx="1.143750e-04" ixy="0" ixz="0" iyy="1.143750e-04" iyz="0" izz="3.675000e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.035 0.035 0.08"/></geometry>
    </visual>
  </link>
  <link name="r_hand">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="2.733333e-05" ixy="0" ixz="0" iyy="2.266667e-05" iyz="0" izz="1.666667e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.03 0.04 0.05"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.03 0.04 0.05"/></geometry>
    </collision>
  </link>
  <link name="r_finger">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2.833333e-06" ixy="0" ixz="0" iyy="2.833333e-06" iyz="0" izz="3.333333e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.04"/></geometry>
    </visual>
  </link>
  <link name="r_ankle"/>
  <link name="r_hand_contact"/>
  <link name="r_sole"/>
  <joint name="l_hip_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="l_hip_yaw_link"/>
    <origin xyz="0 0.044 -0.04" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="3.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="l_hip_roll" type="revolute">
    <parent link="l_hip_yaw_link"/>
    <child link="l_hip_roll_link"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="1" effort="3.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="l_hip_pitch" type="revolute">
    <parent link="l_hip_roll_link"/>
    <child link="l_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="0.6" effort="3.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="l_knee" type="revolute">
    <parent link="l_thigh"/>
    <child link="l_shank"/>
    <origin xyz="0 0 -0.105" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.3" effort="3.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="l_ankle_pitch" type="revolute">
    <parent link="l_shank"/>
    <child link="l_ankle_link"/>
    <origin xyz="0 0 -0.105" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1" effort="3.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="l_ankle_roll" type="revolute">
    <parent link="l_ankle_link"/>
    <child link="l_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="3.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="r_hip_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="r_hip_yaw_link"/>
    <origin xyz="0 -0.044 -0.04" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="3.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="r_hip_roll" type="revolute">
    <parent link="r_hip_yaw_link"/>
    <child link="r_hip_roll_link"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="0.4" effort="3.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="r_hip_pitch" type="revolute">
    <parent link="r_hip_roll_link"/>
    <child link="r_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="0.6" effort="3.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="r_knee" type="revolute">
    <parent link="r_thigh"/>
    <child link="r_shank"/>
    <origin xyz="0 0 -0.105" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.3" effort="3.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="r_ankle_pitch" type="revolute">
    <parent link="r_shank"/>
    <child link="r_ankle_link"/>
    <origin xyz="0 0 -0.105" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1" effort="3.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="r_ankle_roll" type="revolute">
    <parent link="r_ankle_link"/>
    <child link="r_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="3.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="waist_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="torso"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="3.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="l_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="l_shoulder_link"/>
    <origin xyz="0 0.075 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="2.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="l_shoulder_roll" type="revolute">
    <parent link="l_shoulder_link"/>
    <child link="l_upper_arm"/>
    <origin xyz="0 0.02 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2" upper="1.6" effort="2.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="l_elbow_yaw" type="revolute">
    <parent link="l_upper_arm"/>
    <child link="l_elbow_link"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="2.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="l_elbow_pitch" type="revolute">
    <parent link="l_elbow_link"/>
    <child link="l_lower_arm"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="0" effort="2.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="r_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="r_shoulder_link"/>
    <origin xyz="0 -0.075 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="2.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="r_shoulder_roll" type="revolute">
    <parent link="r_shoulder_link"/>
    <child link="r_upper_arm"/>
    <origin xyz="0 -0.02 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="0.2" effort="2.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="r_elbow_yaw" type="revolute">
    <parent link="r_upper_arm"/>
    <child link="r_elbow_link"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="2.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="r_elbow_pitch" type="revolute">
    <parent link="r_elbow_link"/>
    <child link="r_lower_arm"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="0" effort="2.5" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="neck_yaw" type="revolute">
    <parent link="torso"/>
    <child link="neck_link"/>
    <origin xyz="0 0 0.115" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="2" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="neck_pitch" type="revolute">
    <parent link="neck_link"/>
    <child link="head"/>
    <origin xyz="0 0 0.015" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.7" upper="1" effort="2" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="l_gripper" type="revolute">
    <parent link="l_hand"/>
    <child link="l_finger"/>
    <origin xyz="0 -0.015 -0.01" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.8" effort="1" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="r_gripper" type="revolute">
    <parent link="r_hand"/>
    <child link="r_finger"/>
    <origin xyz="0 0.015 -0.01" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0" effort="1" velocity="5.5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <joint name="l_hand_joint" type="fixed">
    <parent link="l_lower_arm"/>
    <child link="l_hand"/>
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
  </joint>
  <joint name="l_ankle_frame_joint" type="fixed">
    <parent link="l_foot"/>
    <child link="l_ankle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="l_sole_joint" type="fixed">
    <parent link="l_foot"/>
    <child link="l_sole"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
  </joint>
  <joint name="l_hand_contact_joint" type="fixed">
    <parent link="l_hand"/>
    <child link="l_hand_contact"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
  </joint>
  <joint name="r_hand_joint" type="fixed">
    <parent link="r_lower_arm"/>
    <child link="r_hand"/>
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
  </joint>
  <joint name="r_ankle_frame_joint" type="fixed">
    <parent link="r_foot"/>
    <child link="r_ankle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="r_sole_joint" type="fixed">
    <parent link="r_foot"/>
    <child link="r_sole"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
  </joint>
  <joint name="r_hand_contact_joint" type="fixed">
    <parent link="r_hand"/>
    <child link="r_hand_contact"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
  </joint>
</robot>
