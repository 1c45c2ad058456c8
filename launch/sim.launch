<launch>
  <!-- A simulated EZGripper speaking the real driver's ROS interface.
       Defaults: headless Bullet, interface A (ezgripper_driver), one gripper "main"
       over the YCB tomato soup can, paced at real time. -->
  <arg name="engine" default="bullet" doc="physics engine: bullet, dart or mujoco"/>
  <arg name="object" default="soup_can" doc="soup_can, coffee_can, cracker_box, sugar_box, mustard_bottle, tennis_ball, baseball, foam_brick, wood_block, empty, or a .urdf path"/>
  <arg name="scene" default="" doc="a scene file (YAML: objects with positions and yaws; an absolute path); replaces object"/>
  <arg name="target" default="" doc="the object to grasp, by name: the palm starts over it (default: the scene file's target, else its first object)"/>
  <arg name="model" default="boxes" doc="gripper model: boxes (one box per link), mesh (SAKE's meshes, convex collision pieces), or raw-mesh (non-convex collision)"/>
  <arg name="mount" default="lift" doc="what carries the gripper: lift (a vertical axis), gantry (the lift under x and y axes) or iiwa (a KUKA LBR iiwa 14 R820)"/>
  <arg name="gui" default="false" doc="open the engine's own window: pybullet's or MuJoCo's viewer (not dart)"/>
  <arg name="interface" default="driver" doc="driver (interface A, ezgripper_driver, percent) or noetic (interface B, radians)"/>
  <arg name="real_time_factor" default="1.0" doc="pacing; 0 runs as fast as possible"/>
  <arg name="calibrate_on_start" default="true" doc="calibrate and open before advertising, as the real driver"/>
  <arg name="calibration_duration" default="4.0" doc="seconds of the calibration close (the real driver: about 4)"/>
  <arg name="robot_state_publisher" default="true" doc="tf of the robot's links (false saves CPU unpaced: see the README on its parameter look-ups)"/>
  <arg name="paused" default="false" doc="start with the physics paused once the node is ready (after its startup calibration, if any), as Gazebo's paused:=true; ~unpause_physics runs it"/>
  <arg name="rviz" default="false" doc="open RViz over the simulation (needs a display; rviz/gripper.rviz, or rviz/arm.rviz on the arm)"/>
  <arg name="robot_ns" default="ezgripper_single_mount" doc="interface B only"/>
  <arg name="action_name" default="gripper_cmd" doc="interface B only"/>

  <param name="/use_sim_time" value="true"/>
  <!-- robot_description: the model's (raw-mesh shows as mesh: same visuals and frames) -->
  <arg name="_description_suffix" value="$(eval '_mesh' if arg('model') in ('mesh', 'raw-mesh') else '')"/>
  <!-- (an unknown mount leaves it to the node, which stops with the valid mounts) -->
  <param if="$(eval arg('mount') in ('lift', 'gantry', 'iiwa'))" name="robot_description"
         textfile="$(find sake_sim)/urdf/ezgripper_on_$(arg mount)$(arg _description_suffix)_description.urdf"/>

  <!-- interface A: node "ezgripper", action /ezgripper/<name> -->
  <node if="$(eval arg('interface') == 'driver')" name="ezgripper" pkg="sake_sim"
        type="ezgripper_sim" output="screen" required="true">
    <rosparam param="grippers">{main: [1]}</rosparam>
    <param name="port" value="/dev/ttyUSB0"/>
    <param name="baud" value="57600"/>
    <param name="interface" value="driver"/>
    <param name="engine" value="$(arg engine)"/>
    <param name="object" value="$(arg object)"/>
    <param name="scene" value="$(arg scene)"/>
    <param name="target" value="$(arg target)"/>
    <param name="model" value="$(arg model)"/>
    <param name="mount" value="$(arg mount)"/>
    <param name="gui" value="$(arg gui)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="calibrate_on_start" value="$(arg calibrate_on_start)"/>
    <param name="calibration_duration" value="$(arg calibration_duration)"/>
    <param name="paused" value="$(arg paused)"/>
  </node>

  <!-- interface B: node "ezgripper_controller", action /<robot_ns>/ezgripper_controller/<action_name>.
       Any other value of "interface" also lands here, and the node stops with the valid choices. -->
  <node unless="$(eval arg('interface') == 'driver')" name="ezgripper_controller" pkg="sake_sim"
        type="ezgripper_sim" output="screen" required="true">
    <param name="interface" value="$(arg interface)"/>
    <param name="port" value="/dev/ttyUSB0"/>
    <param name="baudrate" value="57600"/>
    <param name="no_of_grippers" value="1"/>
    <param name="gripper_1/action_name" value="$(arg action_name)"/>
    <param name="gripper_1/robot_ns" value="$(arg robot_ns)"/>
    <rosparam param="gripper_1/servo_ids">[1]</rosparam>
    <param name="engine" value="$(arg engine)"/>
    <param name="object" value="$(arg object)"/>
    <param name="scene" value="$(arg scene)"/>
    <param name="target" value="$(arg target)"/>
    <param name="model" value="$(arg model)"/>
    <param name="mount" value="$(arg mount)"/>
    <param name="gui" value="$(arg gui)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="calibrate_on_start" value="$(arg calibrate_on_start)"/>
    <param name="calibration_duration" value="$(arg calibration_duration)"/>
    <param name="paused" value="$(arg paused)"/>
  </node>

  <node if="$(arg robot_state_publisher)" name="robot_state_publisher" pkg="robot_state_publisher"
        type="robot_state_publisher"/>
  <arg name="_rviz_view" value="$(eval 'arm' if arg('mount') == 'iiwa' else 'gripper')"/>
  <!-- the configs name interface A's topics; on B they are remapped to its action's -->
  <arg name="_base" value="$(eval '/ezgripper/main' if arg('interface') == 'driver' else '/' + arg('robot_ns') + '/ezgripper_controller/' + arg('action_name'))"/>
  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz"
        args="-d $(find sake_sim)/rviz/$(arg _rviz_view).rviz">
    <remap from="/ezgripper/main/objects/markers" to="$(arg _base)/objects/markers"/>
    <remap from="/ezgripper/main/proximity/left_ezgripper_prox_L1_1" to="$(arg _base)/proximity/left_ezgripper_prox_L1_1"/>
    <remap from="/ezgripper/main/proximity/left_ezgripper_prox_L2_1" to="$(arg _base)/proximity/left_ezgripper_prox_L2_1"/>
    <remap from="/ezgripper/main/proximity/left_ezgripper_prox_L1_2" to="$(arg _base)/proximity/left_ezgripper_prox_L1_2"/>
    <remap from="/ezgripper/main/proximity/left_ezgripper_prox_L2_2" to="$(arg _base)/proximity/left_ezgripper_prox_L2_2"/>
  </node>
</launch>
