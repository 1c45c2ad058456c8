"""How the one servo's motion reaches the four joints: the actuation strategies.

The controller (orchestration/controller.py) runs the driver and the servo's
reference; once per control period an actuation turns them into each joint's
velocity motor (a speed and a torque limit, Backend.set_joint_motors). Each
strategy owns its state and phases and says which proximity sensors it reads
next, so the controller samples only those.

* :class:`Algorithm1Actuation` (``"algorithm1"``, the default): the paper's
  Algorithm 1 per finger (gripper/algorithm1.py) on the servo and tendon: the
  servo law (eq. 1-4) on the tendon's closure, its DC motor and gear train
  (gripper/servo.py), the motor's speed routed to the joint Algorithm 1 moves,
  every joint's torque limit the tendon's tension times its pulley
  (gripper/tendon.py).
* :class:`CoupledActuation` (``"coupled"``): the comparison's baseline, no
  sensors: both joints of a finger follow half the closure through a position
  servo on the same motors, at the effort's torque.

The engines have no tendons, so the tendon is the shared torque limit and the
routing: the mechanism would move whichever joint resists least (with these
springs' preloads the bases first, until they meet something: PAPER II-C);
Algorithm 1 decides it from the proximity sensors, as the paper does. Where the
two disagree (a tip closing while its base is pushed back), the joint Algorithm
1 holds resists with the tendon's tension at its pulley, as a stopped base would,
and the wire it gives back goes on to the joint the tendon moves (one wire:
tendon.given_back), as Algorithm 1's line 18 aims the tip at newPos minus the
measured base.
"""
import abc

from sake_sim.gripper import params as P
from sake_sim.gripper import springs, tendon
from sake_sim.gripper.algorithm1 import FingerUnderactuation
from sake_sim.gripper.driver import Mode
from sake_sim.gripper.servo import GearTrain, ServoLaw, motor_command
from sake_sim.gripper.springs import spring_torque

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


class Command:
    """One period's output of an actuation: each joint's motor (``speeds`` rad/s,
    ``limits`` N m), the joint ``targets`` (rad), the tendon's ``torques`` at the joints
    (N m) and the ``servo_torque`` the servo holds the tendon with (N m at its shaft)."""

    __slots__ = ("speeds", "limits", "targets", "torques", "servo_torque")

    def __init__(self, speeds, limits, targets, torques, servo_torque):
        self.speeds, self.limits, self.targets = speeds, limits, targets
        self.torques, self.servo_torque = torques, servo_torque


class Actuation(abc.ABC):
    """One way of driving the four joints from the servo's reference."""

    name = ""

    @abc.abstractmethod
    def reset(self, q):
        """The servo powers up (leaving release) with the joints at ``q``."""

    def release(self):
        """The servo's torque goes off (the springs open the fingers)."""

    @property
    @abc.abstractmethod
    def phases(self):
        """Per finger, the phase it is in (a name, for records)."""

    @abc.abstractmethod
    def sensors_needed(self):
        """Indices (names.SENSORS) of the sensors this actuation reads in its next period."""

    @abc.abstractmethod
    def command(self, setpoint, reference, q, qd, closure, distances, efforts, period):
        """One control period.

        Args:
          setpoint: the driver's Setpoint (mode, target closure, torque limit).
          reference: the servo's reference (closure rad, rad/s, rad/s^2) for the period.
          q, qd: the four joints (base 1, tip 1, base 2, tip 2), rad and rad/s.
          closure: the tendon's closure the servo reads, rad.
          distances: each sensor's last reading, m (NaN: not sampled).
          efforts: a callable giving the joints' last motor torques, N m (read on demand).
          period: the control period, s.
        Returns a :class:`Command`.
        """


