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

With ``~interface: noetic`` it speaks the later driver's interface B instead
(see :class:`NoeticEndpoint`). Message <-> SI conversion happens only in
:mod:`sake_sim.ros.interface`.
"""
import math
import sys
import threading
import time

import actionlib
import rospy
from control_msgs.msg import GripperCommandAction
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, TransformStamped
from sensor_msgs.msg import Range
from std_msgs.msg import Float64
from std_srvs.srv import Empty, EmptyResponse
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

from sake_sim import backends
from sake_sim.gripper import command as C
from sake_sim.gripper import params as P
from sake_sim.gripper.controller import ticks
from sake_sim.gripper.driver import Outcome
from sake_sim import mounts
from sake_sim.mounts import iiwa
from sake_sim.model import build_urdf, geometry, names
from sake_sim.pacing import Pacer, Pause
from sake_sim.ros import arm as arm_ros
from sake_sim.ros.goal_guard import GoalGuard
from sake_sim.ros.repeats import RepeatedLog
from sake_sim.ros import interface, publishing, relay, visuals
from sake_sim.ros.status import StatusTicker
from sake_sim.scenes import objects
from sake_sim.simulation import Simulation

JOINT_STATE_RATE = 100.0  # Hz, as Gazebo's joint state plugin (DRV notes)
NOETIC_JOINT_STATE_RATE = 50.0  # Hz, interface B's driver (DRV)
FEEDBACK_PERIOD = 0.05  # s of sim time between interface B feedback messages. CHOSEN.
#: /clock messages per second of sim time, at most one per control period (100 Hz).
#: CHOSEN: as gazebo_ros (pub_clock_frequency, 100 Hz); each rospy publish costs
#: about as much as a physics step, so /clock at every 1 ms step would cap the node.
CLOCK_RATE = 100.0
INTERFACES = ("driver", "noetic")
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


#: How long a finished goal stays in the action's status list, s of sim time (actionlib's
#: ``status_list_timeout``, default 5). CHOSEN: unpaced, the sim runs ~15x real time, so
#: the default kept a finished goal listed for ~0.3 s of wall time; a client that falls
#: further behind (its status queue dropping the list with the terminal state) finds its
#: active goal missing from the next list and calls it LOST. 60 s keeps it listed for
#: seconds of wall time at any pace.
STATUS_LIST_TIMEOUT = 60.0


class GripperEndpoint:
    """Interface A for one gripper: action, calibrate service, sensor/lift/object topics."""

    def __init__(self, gripper, base):
        self.gripper = gripper
        self.base = base
        if not rospy.has_param(base + "/status_list_timeout"):  # a user's setting wins
            rospy.set_param(base + "/status_list_timeout", STATUS_LIST_TIMEOUT)
        self.server = actionlib.SimpleActionServer(base, GripperCommandAction,
                                                   execute_cb=self.execute, auto_start=False)
        self.ranges = [publishing.publisher("%s/proximity/%s" % (base, s), Range)
                       for s in names.SENSORS]
        #: The objects whose poses go out on <base>/objects/<object> (through the relay).
        self.objects = [o.name for o in gripper.backend.scene.objects]
        rospy.Subscriber(base + "/lift", Float64, self.on_lift, queue_size=1)
        rospy.Subscriber(base + "/palm", Point, self.on_palm, queue_size=1)
        self.calibrate_srv = rospy.Service(base + "/calibrate", Empty, self.on_calibrate)
        self.guard = GoalGuard(self.server.action_server, base)

    def start(self):
        self.server.start()

    @property
    def action_server(self):
        return self.server.action_server  # (the SimpleActionServer's ActionServer)

    def goal_from_msg(self, cmd):
        return interface.goal_from_msg(cmd)

    def result(self, report):
        return interface.result_from_report(report, self.gripper.stroke)

    def feedback(self):
        """Feedback while moving, or None: the real interface A driver sends none."""
        return None

    def rejected_result(self):
        """A rejected goal's result: what the gripper measures now (it did not move)."""
        g = self.gripper
        with g.lock:
            return interface.result_for_rejected(g.closure(), g.controller.mean_torque(),
                                                 g.stroke)

    def on_lift(self, msg):
        h = msg.data
        if not math.isfinite(h):
            rospy.logerr("%s: lift height must be finite, got %r; ignored", self.base, h)
            return
        with self.gripper.lock:
            target = self.gripper.controller.lift_to(h)
        if target != h:
            rospy.logwarn("%s: lift %.3f m is outside [%.3f, %.3f] m (the palm at the floor, "
                          "the lift's travel); going to %.3f m", self.base, h,
                          self.gripper.controller.lowest_lift(), P.LIFT_UPPER, target)

    def on_palm(self, msg):
        target = (msg.x, msg.y, msg.z)
        try:
            with self.gripper.lock:
                clipped = self.gripper.controller.move_palm(*target)
        except ValueError as e:  # not finite, or an axis the mount does not have
            rospy.logerr("%s: palm target %s ignored: %s", self.base, target, e)
            return
        if clipped != target:
            rospy.logwarn("%s: palm target %s is outside the %s mount's travel (or the palm "
                          "below the floor); going to %s", self.base, target,
                          self.gripper.controller.mount.name, clipped)

    def on_calibrate(self, _req):
        """Calibrates; a call while a calibration runs returns when that one has ended."""
        done = self.gripper.calibrate()
        while not done.wait(0.05):
            if rospy.is_shutdown():
                break
        return EmptyResponse()

    def execute(self, goal):
        try:
            sim_goal = self.goal_from_msg(goal.command)
        except C.BadCommand as e:
            rospy.logerr("%s: rejected goal: %s", self.base, e)
            self.server.set_aborted(self.rejected_result(), text=str(e))
            return
        try:
            self._follow(self.gripper.start(sim_goal))
        except rospy.ROSException:
            if not rospy.is_shutdown():
                raise  # shutting down: the goal was aborted, the topics are gone

    def _follow(self, ticket):
        """Waits for the goal's report, relaying preemption, cancel and feedback."""
        next_feedback = 0.0
        while not ticket.done.wait(0.005):
            if self.server.is_preempt_requested():
                if not self.server.is_new_goal_available():
                    self.gripper.cancel()  # a cancel: hold where the fingers are
                ticket.done.wait(0.05)
                self.server.set_preempted(self.result(ticket.report) if ticket.report else None,
                                          text="preempted")
                return
            if rospy.is_shutdown():
                self.server.set_aborted(text="simulator shutting down")
                return
            now = self.gripper.sim_time()
            if now >= next_feedback:
                next_feedback = now + FEEDBACK_PERIOD
                fb = self.feedback()
                if fb is not None:
                    self.server.publish_feedback(fb)
        report = ticket.report
        result = self.result(report)
        if report.outcome == Outcome.SUCCEEDED:
            self.server.set_succeeded(result)
        elif report.outcome == Outcome.PREEMPTED:
            self.server.set_preempted(result, text=report.text or "preempted")
        else:
            self.server.set_aborted(result, text=report.text or "aborted")


