"""The ROS shell: a simulated EZGripper with the real ezgripper_driver's interface A.

Per gripper ``<name>`` of ``~grippers`` (default ``{main: [1]}``):

* action ``/ezgripper/<name>`` (control_msgs/GripperCommandAction),
* service ``/ezgripper/<name>/calibrate`` (std_srvs/Empty),
* ``/diagnostics`` at 1 Hz in the driver's format,

plus what ROS users expect of a simulator: ``/clock`` (sim time),
``joint_states`` at 100 Hz, ``robot_description``, the four proximity
sensors as sensor_msgs/Range on ``/ezgripper/<name>/proximity/<frame>``, and
``/ezgripper/<name>/lift`` (std_msgs/Float64, m) to move the mount.

Percent <-> SI conversion happens only in :mod:`sake_sim.ros.interface`.
"""
import math
import threading
import time

import actionlib
import rospy
from control_msgs.msg import GripperCommandAction
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState, Range
from std_msgs.msg import Float64
from std_srvs.srv import Empty, EmptyResponse

from sake_sim import backends
from sake_sim.gripper import command as C
from sake_sim.gripper import params as P
from sake_sim.model import names
from sake_sim.ros import interface
from sake_sim.scenes import objects
from sake_sim.simulation import Simulation

JOINT_STATE_RATE = 100.0  # Hz, as Gazebo's joint state plugin (DRV notes)
DIAGNOSTICS_PERIOD = 1.0  # s, the real driver's rate (DRV)
#: The simulated servo does not heat: it reports this temperature and voltage. CHOSEN.
SERVO_TEMPERATURE = 35.0  # deg C (real driver warns at 65, errors at 70)
SERVO_VOLTAGE = 12.0  # V, MX-64AR's nominal supply (HW)


class GripperEndpoint:
    """The action server, calibrate service, sensor and lift topics of one gripper."""

    def __init__(self, node, gripper):
        self.node = node
        self.gripper = gripper
        base = "/ezgripper/" + gripper.name
        self.server = actionlib.SimpleActionServer(base, GripperCommandAction,
                                                   execute_cb=self.execute, auto_start=False)
        self.ranges = [rospy.Publisher("%s/proximity/%s" % (base, s), Range, queue_size=10)
                       for s in names.SENSORS]
        rospy.Subscriber(base + "/lift", Float64, self.on_lift, queue_size=1)
        self.calibrate_srv = rospy.Service(base + "/calibrate", Empty, self.on_calibrate)

    def start(self):
        self.server.start()

    def on_lift(self, msg):
        h = msg.data
        if not math.isfinite(h):
            rospy.logerr("ezgripper %s: lift height must be finite, got %r; ignored",
                         self.gripper.name, h)
            return
        with self.gripper.lock:
            self.gripper.backend.set_lift(h)

    def on_calibrate(self, _req):
        done = self.gripper.calibrate()
        while not done.wait(0.05):
            if rospy.is_shutdown():
                break
        return EmptyResponse()

    def execute(self, goal):
        name = self.gripper.name
        try:
            sim_goal = interface.goal_from_msg(goal.command)
        except C.BadCommand as e:
            rospy.logerr("ezgripper %s: rejected goal: %s", name, e)
            self.server.set_aborted(interface.result_for_rejected(goal.command), text=str(e))
            return
        ticket = self.gripper.start(sim_goal)
        while not ticket.done.wait(0.005):
            if self.server.is_preempt_requested():
                if not self.server.is_new_goal_available():
                    self.gripper.cancel()  # a cancel: hold where the fingers are
                ticket.done.wait(0.05)
                self.server.set_preempted(interface.result_from_report(ticket.report)
                                          if ticket.report else None, text="preempted")
                return
            if rospy.is_shutdown():
                self.server.set_aborted(text="simulator shutting down")
                return
        report = ticket.report
        result = interface.result_from_report(report)
        if report.outcome.value == "succeeded":
            self.server.set_succeeded(result)
        elif report.outcome.value == "preempted":
            self.server.set_preempted(result)
        else:
            self.server.set_aborted(result)


