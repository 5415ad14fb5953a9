<?xml version="1.0"?>
<!-- UFactory xArm7 with the default round_8mm brush.
     Written from the kinematic facts in DESIGN.md (xarm_ros kinematics). Each joint turns about
     its local z. The +-pi/2 rolls are exact (the vendor rounds them to 1.5708).
     Inertias: each link is a solid cylinder of the link's mass (see docs/robot.md).
     Collision shapes are cylinders (the twin may turn them into capsules). -->
<robot name="xarm7">
  <mujoco>
    <compiler discardvisual="true" fusestatic="false" balanceinertia="false"/>
  </mujoco>
  <material name="xarm_white"><color rgba="0.9 0.9 0.9 1"/></material>
  <material name="ferrule_grey"><color rgba="0.6 0.6 0.62 1"/></material>
  <!-- base -->
  <link name="link_base">
    <inertial>
      <origin xyz="0 0 0.065" rpy="0 0 0"/>
      <mass value="0.886"/>
      <inertia ixx="0.00204518333" ixy="0" ixz="0" iyy="0.00204518333" iyz="0" izz="0.0015948"/>
    </inertial>
    <collision name="link_base_collision">
      <origin xyz="0 0 0.065" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.13"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.065" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.13"/></geometry>
      <material name="xarm_white"/>
    </visual>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="link_base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.267" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="50" velocity="3.14"/>
  </joint>
  <!-- link1: shoulder housing below the j2 axis -->
  <link name="link1">
    <inertial>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <mass value="2.382"/>
      <inertia ixx="0.0048434" ixy="0" ixz="0" iyy="0.0048434" iyz="0" izz="0.0029775"/>
    </inertial>
    <collision name="link1_collision">
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.13"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.13"/></geometry>
      <material name="xarm_white"/>
    </visual>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.059" upper="2.0944" effort="50" velocity="3.14"/>
  </joint>
  <!-- link2: upper arm, to j3 -->
  <link name="link2">
    <inertial>
      <origin xyz="0 -0.1465 0" rpy="0 0 0"/>
      <mass value="1.869"/>
      <inertia ixx="0.014317163" ixy="0" ixz="0" iyy="0.0018923625" iyz="0" izz="0.014317163"/>
    </inertial>
    <collision name="link2_collision">
      <origin xyz="0 -0.1465 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.293"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 -0.1465 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.293"/></geometry>
      <material name="xarm_white"/>
    </visual>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 -0.293 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="30" velocity="3.14"/>
  </joint>
  <!-- link3: lower half of the upper arm, along the j3 axis -->
  <link name="link3">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="1.638"/>
      <inertia ixx="0.0021942375" ixy="0" ixz="0" iyy="0.0021942375" iyz="0" izz="0.001658475"/>
    </inertial>
    <collision name="link3_collision">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.1"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.1"/></geometry>
      <material name="xarm_white"/>
    </visual>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0525 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.19198" upper="3.927" effort="30" velocity="3.14"/>
  </joint>
  <!-- link4: forearm, to j5 -->
  <link name="link4">
    <inertial>
      <origin xyz="0.03875 -0.17125 0" rpy="0 0 0"/>
      <mass value="1.727"/>
      <inertia ixx="0.0177992029" ixy="0.00363189108" ixz="0" iyy="0.00257040227" iyz="0" izz="0.0186210177"/>
    </inertial>
    <collision name="link4_collision">
      <origin xyz="0.03875 -0.17125 0" rpy="1.3482663962455592 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.045" length="0.351158796"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.03875 -0.17125 0" rpy="1.3482663962455592 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.045" length="0.351158796"/></geometry>
      <material name="xarm_white"/>
    </visual>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.0775 -0.3425 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="30" velocity="3.14"/>
  </joint>
  <!-- link5: wrist housing along the j5 axis -->
  <link name="link5">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="1.32"/>
      <inertia ixx="0.001628" ixy="0" ixz="0" iyy="0.001628" iyz="0" izz="0.001056"/>
    </inertial>
    <collision name="link5_collision">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.1"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.1"/></geometry>
      <material name="xarm_white"/>
    </visual>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.69297" upper="3.141592653589793" effort="20" velocity="3.14"/>
  </joint>
  <!-- link6: wrist, to j7 -->
  <link name="link6">
    <inertial>
      <origin xyz="0.038 0.0485 0" rpy="0 0 0"/>
      <mass value="1.325"/>
      <inertia ixx="0.00177050936" ixy="-0.000556687748" ixz="0" iyy="0.00149616772" iyz="0" izz="0.00220667708"/>
    </inertial>
    <collision name="link6_collision">
      <origin xyz="0.038 0.0485 0" rpy="-0.9061944541059935 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="0.123227432"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.038 0.0485 0" rpy="-0.9061944541059935 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="0.123227432"/></geometry>
      <material name="xarm_white"/>
    </visual>
  </link>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0.076 0.097 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="20" velocity="3.14"/>
  </joint>
  <!-- link7: flange disc (frame at the flange face, z out of it) -->
  <link name="link7">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.17"/>
      <inertia ixx="5.77291667e-05" ixy="0" ixz="0" iyy="5.77291667e-05" iyz="0" izz="0.000104125"/>
    </inertial>
    <collision name="link7_collision">
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.02"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.02"/></geometry>
      <material name="xarm_white"/>
    </visual>
  </link>
  <!-- Default brush tool (models/brushes/round_8mm.json). A brush spec given to the
       kinematics overrides this: the TCP offset then comes from the spec. -->
  <joint name="brush_mount" type="fixed">
    <parent link="link7"/>
    <child link="brush"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="brush">
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="1.627e-05" ixy="0" ixz="0" iyy="1.627e-05" iyz="0" izz="5.4e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.006" length="0.08"/></geometry>
      <material name="ferrule_grey"/>
    </visual>
  </link>
  <joint name="brush_tcp" type="fixed">
    <parent link="brush"/>
    <child link="brush_tip"/>
    <origin xyz="0 0 0.102" rpy="0 0 0"/>
  </joint>
  <!-- TCP frame at the bristle tip: z along the brush axis, pointing out of the tuft. -->
  <link name="brush_tip">
    <inertial>
      <origin xyz="0 0 -0.011" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="8.86666667e-08" ixy="0" ixz="0" iyy="8.86666667e-08" iyz="0" izz="1.6e-08"/>
    </inertial>
  </link>
</robot>