class NoeticEndpoint(GripperEndpoint):
    """Interface B (the noetic-era driver): radians, effort 0..1, feedback, 3 s rule."""

    def goal_from_msg(self, cmd):
        return interface.noetic_goal_from_msg(cmd)

    def result(self, report):
        return interface.noetic_result_from_report(report, self.gripper.stroke)

    def rejected_result(self):
        g = self.gripper
        with g.lock:
            return interface.noetic_result_for_rejected(g.closure(), g.controller.mean_torque(),
                                                        g.stroke)

    def feedback(self):
        g = self.gripper
        return interface.noetic_feedback(g.closure(), g.controller.mean_torque(), g.stroke)


class SimNode:
    def __init__(self):
        self.interface = rospy.get_param("~interface", "driver")
        if self.interface not in INTERFACES:
            raise ValueError("unknown interface %r; valid: %s" % (self.interface,
                                                                 ", ".join(INTERFACES)))
        grippers, bases, self.ns = self._gripper_params()
        rospy.get_param("~port", "/dev/ttyUSB0")  # accepted and ignored, as DRV
        rospy.get_param("~baud", 57600)
        rospy.get_param("~baudrate", 57600)
        engine = rospy.get_param("~engine", "bullet")
        obj = rospy.get_param("~object", "soup_can")
        scene_file = rospy.get_param("~scene", "")  # a scene file replaces ~object
        model = rospy.get_param("~model", geometry.DEFAULT_MODEL)
        mount = rospy.get_param("~mount", mounts.DEFAULT_MOUNT)
        gui = bool(rospy.get_param("~gui", False))
        self.rate = float(rospy.get_param("~real_time_factor", 1.0))  # 0 = as fast as possible
        self.calibrate_on_start = bool(rospy.get_param("~calibrate_on_start", True))
        #: Gazebo's paused:=true: the physics paused once the node is ready.
        self.start_paused = bool(rospy.get_param("~paused", False))
        calibration = float(rospy.get_param("~calibration_duration", P.CALIBRATION_DURATION))
        if not (math.isfinite(calibration) and calibration >= 0):
            raise ValueError("~calibration_duration must be >= 0 s, got %r" % calibration)
        self.clock_rate = float(rospy.get_param("~clock_rate", CLOCK_RATE))
        if not (math.isfinite(self.clock_rate) and self.clock_rate > 0):
            raise ValueError("~clock_rate must be positive, got %r" % self.clock_rate)
        if engine not in backends.ENGINES:
            raise ValueError("unknown engine %r; valid: %s" % (engine, ", ".join(backends.ENGINES)))
        if not (math.isfinite(self.rate) and self.rate >= 0):
            raise ValueError("~real_time_factor must be >= 0 (0 = unpaced), got %r" % self.rate)
        if model not in geometry.MODELS:
            raise ValueError("unknown model %r; valid: %s" % (model, ", ".join(geometry.MODELS)))
        if mount not in mounts.MOUNTS:
            raise ValueError("unknown mount %r; valid: %s" % (mount, ", ".join(mounts.MOUNTS)))
        scene = objects.scene_for(scene_file or obj)
        if scene_file:
            obj = scene_file
        rules = "noetic" if self.interface == "noetic" else "driver"
        self.engine = engine
        self.sim = Simulation(grippers, engine=engine, scene=scene, gui=gui, interface=rules,
                              calibration_duration=calibration, model=model, mount=mount)
        if not rospy.has_param("robot_description"):  # sim.launch sets it from urdf/
            with open(build_urdf.description_urdf(model, mount)) as f:
                rospy.set_param("robot_description", f.read())
        #: True when this node sets its own rospy time (own_clock): at every /clock message.
        self.own_time = own_clock()
        if self.own_time:
            set_time(rospy.Time.from_sec(self.sim.time))
        self.diag = rospy.Publisher("/diagnostics", DiagnosticArray, queue_size=10)
        self.performance = publishing.publisher(PERFORMANCE_TOPIC, DiagnosticStatus)
        self._last_performance = None  # (wall, sim, engine seconds) at the last message
        kind = NoeticEndpoint if self.interface == "noetic" else GripperEndpoint
        self.endpoints = [kind(g, bases[g.name]) for g in self.sim.grippers.values()]
        #: The arm's FollowJointTrajectory server (mount iiwa; sake_sim.ros.arm).
        self.arms = []
        if mount == "iiwa":
            if len(self.endpoints) > 1:
                raise ValueError("mount iiwa carries one gripper; ~grippers names %d"
                                 % len(self.endpoints))
            self.arms = [arm_ros.ArmEndpoint(g) for g in self.sim.grippers.values()]
        self.several = len(self.endpoints) > 1
        # The topics published every period go out through the relay process
        # (ros/relay.py): /clock, the joint states, the objects' poses, the arm's state.
        channels = [relay.Channel("clock", "/clock")]
        self._clock_channel = 0
        self._joint_channels = {}
        if self.interface == "noetic":  # B's driver's own one-joint topic per gripper
            for ep in self.endpoints:
                self._joint_channels[ep.gripper.name] = len(channels)
                channels.append(relay.Channel(
                    "joints", "/%s/joint_states" % self.ns[ep.gripper.name],
                    names=[interface.NOETIC_JOINT], fields=("position",)))
        # Every joint of the model on /joint_states, on both interfaces: what
        # robot_state_publisher (and RViz, MoveIt) read the fingers' tf from.
        names_all = []
        for ep in self.endpoints:
            prefix = ep.gripper.name + "/" if self.several else ""
            names_all += [prefix + n for n in names.FINGER_JOINTS
                          + ep.gripper.backend.mount_joints]
        self._joint_channels[None] = len(channels)
        channels.append(relay.Channel("joints", rospy.resolve_name("joint_states"),
                                      names=names_all))
        self._object_channels = []
        for ep in self.endpoints:
            for name in ep.objects:
                self._object_channels.append(len(channels))
                channels.append(relay.Channel(
                    "pose", rospy.resolve_name("%s/objects/%s" % (ep.base, name)),
                    frame=WORLD_FRAME))
        # Each object's frame in tf too (world -> <object name>), where one tf tree holds
        # them and the robot (one gripper: the world -> root transform below).
        self._objects_tf_channel = None
        if not self.several and self.endpoints[0].objects:
            self._objects_tf_channel = len(channels)
            channels.append(relay.Channel("tf", "/tf", names=self.endpoints[0].objects,
                                          frame=WORLD_FRAME))
        self._arm_channels = []
        for arm in self.arms:
            self._arm_channels.append(len(channels))
            channels.append(relay.Channel("controller", rospy.resolve_name(arm_ros.STATE_TOPIC),
                                          names=iiwa.JOINTS))
        self.relay = relay.Relay(channels, rospy.get_name())
        # The model's root in the world on /tf_static (latched, as tf2_ros's static
        # broadcaster sends it; robot_state_publisher gives the links below the root), so
        # that the objects' poses and the robot's frames meet in one tf tree. One gripper
        # only: several have prefixed joint names, and robot_description describes one.
        self.world_tf = None
        if not self.several:
            backend = self.endpoints[0].gripper.backend
            self.world_tf = rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True)
            start = rospy.Time.from_sec(self.sim.time)
            self.world_tf.publish(TFMessage([root_transform(backend, start)]))
            # the objects and the table for RViz, in the objects' frames (ros/visuals.py)
            self.markers = rospy.Publisher("%s/objects/%s" % (self.endpoints[0].base, MARKERS),
                                           MarkerArray, queue_size=1, latch=True)
            self.markers.publish(visuals.object_markers(backend.scene, WORLD_FRAME, start))
        self.reset_srv = rospy.Service("~reset_world", Empty, self.on_reset_world)
        self._stop = threading.Event()
        # ~pause_physics / ~unpause_physics, as Gazebo's; paused:=true without a startup
        # calibration: sim time stays at its start until ~unpause_physics
        self.pause = Pause(paused=self.start_paused and not self.calibrate_on_start)
        self.pause_srv = rospy.Service("~pause_physics", Empty, self.on_pause_physics)
        self.unpause_srv = rospy.Service("~unpause_physics", Empty, self.on_unpause_physics)
        #: The action servers' periodic status, woken by the physics loop (ros/status.py).
        self.status = StatusTicker(self.sim.period)
        self._reported, self._stalls = {}, {}  # the last fault / lift stall logged, per gripper
        #: Faults logged once per cause, then counted (ros/repeats.py).
        self._fault_log = RepeatedLog(FAULT_LOG_PERIOD)
        self.thread = threading.Thread(target=self.loop, name="sake_sim_physics", daemon=True)
        rospy.loginfo("sake_sim: %d gripper(s) %s (%s model, %s mount) on %s over %s, "
                      "interface %s", len(grippers), list(grippers), model, mount, engine, obj,
                      self.interface)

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

    def _gripper_params(self):
        """Gripper names -> servo ids, action names, namespaces, per interface."""
        if self.interface == "driver":
            grippers = rospy.get_param("~grippers", {"main": [1]})
            if not isinstance(grippers, dict) or not grippers:
                raise ValueError("~grippers must be a dict name -> [servo ids], got %r"
                                 % (grippers,))
            return grippers, {n: "/ezgripper/" + n for n in grippers}, {}
        count = int(rospy.get_param("~no_of_grippers", 1))
        grippers, bases, ns = {}, {}, {}
        for i in range(1, count + 1):
            key = "~gripper_%d/" % i
            action = rospy.get_param(key + "action_name", "gripper_cmd")
            robot_ns = rospy.get_param(key + "robot_ns", "ezgripper_single_mount")
            name = "%s/%s" % (robot_ns, action)
            grippers[name] = rospy.get_param(key + "servo_ids", [1])
            bases[name] = "/%s/ezgripper_controller/%s" % (robot_ns, action)
            ns[name] = robot_ns
        return grippers, bases, ns

    def run(self):
        rospy.on_shutdown(self.shutdown)
        self.thread.start()
        if self.calibrate_on_start:  # like the real node: calibrate and open, then advertise
            for ep in self.endpoints:
                done = ep.gripper.calibrate()
                while not done.wait(0.05) and not rospy.is_shutdown():
                    pass
        for ep in self.endpoints + self.arms:
            ep.start()
            self.status.take_over(ep.action_server)
        if self.start_paused:
            self.on_pause_physics(None)  # (after the startup calibration; else already)
        rospy.loginfo("sake_sim: ready%s", " (paused: call %s to run)" % (
            rospy.resolve_name("~unpause_physics"),) if self.start_paused else "")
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
        dt = self.sim.period
        rate = NOETIC_JOINT_STATE_RATE if self.interface == "noetic" else JOINT_STATE_RATE
        js_every = ticks(1.0 / rate, dt)
        diag_every = ticks(DIAGNOSTICS_PERIOD, dt)
        clock_every = ticks(1.0 / self.clock_rate, dt)
        arm_every = ticks(1.0 / arm_ros.STATE_RATE, dt)
        pacer = Pacer(self.rate, self.sim.time, warn=lambda text: rospy.logwarn("sake_sim: " + text))
        n = 0
        while not self._stop.is_set() and not rospy.is_shutdown():
            if self.pause.requested:
                rospy.loginfo("sake_sim: physics paused at %.2f s", self.sim.time)
                self.pause.hold(PAUSED_STATUS_PERIOD, self.status.tick_all,
                                lambda: self._stop.is_set() or rospy.is_shutdown())
                pacer.restart(self.sim.time)
                self._last_performance = None  # (its next factor would count the pause)
                continue
            try:
                self.sim.step()  # recovers from divergences itself (SimGripper.faults)
            except Exception as e:  # an engine fault: say so, end goals, stop
                rospy.logfatal("sake_sim: simulation stopped: %s", e)
                for g in self.sim.grippers.values():
                    g.abort_all()
                rospy.signal_shutdown("simulation failed: %s" % e)
                return
            n += 1
            for arm in self.arms:
                arm.after_step()
            self.status.tick(n)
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
            if n % clock_every == 0 or n % js_every == 0:
                now = self.sim.time
                stamp = rospy.Time.from_sec(now)
                try:
                    if self.own_time:
                        set_time(stamp)
                    present = {self._clock_channel: ()}
                    if n % js_every == 0:
                        self.publish_states(stamp, present)
                    if n % arm_every == 0:
                        for arm, channel in zip(self.arms, self._arm_channels):
                            present[channel] = arm.state_values()
                    self.relay.publish(now, present)
                    if n % diag_every == 0:
                        self.publish_diagnostics(stamp)
                        self.publish_performance()
                except relay.RelayError as e:
                    if rospy.is_shutdown() or self._stop.is_set():
                        return
                    rospy.logfatal("sake_sim: %s; stopping (no /clock without it)", e)
                    for g in self.sim.grippers.values():
                        g.abort_all()
                    rospy.signal_shutdown(str(e))
                    return
                except rospy.ROSException:
                    # rospy closes every topic in its own shutdown hook, possibly while
                    # this thread is between its shutdown check and a publish.
                    if rospy.is_shutdown() or self._stop.is_set():
                        return
                    raise
            pacer.after_step(self.sim.time)

    def publish_states(self, stamp, present):
        """The joint states and the objects' poses into ``present`` (the relay's
        {channel: values}); the proximity sensors' Range topics, while listened to."""
        joints = []
        objects = iter(self._object_channels)
        for ep in self.endpoints:
            g = ep.gripper
            with g.lock:
                b = g.backend
                q, qd, tau = b.joint_positions(), b.joint_velocities(), b.joint_efforts()
                mount_q, mount_qd = b.mount_positions(), b.mount_velocities()
                dist = g.controller.sensor_distances
                poses = {name: b.object_pose(name) for name in ep.objects}
            # Sensors are sampled only for Algorithm 1 unless a Range topic is listened to
            # (a lazy publisher); a sensor not sampled yet (NaN) is not published.
            listened = [pub.get_num_connections() > 0 for pub in ep.ranges]
            g.controller.sense_all = any(listened)
            for pub, frame, d, on in zip(ep.ranges, names.SENSORS, dist, listened):
                if not on or math.isnan(d):
                    continue
                r = Range(radiation_type=Range.INFRARED, field_of_view=0.0,
                          min_range=0.0, max_range=P.PROXIMITY_RANGE,
                          range=d if d <= P.PROXIMITY_RANGE else math.inf)
                r.header.stamp, r.header.frame_id = stamp, frame
                pub.publish(r)
            for name in ep.objects:
                xyz, quat = poses[name]
                present[next(objects)] = tuple(xyz) + tuple(quat)
            if self._objects_tf_channel is not None:
                present[self._objects_tf_channel] = [v for name in ep.objects
                                                     for part in poses[name] for v in part]
            if self.interface == "noetic":
                present[self._joint_channels[g.name]] = interface.noetic_joint_positions(
                    C.tendon_closure(q), g.stroke)
            joints.append((list(q) + list(mount_q), list(qd) + list(mount_qd),
                           list(tau) + [0.0] * len(mount_q)))
        present[self._joint_channels[None]] = (
            [v for p, _, _ in joints for v in p] + [v for _, w, _ in joints for v in w]
            + [v for _, _, e in joints for v in e])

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
        node = SimNode()
    except (ValueError, relay.RelayError) as e:
        rospy.logfatal("sake_sim: %s", e)
        raise SystemExit(2)
    node.run()