class Algorithm1Actuation(Actuation):
    """PAPER Alg. 1 per finger, on the one servo, its gear train and the tendon."""

    name = "algorithm1"

    def __init__(self, servo_form="standard"):
        self.servo = ServoLaw(1, servo_form)
        self.gear_train = GearTrain()
        self.fingers = (FingerUnderactuation(), FingerUnderactuation())
        self._routes = (0.0,) * 4  # joint speed per closure speed, by Algorithm 1's phases

    def reset(self, q):
        for k, finger in enumerate(self.fingers):
            finger.reset(q[2 * k], q[2 * k + 1])
        self.servo.reset()
        self.gear_train.reset()

    def release(self):
        self.gear_train.reset()

    @property
    def phases(self):
        return tuple(f.phase for f in self.fingers)

    def sensors_needed(self):
        """Per finger one sensor: the base's until the base has stopped (PAPER Alg. 1
        line 17), then the tip's (line 19)."""
        f1, f2 = self.fingers  # names.SENSORS order: base 1, tip 1, base 2, tip 2
        return (1 if f1.base_stopped else 0, 3 if f2.base_stopped else 2)

    def command(self, setpoint, reference, q, qd, closure, distances, efforts, period):
        sp, (new_pos, vel, acc), r, d, T = setpoint, reference, P.PROXIMITY_RANGE, distances, period
        # The one servo: its law on the tendon's closure, its motor, its gear train.
        rate = tendon.closure_rate(qd)
        # The law's PWM is capped by the torque-limit register (sp.pwm); the torque the
        # motor gives at it, by the goal torque (sp.torque; the same but in calibration).
        pwm = self.servo.torques((new_pos,), (vel,), (acc,), (closure,), (rate,),
                                 sp.pwm, T)[0]
        tau = pwm if pwm <= sp.torque else sp.torque
        # The joints the tendon moves, less those on their closed stop (the stop, not the
        # motor, takes their load there: they give no way, like a stalled joint).
        moving = [w > 0.0 and qj < P.ON_CLOSED_STOP for w, qj in zip(self._routes, q)]
        gears = self.gear_train
        held = gears.torque(tau, tendon.load(efforts(), moving))
        # The motor's speed: driving, under the springs it moves (a DC motor's quasi-static
        # speed (tau - load) / b, so that a position held against them is at rest, not a
        # limit cycle). Stuck in torque mode, on a grip, its free speed: the joints stall
        # and press. Stuck at a position, the quasi-static speed but never paying out:
        # the free speed there crept on past the goal until the gears let go, a saw tooth.
        if gears.stuck and sp.mode is Mode.TORQUE:
            speed = motor_command(pwm)[0]
        else:
            speed = motor_command(pwm - self._spring_load(q))[0]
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
        f1, f2 = self.fingers
        b1, t1 = f1.step(new_pos, q[0], q[1], d[0] <= r, d[1] <= r)
        b2, t2 = f2.step(new_pos, q[2], q[3], d[2] <= r, d[3] <= r)
        targets = (b1, t1, b2, t2)
        self._routes = routes = _ROUTE[f1.phase] + _ROUTE[f2.phase]
        # Each joint's motor: the tendon's speed where Algorithm 1 sends it, else held
        # at its target; the tension at its pulley as its limit. A motor never drives a
        # joint into a stop: within the period it covers at most half the way there
        # (DART exploded when a base met its stop at the tendon's 4.5 rad/s).
        lo, hi, friction = P.JOINT_LOWER, P.JOINT_UPPER, P.SERVO_BACKDRIVE_FRICTION
        half_rate = 0.5 / T
        speeds, limits = [], []
        # Closing, the wire a held joint gives back as it is pushed open goes on to the
        # joints the tendon moves (tendon.given_back). That wire, not the servo's speed,
        # bounds them then: a tip taking up its base's wire turns faster than the servo
        # alone turns it (JOINT_VELOCITY_LIMIT, the URDF's limit; capped there, the free
        # close's tips waited 0.06 s on DART for wire the bases had already paid out).
        given = tendon.given_back(routes, qd) if speed > 0.0 else (0.0,) * 4
        for route, target, qj, tj, extra in zip(routes, targets, q, torques, given):
            v = route * speed + extra if route else _HOLD_RATE * (target - qj)
            v_lo, v_hi = (lo - qj) * half_rate, (hi - qj) * half_rate
            speeds.append(v_lo if v < v_lo else v_hi if v > v_hi else v)
            limits.append(tj if tj > friction else friction)
        return Command(speeds, limits, targets, torques, held)

    def _spring_load(self, q):
        """The springs' torque on the servo's shaft through the joints the tendon moves now,
        N m (virtual work: each joint's spring times its speed per shaft speed)."""
        k = P.SERVO_TURN_PER_CLOSURE
        return sum(route * -spring_torque(qj, rate)
                   for route, qj, rate in zip(self._routes, q, springs.RATES)) / k


class CoupledActuation(Actuation):
    """The baseline without sensors: each joint follows half the closure through a
    position servo on its motor, driven toward its target (clipped to the joint's
    travel) at (target - q) / POSITION_SERVO_TIME_CONSTANT, at most the joints' speed
    limit, with the tendon's torque at the effort's torque limit."""

    name = "coupled"

    def reset(self, q):
        pass

    @property
    def phases(self):
        return ("idle", "idle")

    def sensors_needed(self):
        return ()

    def command(self, setpoint, reference, q, qd, closure, distances, efforts, period):
        half = 0.5 * reference[0]
        targets = (half,) * 4
        torques = tendon.joint_torques(setpoint.torque)
        v_max, tc = P.JOINT_VELOCITY_LIMIT, P.POSITION_SERVO_TIME_CONSTANT
        aim = min(max(half, P.JOINT_LOWER), P.JOINT_UPPER)
        speeds = [max(-v_max, min(v_max, (aim - qj) / tc)) for qj in q]
        return Command(speeds, [abs(f) for f in torques], targets, torques, setpoint.torque)


#: The actuations by name (the controller's, the comparison's and run.py's choice).
ACTUATIONS = {a.name: a for a in (Algorithm1Actuation, CoupledActuation)}


def create(actuation="algorithm1", servo_form="standard"):
    """An actuation by name (ACTUATIONS), or ``actuation`` itself if it is one."""
    if isinstance(actuation, Actuation):
        return actuation
    if actuation == Algorithm1Actuation.name:
        return Algorithm1Actuation(servo_form)
    if actuation in ACTUATIONS:
        return ACTUATIONS[actuation]()
    raise ValueError("actuation must be one of %s, got %r" % (tuple(ACTUATIONS), actuation))
