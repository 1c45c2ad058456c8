<launch>
  <!-- Pick and place: the gripper on the KUKA LBR iiwa 14 R820 picks the soup can, carries
       it 30 cm along +y and sets it down, through the arm's FollowJointTrajectory action and
       the gripper's GripperCommand action only. -->
  <arg name="engine" default="bullet" doc="physics engine: bullet or dart"/>
  <arg name="scene" default="$(find sake_sim)/launch/pick_place.yaml"/>
  <arg name="real_time_factor" default="1.0" doc="pacing; 0 runs as fast as possible"/>
  <arg name="gui" default="false"/>
  <arg name="rviz" default="false" doc="open RViz over the simulation (needs a display)"/>
  <arg name="run_pick_place" default="true" doc="start the pick_place client"/>
  <arg name="robot_state_publisher" default="true" doc="tf of the robot's links (false saves CPU unpaced: see the README on its parameter look-ups)"/>
  <include file="$(find sake_sim)/launch/sim.launch">
    <arg name="engine" value="$(arg engine)"/>
    <arg name="mount" value="iiwa"/>
    <arg name="scene" value="$(arg scene)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="gui" value="$(arg gui)"/>
    <arg name="calibrate_on_start" value="false"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="robot_state_publisher" value="$(arg robot_state_publisher)"/>
  </include>
  <node if="$(arg run_pick_place)" name="pick_place" pkg="sake_sim" type="pick_place"
        output="screen">
    <param name="object" value="soup_can"/>
    <rosparam param="carry">[0.0, 0.3, 0.0]</rosparam>
  </node>
</launch>
