"""The servo law of the paper, equations 1-4, per joint in SI units.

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

kappa, the PWM limit of eq. 1, is the joint torque limit set by the effort.
tau, the paper's PWM command, is expressed as the stall torque it gives at the
joint (N m), so the gains are in SI units.

The motor (:func:`motor_command`): the PWM drives a DC motor whose torque is
tau - b qd (back-EMF, b = ``JOINT_MOTOR_DAMPING``). Against a finger link's
inertia b is enormous (dt b / I ~ 60 at 1 ms), so within a step the motor is at
its speed tau / b unless the load stalls it, where it gives its stall torque
tau: a velocity source with torque limit |tau|, which both engines solve
implicitly in their constraint solvers. The limit never falls below the gears'
back-drive friction (a servo's finger does not swing free at zero PWM).
Because |tau| grows with the position error, a finger pushed back pushes harder
(the law's stiffness), up to kappa. The implicit motor is what lets the law run
at the control period (``CONTROL_PERIOD``) rather than every physics step.
What it leaves out: a real motor at its torque limit still loses b qd of torque
while it creeps, which damps slow motion; here the limit is flat, so an object
held between two saturated fingers can rock (the comparison's jitter figure).
"""
from sake_sim.gripper import params as P

FORMS = ("standard", "literal")


def motor_command(tau, damping=P.JOINT_MOTOR_DAMPING, friction=P.SERVO_BACKDRIVE_FRICTION):
    """The motor a PWM command ``tau`` (N m of stall torque) makes: (speed rad/s, torque limit N m)."""
    limit = tau if tau >= 0.0 else -tau
    return tau / damping, limit if limit > friction else friction


class ServoLaw:
    """Equations 1-4 for a set of joints (plain floats: 4 joints are faster than numpy)."""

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
          q_ref, qd_ref, qdd_ref: reference position, velocity, acceleration per joint.
          q, qd: measured position and velocity per joint.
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
