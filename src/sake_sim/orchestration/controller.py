"""The control loop that makes one command close four joints, identical for every engine.

Once per control period (CONTROL_PERIOD, 10 ms):

    driver setpoint -> the servo's reference newPos(t) (a trapezoid at the motor's
    speed for the effort) -> the actuation (gripper/actuation.py; by default
    Algorithm 1 on the servo and tendon: the servo law on the tendon's closure,
    eq. 1-4, its motor and gear train, Algorithm 1 per finger routing the tendon's
    speed, each joint's torque limit the tendon's tension times its pulley) ->
    Backend.set_joint_motors -> Backend.step(n) for the n physics steps of the period

The controller owns what every actuation shares: the driver and its goals, the
servo's reference, the proximity sensors' sampling (only those the actuation
reads next, unless ``sense_all``), the mount, and the release. A released servo
is turned backwards by the springs through the tendon, as fast as they spin its
rotor up through the gears (servo.BackDrivenServo).
"""
import math

from sake_sim.gripper import actuation as actuations
from sake_sim.gripper import params as P
from sake_sim.gripper import tendon
from sake_sim.gripper.command import Stroke
from sake_sim.gripper.driver import Driver, Mode
from sake_sim.gripper.servo import BackDrivenServo, motor_command
from sake_sim.gripper.trajectory import ServoProfile
from sake_sim.model.names import ALL_SENSORS
from sake_sim import mounts
from sake_sim.scenes import objects


def ticks(seconds, period):
    """How many whole ``period``s make ``seconds`` (at least one): the rate of things
    done every so often in a loop that runs once per ``period``."""
    return max(1, int(round(seconds / period)))

#: Every sensor's reading when none is sampled (Backend.proximity_distances' NaN).
_NOT_SAMPLED = (math.nan,) * len(ALL_SENSORS)

