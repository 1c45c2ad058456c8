"""The ROS shell: a simulated EZGripper with the real ezgripper_driver's interface A.

Per gripper ``<name>`` of ``~grippers`` (default ``{main: [1]}``):

* action ``/ezgripper/<name>`` (control_msgs/GripperCommandAction),
* service ``/ezgripper/<name>/calibrate`` (std_srvs/Empty),
* ``/diagnostics`` at 1 Hz in the driver's format,

plus what ROS users expect of a simulator (the topics of every period written by the
relay process, ros/relay.py): ``/clock`` (sim time),
``joint_states`` at 100 Hz, ``robot_description``, the service ``~reset_world``
(std_srvs/Empty, as Gazebo's: the scene's initial state, the clock running on), the four proximity
sensors as sensor_msgs/Range on ``<base>/proximity/<frame>`` (all four are
sampled while any of them has a subscriber, else only those Algorithm 1 reads),
``<base>/lift`` (std_msgs/Float64, m) and ``<base>/palm`` (geometry_msgs/Point,
m, offsets from the mount's start: the gantry moves x and y too) to move the
mount, and the objects'
poses on ``<base>/objects/<object>`` (geometry_msgs/PoseStamped, frame
``world``), where ``<base>`` is the gripper's action name.

With ``~interface: noetic`` it speaks the later driver's interface B instead.
The node's parts: its parameters as one checked value (ros/config.py), each
gripper's action and topics (ros/endpoints.py) in its interface's units (the one
place where units convert: ros/interface.py), and the relay's channels
(ros/channels.py).
"""
import math
import sys
import threading
import time

import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import Range
from std_srvs.srv import Empty, EmptyResponse
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

from sake_sim.gripper import params as P
from sake_sim.model import build_urdf, mounts, names
from sake_sim.orchestration.controller import ticks
from sake_sim.orchestration.pacing import Pacer, Pause
from sake_sim.orchestration.simulation import Simulation
from sake_sim.ros import arm as arm_ros
from sake_sim.ros import interface, publishing, relay, visuals
from sake_sim.ros.channels import ChannelLayout, GripperReading
from sake_sim.ros.config import NodeConfig
from sake_sim.ros.endpoints import GripperEndpoint
from sake_sim.ros.repeats import RepeatedLog
from sake_sim.ros.status import StatusTicker
from sake_sim.scenes import named

WORLD_FRAME = names.WORLD_FRAME
#: The latched MarkerArray of the objects and the table for RViz: <base>/objects/MARKERS.
MARKERS = "markers"
DIAGNOSTICS_PERIOD = 1.0  # s, the real driver's rate (DRV)
#: The simulator's own figures (diagnostic_msgs/DiagnosticStatus, at DIAGNOSTICS_PERIOD of
#: sim time), as Gazebo's /gazebo/performance_metrics: the real-time factor, and the
#: time spent in the engine's own step calls (the most any stack could reach here).
PERFORMANCE_TOPIC = "~performance"
#: The simulated servo does not heat: it reports this temperature and voltage. CHOSEN.
SERVO_TEMPERATURE = 35.0  # deg C (real driver warns at 65, errors at 70)
SERVO_VOLTAGE = 12.0  # V, MX-64AR's nominal supply (HW)
#: /diagnostics reports a recovered divergence as ERROR for this long, s of sim time.
#: CHOSEN: five of the 1 Hz messages, so a monitor sampling them cannot miss it.
FAULT_REPORT_PERIOD = 5.0
#: A fault that recurs is logged once, then as a count at most this often, s of wall
#: time. CHOSEN: a screenful of log a minute, at most.
FAULT_LOG_PERIOD = 10.0
#: The interpreter's thread switch interval in the node, s (Python's default: 5 ms).
#: Unpaced, the physics thread never waits (ros/publishing.py), so the node's other
#: threads (goals, cancels, services) get the interpreter when they have waited this
#: long for it: at 5 ms a goal started 2.3 s of sim late. CHOSEN: 0.5 ms, a tenth of a
#: 10x unpaced control period. (A yield once a period did the same, but time.sleep(0)
#: costs ~55 us here, the kernel's timer slack on a zero sleep: 5 % of a period.)
SWITCH_INTERVAL = 0.0005
#: While the physics is paused (~pause_physics), the action servers' status still goes
#: out this often, s of wall time, so that clients connect (actionlib's wait_for_server
#: waits for a status). CHOSEN: actionlib's default status rate, 5 Hz.
PAUSED_STATUS_PERIOD = 0.2
#: How long ~pause_physics waits for the physics thread to finish its period, wall s.
#: CHOSEN: far above a period's wall time (under 10 ms; the mesh model's slowest ~30 ms).
PAUSE_TIMEOUT = 5.0


