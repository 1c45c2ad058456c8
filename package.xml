<?xml version="1.0"?>
<package format="3">
  <name>sake_sim</name>
  <version>0.1.0</version>
  <description>
    Simulated SAKE Robotics EZGripper (Gen2 dual) speaking the real ezgripper_driver's
    ROS interface, over Bullet (pybullet) or DART (dartpy), with the underactuation of
    Thiem et al. (Algorithm 1) and engine comparison tools.
  </description>
  <maintainer email="sake_sim@example.org">sake_sim developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>actionlib_msgs</build_depend>
  <build_depend>std_msgs</build_depend>

  <exec_depend>rospy</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>actionlib_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- pybullet, dartpy and trimesh (CoACD to regenerate the collision pieces) come from PyPI (pinned in requirements.txt, see README). -->

  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
</package>
