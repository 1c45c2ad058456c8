<launch>
  <!-- A simulated EZGripper speaking the real ezgripper_driver's interface.
       Defaults: headless Bullet, one gripper "main" over the YCB tomato soup can. -->
  <arg name="engine" default="bullet" doc="physics engine: bullet or dart"/>
  <arg name="object" default="soup_can" doc="soup_can, coffee_can, cracker_box, sugar_box, mustard_bottle, tennis_ball, baseball, foam_brick, wood_block, empty, or a .urdf path"/>
  <arg name="gui" default="false" doc="open pybullet's window (bullet only)"/>
  <arg name="real_time_factor" default="1.0" doc="pacing; 0 runs as fast as possible"/>
  <arg name="calibrate_on_start" default="true" doc="calibrate and open before advertising, as the real driver"/>
  <arg name="robot_state_publisher" default="true"/>

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(find sake_sim)/urdf/ezgripper_on_lift.urdf"/>
  <node name="ezgripper" pkg="sake_sim" type="ezgripper_sim" output="screen" required="true">
    <rosparam param="grippers">{main: [1]}</rosparam>
    <param name="port" value="/dev/ttyUSB0"/>
    <param name="baud" value="57600"/>
    <param name="engine" value="$(arg engine)"/>
    <param name="object" value="$(arg object)"/>
    <param name="gui" value="$(arg gui)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="calibrate_on_start" value="$(arg calibrate_on_start)"/>
  </node>
  <node if="$(arg robot_state_publisher)" name="robot_state_publisher" pkg="robot_state_publisher"
        type="robot_state_publisher"/>
</launch>