def root_transform(backend, stamp):
    """The model's root link in WORLD_FRAME (upright where the mount stands it)."""
    t = TransformStamped()
    t.header.stamp, t.header.frame_id, t.child_frame_id = stamp, WORLD_FRAME, backend.root_link
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = (
        backend.root_position)
    t.transform.rotation.w = 1.0
    return t


class SimNode:
    """The simulator as the driver's node: the Simulation, one endpoint per gripper (and
    the arm's), the relay of every period's topics, the world's services and the
    physics thread."""

    def __init__(self, config=None):
        self.config = config = config or NodeConfig.from_params(rospy.get_param)
        self.units = interface.UNITS[config.interface]
        self.engine = config.engine
        self.rate = config.real_time_factor
        self.sim = Simulation(config.servo_ids, engine=config.engine,
                              scene=named.scene_for(config.scene, target=config.target or None),
                              gui=config.gui,
                              interface=config.interface,
                              calibration_duration=config.calibration_duration,
                              model=config.model, mount=config.mount)
        if not rospy.has_param("robot_description"):  # sim.launch sets it from urdf/
            with open(build_urdf.description_urdf(config.model, config.mount)) as f:
                rospy.set_param("robot_description", f.read())
        #: True when this node sets its own rospy time (own_clock): at every /clock message.
        self.own_time = own_clock()
        if self.own_time:
            set_time(rospy.Time.from_sec(self.sim.time))
        self.diag = rospy.Publisher("/diagnostics", DiagnosticArray, queue_size=10)
        self.performance = publishing.publisher(PERFORMANCE_TOPIC, DiagnosticStatus)
        self._last_performance = None  # (wall, sim, engine seconds) at the last message
        self.endpoints = [GripperEndpoint(self.sim.grippers[g.name], g.action, self.units)
                          for g in config.grippers]
        #: The arm's FollowJointTrajectory server (mount iiwa; sake_sim.ros.arm).
        self.arms = ([arm_ros.ArmEndpoint(g) for g in self.sim.grippers.values()]
                     if config.mount in mounts.ARMS else [])
        self.several = len(self.endpoints) > 1
        # The topics published every period go out through the relay process.
        self.layout = ChannelLayout(self.endpoints, self.arms, self.units,
                                    {g.name: g.namespace for g in config.grippers},
                                    rospy.resolve_name, WORLD_FRAME, arm_ros.STATE_TOPIC)
        self.relay = relay.Relay(self.layout.channels, rospy.get_name())
        self._publish_world()
        self._stop = threading.Event()
        # ~pause_physics / ~unpause_physics, as Gazebo's; paused:=true without a startup
        # calibration: sim time stays at its start until ~unpause_physics
        self.pause = Pause(paused=config.paused and not config.calibrate_on_start)
        self._advertise_world_services()
        #: The action servers' periodic status, woken by the physics loop (ros/status.py).
        self.status = StatusTicker(self.sim.period)
        self._reported, self._stalls = {}, {}  # the last fault / lift stall logged, per gripper
        #: Faults logged once per cause, then counted (ros/repeats.py).
        self._fault_log = RepeatedLog(FAULT_LOG_PERIOD)
        self.thread = threading.Thread(target=self.loop, name="sake_sim_physics", daemon=True)
        rospy.loginfo("sake_sim: %d gripper(s) %s (%s model, %s mount) on %s over %s, "
                      "interface %s", len(self.endpoints), list(config.servo_ids),
                      config.model, config.mount, config.engine, config.scene, config.interface)

    def _publish_world(self):
        """The model's root in the world on /tf_static (latched, as tf2_ros's static
        broadcaster sends it; robot_state_publisher gives the links below the root), so
        that the objects' poses and the robot's frames meet in one tf tree, and the
        objects' markers for RViz. One gripper only: several have prefixed joint names,
        and robot_description describes one."""
        self.world_tf = None
        if self.several:
            return
        backend = self.endpoints[0].gripper.backend
        self.world_tf = rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True)
        start = rospy.Time.from_sec(self.sim.time)
        self.world_tf.publish(TFMessage([root_transform(backend, start)]))
        self.markers = rospy.Publisher("%s/objects/%s" % (self.endpoints[0].base, MARKERS),
                                       MarkerArray, queue_size=1, latch=True)
        self.markers.publish(visuals.object_markers(backend.scene, WORLD_FRAME, start))

    def _advertise_world_services(self):
        self.reset_srv = rospy.Service("~reset_world", Empty, self.on_reset_world)
        self.pause_srv = rospy.Service("~pause_physics", Empty, self.on_pause_physics)
        self.unpause_srv = rospy.Service("~unpause_physics", Empty, self.on_unpause_physics)

    def on_reset_world(self, _req):
        """Every gripper's world back to the scene's initial state (SimGripper.reset_world):
        between a learner's episodes, as Gazebo's /gazebo/reset_world. Goals in flight
        end ABORTED (the arm's too, at the next period), and the clock runs on."""
        for g in self.sim.grippers.values():
            g.reset_world()
        rospy.loginfo("sake_sim: world reset to the scene's initial state at %.2f s",
                      self.sim.time)
        return EmptyResponse()

    def on_pause_physics(self, _req):
        """Stops the physics, and with it sim time, at the end of the period under way, as
        Gazebo's /gazebo/pause_physics; returns once it has stopped. Everything that runs
        in sim time waits (goals, the arm's trajectories, a calibration, the driver's
        timeouts); goals are still taken, cancels and ~reset_world still act, and the
        action servers' status goes on (PAUSED_STATUS_PERIOD). Pausing a paused world
        does nothing."""
        try:
            self.pause.request(lambda: self.thread.is_alive() and not self._stop.is_set(),
                               PAUSE_TIMEOUT)
        except TimeoutError as e:
            raise rospy.ServiceException(str(e))
        return EmptyResponse()

    def on_unpause_physics(self, _req):
        """Runs the physics on from where it stopped (paced from now: the pause is not
        made up), as Gazebo's /gazebo/unpause_physics. Unpausing a running world does
        nothing."""
        if self.pause.resume():
            rospy.loginfo("sake_sim: physics running again at %.2f s", self.sim.time)
        return EmptyResponse()

    def run(self):
        rospy.on_shutdown(self.shutdown)
        self.thread.start()
        if self.config.calibrate_on_start:  # like the real node: calibrate and open, then advertise
            for ep in self.endpoints:
                done = ep.gripper.calibrate()
                while not done.wait(0.05) and not rospy.is_shutdown():
                    pass
        for ep in self.endpoints + self.arms:
            ep.start()
            self.status.take_over(ep.action_server)
        if self.config.paused:
            self.on_pause_physics(None)  # (after the startup calibration; else already)
        rospy.loginfo("sake_sim: ready%s", " (paused: call %s to run)" % (
            rospy.resolve_name("~unpause_physics"),) if self.config.paused else "")
        rospy.spin()

    def shutdown(self):
        """Stops the physics thread and ends every waiting goal, so no client hangs.

        The engines are released only once the physics thread has stopped: it may be
        inside a step when rospy starts shutting down.
        """
        self._stop.set()
        self.status.stop()
        for g in self.sim.grippers.values():
            g.abort_all()
        for arm in self.arms:
            arm.abort_all("simulator shutting down")
        if threading.current_thread() is self.thread:
            return  # called from the physics thread itself (it asked for the shutdown)
        self.thread.join(timeout=30.0)
        if self.thread.is_alive():
            rospy.logwarn("sake_sim: physics thread did not stop; leaving the engines open")
            return
        self.sim.close()
        self.relay.close()

    def loop(self):
        """The physics thread: a period of every gripper, then what is due of the topics
        (/clock, joint states, the arm's state, diagnostics), paced against the wall."""
        dt = self.sim.period
        every = {"joints": ticks(1.0 / self.units.joint_state_rate, dt),
                 "diagnostics": ticks(DIAGNOSTICS_PERIOD, dt),
                 "clock": ticks(1.0 / self.config.clock_rate, dt),
                 "arm": ticks(1.0 / arm_ros.STATE_RATE, dt)}
        pacer = Pacer(self.rate, self.sim.time, warn=lambda text: rospy.logwarn("sake_sim: " + text))
        n = 0
        while not self._stop.is_set() and not rospy.is_shutdown():
            if self.pause.requested:
                self._hold_paused(pacer)
                continue
            if not self._step():
                return
            n += 1
            for arm in self.arms:
                arm.after_step()
            self.status.tick(n)
            self._log_faults()
            if (n % every["clock"] == 0 or n % every["joints"] == 0) and not self._publish(n, every):
                return
            pacer.after_step(self.sim.time)

    def _hold_paused(self, pacer):
        rospy.loginfo("sake_sim: physics paused at %.2f s", self.sim.time)
        self.pause.hold(PAUSED_STATUS_PERIOD, self.status.tick_all,
                        lambda: self._stop.is_set() or rospy.is_shutdown())
        pacer.restart(self.sim.time)
        self._last_performance = None  # (its next factor would count the pause)

    def _step(self):
        """One period; False when the engine failed (the goals ended, the node stopping)."""
        try:
            self.sim.step()  # recovers from divergences itself (SimGripper.faults)
            return True
        except Exception as e:  # an engine fault: say so, end goals, stop
            rospy.logfatal("sake_sim: simulation stopped: %s", e)
            self._stop_with("simulation failed: %s" % e)
            return False

    def _stop_with(self, reason):
        for g in self.sim.grippers.values():
            g.abort_all()
        rospy.signal_shutdown(reason)

    def _log_faults(self):
        """A recovered divergence (once per cause, then counted) and a blocked mount."""
        for g in self.sim.grippers.values():
            if len(g.faults) and g.faults[-1] is not self._reported.get(g.name):
                self._reported[g.name] = g.faults[-1]
                line = self._fault_log.line(g.faults[-1][1], time.monotonic())
                if line is not None:
                    rospy.logerr("sake_sim: gripper %s: %s", g.name, line)
            stalled = g.controller.lift_stalled
            if stalled is not None and self._stalls.get(g.name) != stalled:
                self._stalls[g.name] = stalled
                rospy.logwarn("sake_sim: gripper %s: the mount is blocked with the palm at "
                              "%.3f m and stopped there", g.name, stalled)

    def _publish(self, n, every):
        """What is due at period ``n``; False when the node must stop (the relay died)."""
        now = self.sim.time
        stamp = rospy.Time.from_sec(now)
        try:
            if self.own_time:
                set_time(stamp)
            present = {self.layout.clock: ()}
            if n % every["joints"] == 0:
                self.publish_states(stamp, present)
            if n % every["arm"] == 0:
                for arm, channel in zip(self.arms, self.layout.arms):
                    present[channel] = arm.state_values()
            self.relay.publish(now, present)
            if n % every["diagnostics"] == 0:
                self.publish_diagnostics(stamp)
                self.publish_performance()
        except relay.RelayError as e:
            if rospy.is_shutdown() or self._stop.is_set():
                return False
            rospy.logfatal("sake_sim: %s; stopping (no /clock without it)", e)
            self._stop_with(str(e))
            return False
        except rospy.ROSException:
            # rospy closes every topic in its own shutdown hook, possibly while
            # this thread is between its shutdown check and a publish.
            if rospy.is_shutdown() or self._stop.is_set():
                return False
            raise
        return True

    def publish_states(self, stamp, present):
        """The joint states and the objects' poses into ``present`` (the relay's
        {channel: values}); the proximity sensors' Range topics, while listened to."""
        readings = []
        for ep in self.endpoints:
            with ep.gripper.lock:
                reading = GripperReading(ep.gripper, ep.objects)
            self._publish_ranges(ep, reading.distances, stamp)
            readings.append((ep, reading))
        self.layout.put_states(present, readings)

    @staticmethod
    def _publish_ranges(ep, distances, stamp):
        """Sensors are sampled only for Algorithm 1 unless a Range topic is listened to
        (a lazy publisher); a sensor not sampled yet (NaN) is not published."""
        listened = [pub.get_num_connections() > 0 for pub in ep.ranges]
        ep.gripper.controller.sense_all = any(listened)
        for pub, frame, d, on in zip(ep.ranges, names.SENSORS, distances, listened):
            if not on or math.isnan(d):
                continue
            r = Range(radiation_type=Range.INFRARED, field_of_view=0.0,
                      min_range=0.0, max_range=P.PROXIMITY_RANGE,
                      range=d if d <= P.PROXIMITY_RANGE else math.inf)
            r.header.stamp, r.header.frame_id = stamp, frame
            pub.publish(r)

    def publish_performance(self):
        """The real-time factor and the engine's share since the last message, and the
        running totals they come from (a benchmark takes differences of those)."""
        wall, sim = time.monotonic(), self.sim.time
        engine = sum(g.backend.engine_seconds for g in self.sim.grippers.values())
        last, self._last_performance = self._last_performance, (wall, sim, engine)
        if last is None or self.performance.get_num_connections() == 0:
            return
        d_wall, d_sim, d_engine = wall - last[0], sim - last[1], engine - last[2]
        values = {"sim time (s)": "%.3f" % sim, "wall time (s)": "%.6f" % wall,
                  "engine time (s)": "%.6f" % engine,
                  "relay wait time (s)": "%.6f" % self.relay.waited,
                  "real-time factor": "%.2f" % (d_sim / d_wall if d_wall > 0 else math.inf),
                  "engine's real-time factor": "%.2f" % (
                      d_sim / d_engine if d_engine > 0 else math.inf)}
        self.performance.publish(DiagnosticStatus(
            level=DiagnosticStatus.OK, name="sake_sim", message="running",
            hardware_id=self.engine,
            values=[KeyValue(k, v) for k, v in values.items()]))

    def publish_diagnostics(self, stamp):
        arr = DiagnosticArray()
        arr.header.stamp = stamp
        now = self.sim.time
        for ep in self.endpoints:
            faults = ep.gripper.faults
            level, message = DiagnosticStatus.OK, "OK"
            if faults and now - faults[-1][0] < FAULT_REPORT_PERIOD:
                level, message = DiagnosticStatus.ERROR, faults[-1][1]
            for sid in ep.gripper.servo_ids:
                arr.status.append(DiagnosticStatus(
                    level=level, message=message,
                    name="Gripper '%s' servo %s" % (ep.gripper.name, sid), hardware_id=str(sid),
                    values=[KeyValue("Temperature", str(SERVO_TEMPERATURE)),
                            KeyValue("Voltage", str(SERVO_VOLTAGE))]))
        self.diag.publish(arr)


