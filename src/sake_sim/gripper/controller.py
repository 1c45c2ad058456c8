"""The control loop that makes one command close four joints, identical for every engine.

Once per control period (CONTROL_PERIOD, 10 ms):

    driver setpoint -> the servo's reference newPos(t) (a trapezoid at the motor's
    speed for the effort) -> the servo law on the tendon's closure (eq. 1-4,
    saturated at the effort's torque) -> the motor it drives (servo.motor_command)
    and the torque the gear train holds the tendon with (servo.GearTrain) ->
    Algorithm 1 per finger (base/tip targets: where the tendon's motion goes) ->
    per joint a velocity motor: the tendon's speed routed to the joint Algorithm 1
    moves, the others held at their targets, every joint's torque limit the tendon's
    tension times its pulley (tendon.joint_torques) -> Backend.set_joint_motors ->
    Backend.step(n) for the n physics steps of the period

A released servo is a back-driven gearbox: motors at zero speed with the
gears' friction as their torque limit.

Neither engine has tendons, so the tendon is the shared torque limit and the
routing: the mechanism would move whichever joint resists least (with these
springs' preloads the bases first, until they meet something: PAPER II-C);
Algorithm 1 decides it from the proximity sensors, as the paper does. Where the
two disagree (a tip closing while its base is pushed back), the joint Algorithm
1 holds resists with the tendon's tension at its pulley, as a stopped base would,
and the wire it gives back goes on to the joint the tendon moves (one wire:
tendon.given_back), as Algorithm 1's line 18 aims the tip at newPos minus the
measured base.
The ``coupled`` actuation is the comparison's baseline: no sensors, both
joints of a finger follow half the closure through a position servo on the
same motors (Backend.set_position_targets).
"""
import math

from sake_sim.gripper import params as P
from sake_sim.gripper import springs, tendon
from sake_sim.gripper.springs import spring_torque
from sake_sim.gripper.algorithm1 import FingerUnderactuation
from sake_sim.gripper.driver import Driver, Mode
from sake_sim.gripper.servo import GearTrain, ServoLaw, motor_command
from sake_sim.gripper.trajectory import ServoProfile
from sake_sim.model.names import ALL_SENSORS
from sake_sim import mounts
from sake_sim.scenes import objects

ACTUATIONS = ("algorithm1", "coupled")


def ticks(seconds, period):
    """How many whole ``period``s make ``seconds`` (at least one): the rate of things
    done every so often in a loop that runs once per ``period``."""
    return max(1, int(round(seconds / period)))

#: Every sensor's reading when none is sampled (Backend.proximity_distances' NaN).
_NOT_SAMPLED = (math.nan,) * len(ALL_SENSORS)

#: Which joint of a finger the tendon's motion goes to in each Algorithm 1 phase:
#: joint speed per unit of closure speed (base, tip). A joint alone turns at the
#: closure's rate over its pulley's weight; pressing, both take half (w_b + w_t = 2).
_ROUTE = {"close_base": (1.0 / tendon.BASE_WEIGHT, 0.0),
          "open_base": (1.0 / tendon.BASE_WEIGHT, 0.0),
          "close_tip": (0.0, 1.0 / tendon.TIP_WEIGHT), "open_tip": (0.0, 1.0 / tendon.TIP_WEIGHT),
          "press": (0.5, 0.5), "idle": (0.0, 0.0)}
#: A joint the tendon does not move is held at its Algorithm 1 target at the servo
#: loop's own rate, 1/s (KP over the motor's damping, ~45 /s; T times it is 0.45).
_HOLD_RATE = P.SERVO_KP / (P.SERVO_MOTOR_DAMPING * P.SERVO_TURN_PER_CLOSURE)


