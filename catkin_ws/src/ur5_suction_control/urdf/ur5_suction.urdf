<?xml version="1.0"?>
<!-- UR5 (CB3) with a suction tool, written directly from the official DH parameters
     d1=0.089159 a2=-0.42500 a3=-0.39225 d4=0.10915 d5=0.09465 d6=0.08230 m,
     alpha=[pi/2,0,0,pi/2,-pi/2,0]. base_link IS the DH base frame (the UR controller's
     "base"), so FK(base_link->tool0) equals the DH product exactly.
     Joint i origin = Tx(a_{i-1}) Rx(alpha_{i-1}) Tz(d_i) = xyz (a, -d sin(alpha), d cos(alpha)),
     rpy (alpha, 0, 0); every joint rotates about its local z.
     Link frame i = DH frame i before its Tx(a_i) Rx(alpha_i).
     Collision cylinders are used as capsules by the controller's collision checker
     (axis = local z of the collision origin). -->
<robot name="ur5_suction">
  <link name="base_link">
    <collision><origin xyz="0 0 0.04" rpy="0 0 0"/><geometry><cylinder radius="0.075" length="0.08"/></geometry></collision>
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.089159" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.141592653589793"/>
  </joint>
  <link name="shoulder_link">
    <!-- vertical shoulder body around joint 1 -->
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.10"/></geometry></collision>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.141592653589793"/>
  </joint>
  <link name="upper_arm_link">
    <!-- upper arm tube from shoulder to elbow, offset 0.136 m along the joint-2 axis -->
    <collision><origin xyz="-0.2125 0 0.136" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.055" length="0.425"/></geometry></collision>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.141592653589793"/>
  </joint>
  <link name="forearm_link">
    <collision><origin xyz="-0.196125 0 0.016" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.045" length="0.39225"/></geometry></collision>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0.10915" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.141592653589793"/>
  </joint>
  <link name="wrist_1_link">
    <collision><origin xyz="0 0 -0.03" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.08"/></geometry></collision>
  </link>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 -0.09465 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.141592653589793"/>
  </joint>
  <link name="wrist_2_link">
    <collision><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.07"/></geometry></collision>
  </link>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0 0.0823 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.141592653589793"/>
  </joint>
  <link name="wrist_3_link">
    <collision><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.04"/></geometry></collision>
  </link>
  <joint name="wrist_3_tool0_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/><child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
  <!-- Suction tool: 20 mm ISO flange adapter + venturi/bellows body + 50 mm retractable
       rubber cup; the cup rim (TCP) is 0.150 m from the flange along tool0 +z. The last
       40 mm (the compliant cup, which touches the bag by design) is left out of the
       collision capsule. -->
  <joint name="tool0_suction_tool_joint" type="fixed">
    <parent link="tool0"/><child link="suction_tool"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="suction_tool">
    <collision><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry><cylinder radius="0.03" length="0.10"/></geometry></collision>
  </link>
  <joint name="suction_cup_joint" type="fixed">
    <parent link="suction_tool"/><child link="suction_cup"/>
    <origin xyz="0 0 0.150" rpy="0 0 0"/>
  </joint>
  <link name="suction_cup"/>
  <!-- Camera mount of the cell: 0.05 x 0.05 x 1.0 m post at (0.50, 0.45) on the table.
       The camera frames themselves come from bag_sim's calibration YAML (static TF). -->
  <joint name="camera_post_joint" type="fixed">
    <parent link="base_link"/><child link="camera_post"/>
    <origin xyz="0.50 0.45 0.5" rpy="0 0 0"/>
  </joint>
  <link name="camera_post">
    <visual><geometry><box size="0.05 0.05 1.0"/></geometry></visual>
  </link>
</robot>