class SimNode:
    def __init__(self):
        grippers = rospy.get_param("~grippers", {"main": [1]})
        rospy.get_param("~port", "/dev/ttyUSB0")  # accepted and ignored, as DRV
        rospy.get_param("~baud", 57600)
        engine = rospy.get_param("~engine", "bullet")
        obj = rospy.get_param("~object", "soup_can")
        gui = bool(rospy.get_param("~gui", False))
        self.rate = float(rospy.get_param("~real_time_factor", 1.0))  # 0 = as fast as possible
        self.calibrate_on_start = bool(rospy.get_param("~calibrate_on_start", True))
        if not isinstance(grippers, dict) or not grippers:
            raise ValueError("~grippers must be a dict name -> [servo ids], got %r" % (grippers,))
        if engine not in backends.ENGINES:
            raise ValueError("unknown engine %r; valid: %s" % (engine, ", ".join(backends.ENGINES)))
        scene = objects.scene_for(obj)
        self.sim = Simulation(grippers, engine=engine, scene=scene, gui=gui)
        if not rospy.has_param("robot_description"):  # sim.launch sets it from urdf/
            with open(self.sim.grippers[next(iter(grippers))].backend.urdf_path) as f:
                rospy.set_param("robot_description", f.read())
        self.clock = rospy.Publisher("/clock", Clock, queue_size=10)
        self.joints = rospy.Publisher("joint_states", JointState, queue_size=10)
        self.diag = rospy.Publisher("/diagnostics", DiagnosticArray, queue_size=10)
        self.endpoints = [GripperEndpoint(self, g) for g in self.sim.grippers.values()]
        self.several = len(self.endpoints) > 1
        self._stop = threading.Event()
        self.thread = threading.Thread(target=self.loop, name="sake_sim_physics", daemon=True)
        rospy.loginfo("sake_sim: %d gripper(s) %s on %s over %s", len(grippers), list(grippers),
                      engine, obj)

    def run(self):
        self.thread.start()
        if self.calibrate_on_start:  # like the real node: calibrate and open, then advertise
            for ep in self.endpoints:
                done = ep.gripper.calibrate()
                while not done.wait(0.05) and not rospy.is_shutdown():
                    pass
        for ep in self.endpoints:
            ep.start()
        rospy.loginfo("sake_sim: ready")
        rospy.on_shutdown(self.shutdown)
        rospy.spin()

    def shutdown(self):
        self._stop.set()
        self.thread.join(timeout=2.0)
        self.sim.close()

    def loop(self):
        dt = self.sim.timestep
        js_every = max(1, int(round(1.0 / (JOINT_STATE_RATE * dt))))
        diag_every = max(1, int(round(DIAGNOSTICS_PERIOD / dt)))
        wall0 = time.monotonic()
        sim0 = self.sim.time
        behind_warned = 0.0
        n = 0
        while not self._stop.is_set() and not rospy.is_shutdown():
            self.sim.step()
            n += 1
            stamp = rospy.Time.from_sec(self.sim.time)
            self.clock.publish(Clock(clock=stamp))
            if n % js_every == 0:
                self.publish_states(stamp)
            if n % diag_every == 0:
                self.publish_diagnostics(stamp)
            if self.rate > 0:
                ahead = (self.sim.time - sim0) / self.rate - (time.monotonic() - wall0)
                if ahead > 0:
                    time.sleep(ahead)
                elif ahead < -0.5 and time.monotonic() - behind_warned > 10.0:
                    behind_warned = time.monotonic()
                    rospy.logwarn("sake_sim: simulation is %.1f s behind real time "
                                  "(the engine is slower than %.2fx real time)", -ahead, self.rate)

    def publish_states(self, stamp):
        msg = JointState()
        msg.header.stamp = stamp
        for ep in self.endpoints:
            g = ep.gripper
            with g.lock:
                b = g.backend
                q, qd, tau = b.joint_positions(), b.joint_velocities(), b.joint_efforts()
                lift = b.lift_position()
                dist = g.controller.sensor_distances
            prefix = g.name + "/" if self.several else ""
            msg.name += [prefix + n for n in names.FINGER_JOINTS] + [prefix + names.LIFT_JOINT]
            msg.position += list(q) + [lift]
            msg.velocity += list(qd) + [0.0]
            msg.effort += list(tau) + [0.0]
            for pub, frame, d in zip(ep.ranges, names.SENSORS, dist):
                r = Range(radiation_type=Range.INFRARED, field_of_view=0.0,
                          min_range=0.0, max_range=P.PROXIMITY_RANGE,
                          range=d if d <= P.PROXIMITY_RANGE else math.inf)
                r.header.stamp, r.header.frame_id = stamp, frame
                pub.publish(r)
        self.joints.publish(msg)

    def publish_diagnostics(self, stamp):
        arr = DiagnosticArray()
        arr.header.stamp = stamp
        for ep in self.endpoints:
            for sid in ep.gripper.servo_ids:
                arr.status.append(DiagnosticStatus(
                    level=DiagnosticStatus.OK, message="OK",
                    name="Gripper '%s' servo %s" % (ep.gripper.name, sid), hardware_id=str(sid),
                    values=[KeyValue("Temperature", str(SERVO_TEMPERATURE)),
                            KeyValue("Voltage", str(SERVO_VOLTAGE))]))
        self.diag.publish(arr)


def main():
    rospy.init_node("ezgripper")
    try:
        node = SimNode()
    except ValueError as e:
        rospy.logfatal("sake_sim: %s", e)
        raise SystemExit(2)
    node.run()