class GripperController:
    """Runs one gripper on one backend. Each :meth:`step` is one control period
    (``period`` s, a whole number of physics steps)."""

    def __init__(self, backend, driver=None, servo_form="standard", actuation="algorithm1",
                 period=P.CONTROL_PERIOD):
        #: How the servo's motion reaches the joints (an actuations.Actuation, or its name).
        self.actuation = actuations.create(actuation, servo_form)
        if not (period > 0 and math.isfinite(period)):
            raise ValueError("control period must be positive, got %r" % (period,))
        self.backend = backend
        self.substeps = ticks(period, backend.timestep)
        self.period = self.substeps * backend.timestep
        #: The servo's driver; by default one whose stroke is the zero a calibration of
        #: this model on this engine finds (command.Stroke.default).
        self.driver = driver or Driver(stroke=Stroke.default(backend.name, backend.model))
        self.reference = ServoProfile()
        #: The servo while released: turned backwards by the springs (servo.BackDrivenServo).
        self.released = BackDrivenServo()
        #: What carries the palm (sake_sim.mounts): its moves run on minimum-jerk paths
        #: (an arm does not jump to full speed, and a step change of the lift's speed
        #: shook the object loose) and stop where they are blocked.
        self.mount = mounts.create(backend)
        self.targets = (0.0,) * 4
        self.torques = (0.0,) * 4  # the tendon's torque at each joint, N m
        self.servo_torque = 0.0  # what the gear train holds the tendon with, N m at the shaft
        self.sensor_distances = _NOT_SAMPLED  # m; NaN: not sampled (see sensors_read)
        #: Sample all four sensors, not only those the actuation reads (the ROS node sets it
        #: while its Range topics have subscribers; a recorded trial sets it).
        self.sense_all = False
        self._read = ()
        self.reports = []  # finished goals' reports, newest last, for the caller to pop
        self._sensing_every = ticks(P.PROXIMITY_PERIOD, self.period)
        self._until_sensing = 0
        self._version = self.driver.setpoint.version
        self._active = False
        self._move = None  # the driver's move (Setpoint.move) the reference is running

    def command(self, goal):
        """Starts a driver goal now, from where the servo is; returns the report of a
        goal it preempts, or None."""
        return self.driver.start(goal, self.backend.time, self.tendon)

    def closure_fraction(self):
        """The tendon closure over its range, 0 (open) .. 1 (every joint on its stop)."""
        return self.tendon / P.CLOSURE_MAX

    @property
    def tendon(self):
        """The closure the servo reads, rad."""
        return tendon.closure(self.backend.joint_positions())

    def sensors_read(self):
        """Indices (names.SENSORS) of the sensors the actuation reads in its next step,
        the only ones sampled unless ``sense_all`` (Actuation.sensors_needed: Algorithm
        1 one per finger, the coupled baseline none). Ray casts are the stack's largest
        cost, and a sensor nobody reads is not sampled."""
        return self.actuation.sensors_needed()

    def sensors_firing(self):
        r = P.PROXIMITY_RANGE
        return tuple(d <= r for d in self.sensor_distances)

    def step(self):
        b = self.backend
        t = b.time
        q = b.joint_positions()
        qd = b.joint_velocities()
        closure = tendon.closure(q)  # what the servo's encoder reads
        ref = self.reference
        if self.driver.waiting:  # else there is no goal to finish
            report = self.driver.update(t, closure, self.mean_torque(),
                                        ref.sample(t)[0], ref.finished(t))
            if report is not None:
                self.reports.append(report)
        sp = self.driver.setpoint
        if sp.version != self._version:
            self._version = sp.version
            self._on_new_setpoint(sp, t, q, closure)
        # The servo's command holds for the whole period: aim at the reference's middle.
        new_pos, vel, acc = ref.sample(t + 0.5 * self.period)
        # The sensors sample at their own rate, and at once when the actuation starts
        # reading another one (Algorithm 1: a base stopped, its tip's sensor is needed now).
        # sense_all adds sensors, never samples: what the actuation reads stays the same.
        self._until_sensing -= 1
        read = self.sensors_read()
        if self._until_sensing <= 0 or read != self._read:
            self._until_sensing = self._sensing_every
            self._read = read
            sampled = ALL_SENSORS if self.sense_all else read
            self.sensor_distances = b.proximity_distances(sampled) if sampled else _NOT_SAMPLED
        self.mount.step(t, self.period, self._pressing)
        if sp.mode == Mode.RELEASED:
            self.torques = (0.0,) * 4
            self.servo_torque = 0.0
            b.set_joint_motors(*self.released.command(q, self.period))
        else:
            cmd = self.actuation.command(sp, (new_pos, vel, acc), q, qd, closure,
                                         self.sensor_distances, b.joint_efforts, self.period)
            self.targets, self.torques, self.servo_torque = cmd.targets, cmd.torques, cmd.servo_torque
            b.set_joint_motors(cmd.speeds, cmd.limits)
        b.step(self.substeps)

    def _on_new_setpoint(self, sp, t, q, closure):
        if sp.mode == Mode.RELEASED:
            self._active = False
            self._move = None
            self.actuation.release()
            self.released.reset()  # the rotor at rest when the torque goes off
            return
        if not self._active:  # leaving release: start from where the springs left the fingers
            self._active = True
            self.actuation.reset(q)
        if sp.move == self._move:  # only the torque changed (the driver's holding torque)
            return
        # A new move, even to the same closure: its speed is its own torque's (a 100 %
        # open after a 1 % one had kept the 1 % reference's crawl, and Algorithm 1 closed
        # the tips back onto it).
        self._move = sp.move
        # The real servo's position is the tendon's: a new move starts from where the
        # fingers are, not from where a blocked reference had run ahead to.
        self.reference.hold(closure, t)
        self.reference.retarget(sp.closure, t, max_speed=reference_speed(sp.pwm))

    def _pressing(self):
        """A gripper link pressed into an object or the floor deeper than
        LIFT_STALL_PENETRATION, or the gripper pressed on them harder than the lift can
        push (LIFT_FORCE, the sum of the contacts' normal forces): the mount's stall
        check. DART's lift is prescribed motion, it never lags, whatever it pushes into:
        an open palm pressed onto a can's top sank only 2 mm into it, with ~1 MN, until
        the squeezed can flung a finger (a fuzzed divergence)."""
        b = self.backend
        force = 0.0
        for c in b.contacts() + b.floor_contacts():
            if c.penetration > P.LIFT_STALL_PENETRATION:
                return True
            force += c.normal_force or 0.0
        return force > P.LIFT_FORCE

    def lowest_lift(self):
        """The lowest palm height (z offset), m: the lift's travel, and the palm's face no
        lower than the floor (the scene's mount height minus the palm's depth)."""
        scene = getattr(self.backend, "scene", None)
        floor = -math.inf if scene is None else objects.lowest_lift(scene)
        return max(P.LIFT_LOWER, floor)

    @property
    def lift_stalled(self):
        """Height where the last mount move stopped because it was blocked, m (the palm's
        z offset); None if it was not."""
        stalled = self.mount.stalled
        return None if stalled is None else stalled[2]

    def move_palm(self, x, y, z):
        """Moves the palm to the offsets (x, y, z) from the mount's start (world frame, m)
        on a minimum-jerk path at the mount's speed, clipped to its travel and z to
        [lowest_lift(), ...]; returns the clipped target. A mount that cannot move the
        palm along an axis (the lift: x, y) takes only 0 there, else ValueError."""
        return self.mount.move_palm((x, y, z), self.backend.time, floor=self.lowest_lift())

    def lift_to(self, height):
        """Moves the palm to ``height`` (m, z offset) with x = y = 0 (move_palm); returns
        the height it goes to."""
        return self.move_palm(0.0, 0.0, height)[2]

    def mean_torque(self):
        """The torque the servo puts on the tendon now, N m at its shaft (the driver's
        report; the name is kept from when each joint had its own)."""
        return self.servo_torque

    def run(self, seconds):
        """Steps for ``seconds`` of simulated time (whole control periods)."""
        for _ in range(int(round(seconds / self.period))):
            self.step()


def reference_speed(torque):
    """Top speed of the servo's reference for a move whose PWM is capped at ``torque``
    (N m of stall torque, Setpoint.pwm), rad/s of closure: the motor's no-load speed at
    that PWM (a DC motor's no-load speed scales
    with its voltage, HW's 63 rpm at full PWM), carried to the closure. The springs'
    droop of the motor's speed (a few per cent) is left to the loop's P and I terms."""
    return max(motor_command(abs(torque))[0], MIN_REFERENCE_SPEED)


#: Slowest reference, rad/s of closure. CHOSEN: a goal at ~0 % effort still ends.
MIN_REFERENCE_SPEED = 0.05