def own_clock():
    """Makes this node its own clock: returns True if rospy runs on sim time here.

    rospy subscribes every node with /use_sim_time to /clock in init_node, this one
    too, though it is /clock's source: each of its /clock messages went out over TCP and
    came back, deserialised on a thread of its own, the GIL passed back and forth
    (the node at half the bare simulation's speed unpaced). The node instead drops that
    subscription and sets rospy's time itself (``rospy.rostime._set_rostime``, the call
    rospy's own /clock callback makes) as it hands each /clock to its relay, as
    gazebo_ros sets roscpp's time from its world.
    """
    import rospy.impl.simtime as simtime
    sub = getattr(simtime, "_clock_sub", None)
    if sub is None:  # wall-clock time: nothing to replace
        return False
    sub.unregister()
    simtime._clock_sub = None
    return True


def set_time(stamp):
    """This node's rospy time, on sim time (own_clock)."""
    rospy.rostime._set_rostime(stamp)


def main():
    sys.setswitchinterval(SWITCH_INTERVAL)
    rospy.init_node("ezgripper")  # a launch file's name= overrides (interface B: ezgripper_controller)
    try:
        node = SimNode(NodeConfig.from_params(rospy.get_param))
    except (ValueError, relay.RelayError) as e:
        rospy.logfatal("sake_sim: %s", e)
        raise SystemExit(2)
    node.run()
