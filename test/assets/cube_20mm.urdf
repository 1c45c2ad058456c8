<?xml version="1.0"?>
<!-- A 20 mm cube made of a mesh (cube_20mm.obj, centred 5 mm above the link
     origin): a small object whose extent only its collision mesh tells. -->
<robot name="cube_20mm">
  <link name="cube">
    <inertial>
      <origin xyz="0 0 0.005" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.3e-6" ixy="0" ixz="0" iyy="1.3e-6" iyz="0" izz="1.3e-6"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="cube_20mm.obj"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="cube_20mm.obj"/></geometry></collision>
  </link>
</robot>
