"""Which of the relay's channels (ros/relay.py) carries what, and what goes into each.

The node hands the relay process one {channel: values} per publishing period; this
layout, built once from the grippers, says which channel is /clock, which the joint
states (every joint of the model on ``joint_states`` on both interfaces, what
robot_state_publisher reads the fingers' tf from; interface B's driver's own one-joint
topic besides), which each object's pose and tf, and which the arm's controller state.
"""
from sake_sim.gripper import command as C
from sake_sim.model import iiwa, names
from sake_sim.ros import relay


class ChannelLayout:
    def __init__(self, endpoints, arms, units, namespaces, resolve, world_frame, arm_topic):
        """``endpoints`` (ros/endpoints.py), ``arms`` (ros/arm.py), ``units`` (the
        interface's, ros/interface.py), ``namespaces`` (gripper name -> interface B's robot
        namespace), ``resolve`` (rospy.resolve_name: the node's namespace)."""
        self.units = units
        self.channels = [relay.Channel("clock", "/clock")]
        self.clock = 0
        self.several = len(endpoints) > 1
        #: Interface B's own joint_states per gripper (gripper name -> channel).
        self.driver_joints = {}
        if units.name == "noetic":
            for ep in endpoints:
                self.driver_joints[ep.gripper.name] = self._add(
                    "joints", "/%s/joint_states" % namespaces[ep.gripper.name],
                    names=[units.joint], fields=("position",))
        self.joints = self._add("joints", resolve("joint_states"),
                                names=self._joint_names(endpoints))
        self.objects = [self._add("pose", resolve("%s/objects/%s" % (ep.base, name)),
                                  frame=world_frame)
                        for ep in endpoints for name in ep.objects]
        # Each object's frame in tf too (world -> <object name>), where one tf tree holds
        # them and the robot (one gripper: the node's world -> root transform).
        self.objects_tf = None
        if not self.several and endpoints[0].objects:
            self.objects_tf = self._add("tf", "/tf", names=endpoints[0].objects,
                                        frame=world_frame)
        self.arms = [self._add("controller", resolve(arm_topic), names=iiwa.JOINTS)
                     for _ in arms]

    def _add(self, kind, topic, **kw):
        self.channels.append(relay.Channel(kind, topic, **kw))
        return len(self.channels) - 1

    def _joint_names(self, endpoints):
        joints = []
        for ep in endpoints:
            prefix = ep.gripper.name + "/" if self.several else ""
            joints += [prefix + n for n in names.FINGER_JOINTS + ep.gripper.backend.mount_joints]
        return joints

    def put_states(self, present, readings):
        """The joint states and the objects' poses into ``present``, from one
        (endpoint, GripperReading) pair per gripper, in the endpoints' order."""
        objects = iter(self.objects)
        positions, velocities, efforts = [], [], []
        for ep, r in readings:
            for name in ep.objects:
                xyz, quat = r.poses[name]
                present[next(objects)] = tuple(xyz) + tuple(quat)
            if self.objects_tf is not None:
                present[self.objects_tf] = [v for name in ep.objects
                                            for part in r.poses[name] for v in part]
            if ep.gripper.name in self.driver_joints:
                present[self.driver_joints[ep.gripper.name]] = (
                    self.units.position(C.tendon_closure(r.q), ep.gripper.stroke),)
            positions += list(r.q) + list(r.mount_q)
            velocities += list(r.qd) + list(r.mount_qd)
            efforts += list(r.tau) + [0.0] * len(r.mount_q)
        present[self.joints] = positions + velocities + efforts


class GripperReading:
    """What one publishing period reads of a gripper, under its lock."""

    __slots__ = ("q", "qd", "tau", "mount_q", "mount_qd", "distances", "poses")

    def __init__(self, gripper, objects):
        b = gripper.backend
        self.q, self.qd, self.tau = b.joint_positions(), b.joint_velocities(), b.joint_efforts()
        self.mount_q, self.mount_qd = b.mount_positions(), b.mount_velocities()
        self.distances = gripper.controller.sensor_distances
        self.poses = {name: b.object_pose(name) for name in objects}
