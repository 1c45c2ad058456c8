"""The servo law of the paper, equations 1-4, on the servo's one coordinate in SI units.

    tau = sat_kappa( u_FF + u_FB )                                   (1)
    u_FF = K_FF1 qd + K_FF2 qdd                                      (2)
    u_FB = K_P e + K_I e qd + K_D e / qd,   e = q* - q               (3)

Equation 3 as printed multiplies the integral gain by the velocity and
divides the derivative term by it, which is singular at rest. Two forms:

* ``"standard"`` (default): a discrete PID with the feed-forward of eq. 2 on
  the *reference* derivatives (as Dynamixel's profile feed-forward does),
  ``K_I`` on the integrated error with anti-windup (the integral term never
  supplies more than ``integral_limit`` nor kappa, and stops growing while the
  output saturates in its direction), ``K_D`` on the error rate.
* ``"literal"``: eq. 2 and 3 exactly as printed, with measured velocity and
  acceleration; ``qd`` in the denominator is floored in magnitude at
  ``LITERAL_VELOCITY_GUARD`` (sign kept, 0 taken as +) so the law stays finite.

The law runs once, on the one servo: its coordinate is the tendon's closure
(the encoder, gripper/tendon.py), kappa, the PWM limit of eq. 1, is the servo's
torque limit set by the effort, and tau, the paper's PWM command, is expressed
as the stall torque it gives at the servo's shaft (N m), so the gains are in SI.

The motor (:func:`motor_command`): the PWM drives a DC motor whose torque is
tau - b w (back-EMF, b = ``SERVO_MOTOR_DAMPING``, w the shaft's speed). Carried
through the tendon to a finger link's inertia, b is enormous (dt b / I ~ 90 at
1 ms), so within a step the motor runs at its speed tau / b unless the load
stalls it, where it gives its stall torque tau: a velocity source with a torque
limit |tau|, which both engines solve implicitly in their constraint solvers
(one per joint; the controller routes the tendon's speed to the joints as
Algorithm 1 says and gives each joint the tendon's tension times its pulley).
The limit never falls below the gears' back-drive friction (a servo's finger
does not swing free at zero PWM). The implicit motor is what lets the law run
at the control period (``CONTROL_PERIOD``) rather than every physics step.

The gear train (:class:`GearTrain`): what reaches the tendon. Driving, the
motor's torque; back-driven, a lossy gear train holds up to the motor's torque
over its backward efficiency before it slips. So a grip closed at full torque
survives the driver's drop to its holding torque, until the fingers move on
(the tendon takes up slack and the motor's own torque is all it gets again) or
the load exceeds the band.
"""
from sake_sim.gripper import params as P
from sake_sim.gripper import springs, tendon

FORMS = ("standard", "literal")


def motor_command(tau, damping=P.SERVO_MOTOR_DAMPING, turn=P.SERVO_TURN_PER_CLOSURE):
    """The motor a PWM command ``tau`` (N m of stall torque at the shaft) makes:
    (closure speed rad/s, torque limit N m at the shaft)."""
    return tau / (damping * turn), tau if tau >= 0.0 else -tau


class GearTrain:
    """The torque the servo's gear train holds the tendon with, N m at the shaft.

    A lossy gear either drives or is stuck. It drives while the motor's torque
    ``tau`` can move the tendon's load, passing that torque. It sticks as soon as
    the load exceeds the motor's torque (the driver dropped the torque under a
    grip, and the joints still pull with what the close reached), whether or not
    the tendon still creeps: the motor cannot drive that load on, and the load
    cannot drive the gears back inside the band. Stuck, it holds that torque, up
    to |tau| / SERVO_BACKDRIVE_EFFICIENCY (the stuck band). (Sticking only once the
    tendon stood still lost pinches whose fingers still slid when the driver
    dropped its torque.) It drives again as soon as the motor's torque reaches what it
    holds (a new, stronger command), or once the load has stayed below the motor's
    torque for GEAR_RELEASE_PERIODS (the fingers move on freely: the object is gone).
    """

    __slots__ = ("efficiency", "held", "stuck", "_free")

    def __init__(self, efficiency=P.SERVO_BACKDRIVE_EFFICIENCY):
        if not 0.0 < efficiency <= 1.0:
            raise ValueError("back-drive efficiency must be in (0, 1], got %r" % (efficiency,))
        self.efficiency = efficiency
        self.reset()

    def reset(self):
        self.held = 0.0
        self.stuck = False  # the load holds the motor: the gear train holds the tendon
        self._free = 0  # periods in a row with the load below the motor's torque

    def torque(self, tau, load):
        """The torque on the tendon this period for a motor command ``tau`` (N m) and
        the ``load`` (N m at the shaft) the tendon carried last period."""
        if tau <= 0.0:  # paying the tendon out, or no torque: the gears follow the motor
            self.stuck = False
            self.held = -tau
            return self.held
        if not self.stuck:
            if not load > P.GEAR_STICK_RATIO * tau:
                self.held = tau
                return self.held
            self.stuck, self._free = True, 0  # keeps what it held
        self._free = self._free + 1 if load < tau else 0
        if tau >= self.held or self._free >= P.GEAR_RELEASE_PERIODS:
            self.stuck = False
            self.held = tau
            return self.held
        band = tau / self.efficiency
        self.held = self.held if self.held < band else band
        return self.held


