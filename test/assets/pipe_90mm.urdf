<?xml version="1.0"?>
<!-- A 90 mm tall pipe, 60 mm across, as a URDF object: its link frame at the bottom
     (collision origin 45 mm up) and its centre of mass off the link origin, so
     placement must come from the collision extent, not from assumptions. -->
<robot name="pipe_90mm">
  <link name="pipe">
    <inertial>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="2.2e-4" ixy="0" ixz="0" iyy="2.2e-4" iyz="0" izz="1.8e-4"/>
    </inertial>
    <visual><origin xyz="0 0 0.045" rpy="0 0 0"/><geometry><cylinder radius="0.03" length="0.09"/></geometry></visual>
    <collision><origin xyz="0 0 0.045" rpy="0 0 0"/><geometry><cylinder radius="0.03" length="0.09"/></geometry></collision>
  </link>
</robot>