class GripperController:
    """Runs one gripper on one backend. Each :meth:`step` is one control period
    (``period`` s, a whole number of physics steps)."""

    def __init__(self, backend, driver=None, servo_form="standard", actuation="algorithm1",
                 period=P.CONTROL_PERIOD):
        if actuation not in ACTUATIONS:
            raise ValueError("actuation must be one of %s, got %r" % (ACTUATIONS, actuation))
        if not (period > 0 and math.isfinite(period)):
            raise ValueError("control period must be positive, got %r" % (period,))
        self.backend = backend
        self.substeps = ticks(period, backend.timestep)
        self.period = self.substeps * backend.timestep
        self.driver = driver or Driver()
        self.actuation = actuation
        self.servo = ServoLaw(1, servo_form)
        self.gear_train = GearTrain()
        self.fingers = (FingerUnderactuation(), FingerUnderactuation())
        self.reference = ServoProfile()
        #: What carries the palm (sake_sim.mounts): its moves run on minimum-jerk paths
        #: (an arm does not jump to full speed, and a step change of the lift's speed
        #: shook the object loose) and stop where they are blocked.
        self.mount = mounts.create(backend)
        self.targets = (0.0,) * 4
        self.torques = (0.0,) * 4  # the tendon's torque at each joint, N m
        self.servo_torque = 0.0  # what the gear train holds the tendon with, N m at the shaft
        self.sensor_distances = _NOT_SAMPLED  # m; NaN: not sampled (see sensors_read)
        #: Sample all four sensors, not only those Algorithm 1 reads (the ROS node sets it
        #: while its Range topics have subscribers; a recorded trial sets it).
        self.sense_all = False
        self._read = ()
        self.reports = []  # finished goals' reports, newest last, for the caller to pop
        self._sensing_every = ticks(P.PROXIMITY_PERIOD, self.period)
        self._until_sensing = 0
        self._version = self.driver.setpoint.version
        self._active = False
        self._move = None  # the driver's move (Setpoint.move) the reference is running
        self._routes = (0.0,) * 4  # joint speed per closure speed, by Algorithm 1's phases

    def command(self, goal):
        """Starts a driver goal now, from where the servo is; returns the report of a
        goal it preempts, or None."""
        return self.driver.start(goal, self.backend.time, self.tendon)

    def closure_fraction(self):
        """The tendon closure over its range, 0 (open) .. 1 (closed)."""
        return self.tendon / P.CLOSURE_MAX

    @property
    def tendon(self):
        """The closure the servo reads, rad."""
        return tendon.closure(self.backend.joint_positions())

    def sensors_read(self):
        """Indices (names.SENSORS) of the sensors Algorithm 1 reads in its next step,
        the only ones sampled unless ``sense_all``. Per finger that is one sensor: the
        base's until the base has stopped (PAPER Alg. 1 line 17), then the tip's
        (line 19); the coupled baseline reads none. Ray casts are the stack's largest
        cost, and a sensor nobody reads is not sampled."""
        if self.actuation == "coupled":
            return ()
        f1, f2 = self.fingers  # names.SENSORS order: base 1, tip 1, base 2, tip 2
        return (1 if f1.base_stopped else 0, 3 if f2.base_stopped else 2)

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
        # The sensors sample at their own rate, and at once when Algorithm 1 starts
        # reading another one (a base stopped: its tip's sensor is needed now).
        # sense_all adds sensors, never samples: what Algorithm 1 reads stays the same.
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
            b.set_joint_motors((0.0,) * 4, (P.SERVO_BACKDRIVE_FRICTION,) * 4)
        elif self.actuation == "coupled":
            half = 0.5 * new_pos
            self.targets = (half,) * 4
            self.servo_torque = sp.torque
            self.torques = tendon.joint_torques(sp.torque)
            b.set_position_targets(self.targets, self.torques)
        else:
            self._algorithm1(sp, new_pos, vel, acc, q, qd, closure)
        b.step(self.substeps)

    def _algorithm1(self, sp, new_pos, vel, acc, q, qd, closure):
        r = P.PROXIMITY_RANGE
        d = self.sensor_distances
        T = self.period
        # The one servo: its law on the tendon's closure, its motor, its gear train.
        rate = tendon.closure_rate(qd)
        tau = self.servo.torques((new_pos,), (vel,), (acc,), (closure,), (rate,),
                                 sp.torque, T)[0]
        # The joints the tendon moves, less those on their closed stop (the stop, not the
        # motor, takes their load there: they give no way, like a stalled joint).
        moving = [w > 0.0 and qj < P.ON_CLOSED_STOP for w, qj in zip(self._routes, q)]
        gears = self.gear_train
        held = gears.torque(tau, tendon.load(self.backend.joint_efforts(), moving))
        self.servo_torque = held
        # The motor's speed: driving, under the springs it moves (a DC motor's quasi-static
        # speed (tau - load) / b, so that a position held against them is at rest, not a
        # limit cycle). Stuck in torque mode, on a grip, its free speed: the joints stall
        # and press. Stuck at a position, the quasi-static speed but never paying out:
        # the free speed there crept on past the goal until the gears let go, a saw tooth.
        if gears.stuck and sp.mode is Mode.TORQUE:
            speed = motor_command(tau)[0]
        else:
            speed = motor_command(tau - self._spring_load(q))[0]
            if gears.stuck and speed < 0.0:
                speed = 0.0
        if tau < 0.0:
            # Paying out, the tendon cannot push a finger open, nor hold one closed with more
            # than the springs pull on it: it only restrains them to the servo's speed. (With
            # the motor's torque here, a base held by Algorithm 1 pressed two interlocked
            # fingers together and an open goal never opened them.)
            torques = tuple(-spring_torque(qj, k) for qj, k in zip(q, springs.RATES))
        else:
            torques = tendon.joint_torques(held)
        self.torques = torques
        f1, f2 = self.fingers
        b1, t1 = f1.step(new_pos, q[0], q[1], d[0] <= r, d[1] <= r)
        b2, t2 = f2.step(new_pos, q[2], q[3], d[2] <= r, d[3] <= r)
        self.targets = targets = (b1, t1, b2, t2)
        self._routes = routes = _ROUTE[f1.phase] + _ROUTE[f2.phase]
        # Each joint's motor: the tendon's speed where Algorithm 1 sends it, else held
        # at its target; the tension at its pulley as its limit. A motor never drives a
        # joint into a stop: within the period it covers at most half the way there
        # (DART exploded when a base met its stop at the tendon's 4.5 rad/s).
        lo, hi, friction = P.JOINT_LOWER, P.JOINT_UPPER, P.SERVO_BACKDRIVE_FRICTION
        v_max = P.JOINT_VELOCITY_LIMIT
        half_rate = 0.5 / T
        speeds, limits = [], []
        # Closing, the wire a held joint gives back as it is pushed open goes on to the
        # joint the tendon moves (tendon.given_back), up to the fastest a joint turns.
        given = tendon.given_back(routes, qd) if speed > 0.0 else (0.0,) * 4
        for route, target, qj, tj, extra in zip(routes, targets, q, torques, given):
            if not route:
                v = _HOLD_RATE * (target - qj)
            elif extra:
                v = min(route * speed + extra, v_max)
            else:
                v = route * speed
            v_lo, v_hi = (lo - qj) * half_rate, (hi - qj) * half_rate
            speeds.append(v_lo if v < v_lo else v_hi if v > v_hi else v)
            limits.append(tj if tj > friction else friction)
        self.backend.set_joint_motors(speeds, limits)

    def _spring_load(self, q):
        """The springs' torque on the servo's shaft through the joints the tendon moves now,
        N m (virtual work: each joint's spring times its speed per shaft speed)."""
        k = P.SERVO_TURN_PER_CLOSURE
        return sum(route * -spring_torque(qj, rate)
                   for route, qj, rate in zip(self._routes, q, springs.RATES)) / k

    def _on_new_setpoint(self, sp, t, q, closure):
        if sp.mode == Mode.RELEASED:
            self._active = False
            self._move = None
            self.gear_train.reset()
            return
        if not self._active:  # leaving release: start from where the springs left the fingers
            self._active = True
            for k, finger in enumerate(self.fingers):
                finger.reset(q[2 * k], q[2 * k + 1])
            self.servo.reset()
            self.gear_train.reset()
        if sp.move == self._move:  # only the torque changed (the driver's holding torque)
            return
        # A new move, even to the same closure: its speed is its own torque's (a 100 %
        # open after a 1 % one had kept the 1 % reference's crawl, and Algorithm 1 closed
        # the tips back onto it).
        self._move = sp.move
        # The real servo's position is the tendon's: a new move starts from where the
        # fingers are, not from where a blocked reference had run ahead to.
        self.reference.hold(closure, t)
        self.reference.retarget(sp.closure, t, max_speed=reference_speed(sp.torque))

    def _pressing(self):
        """A gripper link pressed into an object or the floor deeper than
        LIFT_STALL_PENETRATION (the mount's stall check: DART's lift is prescribed
        motion, it never lags, whatever it pushes into)."""
        b = self.backend
        return any(c.penetration > P.LIFT_STALL_PENETRATION
                   for c in b.contacts() + b.floor_contacts())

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
    """Top speed of the servo's reference for a move at ``torque`` (N m), rad/s of
    closure: the motor's no-load speed at that PWM (a DC motor's no-load speed scales
    with its voltage, HW's 63 rpm at full PWM), carried to the closure. The springs'
    droop of the motor's speed (a few per cent) is left to the loop's P and I terms."""
    return max(motor_command(abs(torque))[0], MIN_REFERENCE_SPEED)


#: Slowest reference, rad/s of closure. CHOSEN: a goal at ~0 % effort still ends.
MIN_REFERENCE_SPEED = 0.05