class BackDrivenServo:
    """A released servo (torque off, DRV: the springs open the fingers), turned backwards
    by the springs through the tendon.

    The tendon is inextensible, so the fingers open only as fast as it pays out, and it
    pays out as fast as the springs spin the servo's rotor up through its gears: its
    inertia reflected to the shaft, J = SERVO_ROTOR_INERTIA x SERVO_GEAR_RATIO^2, against
    the springs' pull on the shaft less the gears' friction. Each period the payout speed
    (rad/s of closure) integrates that acceleration, and every joint opens at its share of
    it (in proportion to its angle, so that all reach open together; by virtual work the
    springs' pull on the shaft is sum(tau_j q_j) / (closure k)). Each joint's motor runs
    at that speed with the spring's torque and the gears' friction as its limit: the
    tendon restrains the spring, it cannot push a finger open beyond that.
    """

    __slots__ = ("payout", "inertia")

    def __init__(self, inertia=P.SERVO_ROTOR_INERTIA * P.SERVO_GEAR_RATIO ** 2):
        self.inertia = inertia  # kg m^2 at the servo's shaft
        self.payout = 0.0

    def reset(self):
        self.payout = 0.0

    def command(self, q, period):
        """The joints' motors for one period: (speeds rad/s, torque limits N m)."""
        friction = P.SERVO_BACKDRIVE_FRICTION
        closure = tendon.closure(q)
        opened = [qj if qj > 0.0 else 0.0 for qj in q]
        pulls = [-springs.spring_torque(qj, rate) for qj, rate in zip(q, springs.RATES)]
        limits = [p + friction for p in pulls]
        if closure <= 1e-6:
            self.payout = 0.0
            return (0.0,) * 4, limits
        k = P.SERVO_TURN_PER_CLOSURE
        drive = sum((p - friction) * qj for p, qj in zip(pulls, opened)) / (closure * k)
        self.payout = max(0.0, self.payout + drive / (self.inertia * k) * period)
        return [-self.payout * qj / closure for qj in opened], limits


class ServoLaw:
    """Equations 1-4 for a set of servo coordinates (plain floats, faster than numpy
    for the one servo the gripper has)."""

    def __init__(self, n_joints, form="standard", kp=P.SERVO_KP, ki=P.SERVO_KI,
                 kd=P.SERVO_KD, kff1=P.SERVO_KFF1, kff2=P.SERVO_KFF2,
                 velocity_guard=P.LITERAL_VELOCITY_GUARD, integral_limit=P.SERVO_INTEGRAL_LIMIT):
        if form not in FORMS:
            raise ValueError("servo law form must be one of %s, got %r" % (FORMS, form))
        self.form = form
        self.kp, self.ki, self.kd, self.kff1, self.kff2 = kp, ki, kd, kff1, kff2
        self.guard = velocity_guard
        self.integral_limit = integral_limit
        self.n = n_joints
        self.reset()

    def reset(self):
        self.integral = [0.0] * self.n
        self._last_velocity = [0.0] * self.n

    def torques(self, q_ref, qd_ref, qdd_ref, q, qd, kappa, dt):
        """The PWM commands (N m of stall torque) for one control period.

        Args:
          q_ref, qd_ref, qdd_ref: reference position, velocity, acceleration per coordinate.
          q, qd: measured position and velocity per coordinate.
          kappa: torque limit (N m, >= 0), the saturation of eq. 1.
          dt: control period, s.
        """
        out = [0.0] * self.n
        kp, ki, kd, kff1, kff2 = self.kp, self.ki, self.kd, self.kff1, self.kff2
        integral = self.integral
        if self.form == "standard":
            # The integral term never supplies more than integral_limit (nor kappa).
            i_limit = min(kappa, self.integral_limit) / ki if ki > 0.0 else 0.0
            for j in range(self.n):
                e = q_ref[j] - q[j]
                vr = qd_ref[j]
                i = integral[j]
                u = kff1 * vr + kff2 * qdd_ref[j] + kp * e + ki * i + kd * (vr - qd[j])
                # Anti-windup: integrate only while it does not push further into saturation.
                if -kappa <= u <= kappa or (u > 0) != (e > 0):
                    i += e * dt
                integral[j] = i_limit if i > i_limit else -i_limit if i < -i_limit else i
                out[j] = kappa if u > kappa else -kappa if u < -kappa else u  # eq. 1
            return out
        for j in range(self.n):
            e = q_ref[j] - q[j]
            v = qd[j]
            acc = (v - self._last_velocity[j]) / dt if dt > 0 else 0.0
            self._last_velocity[j] = v
            guarded = v if abs(v) >= self.guard else (self.guard if v >= 0.0 else -self.guard)
            u = (kff1 * v + kff2 * acc  # eq. 2, measured derivatives
                 + kp * e + ki * e * v + kd * e / guarded)  # eq. 3
            out[j] = kappa if u > kappa else -kappa if u < -kappa else u  # eq. 1
        return out
