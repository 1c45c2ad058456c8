"""The per-step loop that makes one command close four joints, identical for every engine.

    driver setpoint -> min-jerk reference newPos(t) -> Algorithm 1 per finger
    (base/tip targets) -> servo law per joint (eq. 1-4, saturated at the
    effort's torque) -> Backend.set_joint_torques -> Backend.step

The paper's servo drives one tendon; the simulation has no tendon, so the one
servo's law is applied at each joint, on the targets Algorithm 1 hands it.
The ``coupled`` actuation is the comparison's baseline: no sensors, both
joints of a finger follow half the closure through the engine's own servo.
"""
import math

from sake_sim.gripper import command as C
from sake_sim.gripper import params as P
from sake_sim.gripper.algorithm1 import FingerUnderactuation
from sake_sim.gripper.driver import Driver, Mode
from sake_sim.gripper.servo import ServoLaw
from sake_sim.gripper.trajectory import MinimumJerk

ACTUATIONS = ("algorithm1", "coupled")

#: Which joint of a finger follows the reference in each Algorithm 1 phase, and
#: with what share of its derivatives (for the feed-forward of eq. 2).
_FOLLOWS = {"close_base": (1.0, 0.0), "open_base": (1.0, 0.0), "close_tip": (0.0, 1.0),
            "open_tip": (0.0, 1.0), "press": (0.5, 0.5), "idle": (0.0, 0.0)}


class GripperController:
    """Runs one gripper on one backend. Call :meth:`step` once per physics step."""

    def __init__(self, backend, driver=None, servo_form="standard", actuation="algorithm1"):
        if actuation not in ACTUATIONS:
            raise ValueError("actuation must be one of %s, got %r" % (ACTUATIONS, actuation))
        self.backend = backend
        self.driver = driver or Driver()
        self.actuation = actuation
        self.servo = ServoLaw(4, servo_form)
        self.fingers = (FingerUnderactuation(), FingerUnderactuation())
        self.reference = MinimumJerk()
        # The mount moves on a minimum-jerk path too: an arm does not jump to full
        # speed, and a step change of the lift's speed shook the object loose.
        self.lift_reference = MinimumJerk()
        self._lifting = False
        self.targets = (0.0,) * 4
        self.torques = (0.0,) * 4
        self.sensor_distances = (math.inf,) * 4
        self.reports = []  # finished goals' reports, newest last, for the caller to pop
        self._sensing_every = max(1, int(round(P.PROXIMITY_PERIOD / backend.timestep)))
        self._until_sensing = 0
        self._version = self.driver.setpoint.version
        self._active = False

    @property
    def tendon(self):
        """The closure the servo reads, rad."""
        return C.tendon_closure(self.backend.joint_positions())

    def sensors_firing(self):
        r = P.PROXIMITY_RANGE
        return tuple(d <= r for d in self.sensor_distances)

    def step(self):
        b = self.backend
        t = b.time
        q = b.joint_positions()
        qd = b.joint_velocities()
        tendon = C.tendon_closure(q)
        ref = self.reference
        new_pos, vel, acc = ref.sample(t)
        report = self.driver.update(t, tendon, self.mean_torque(), new_pos, ref.finished(t))
        if report is not None:
            self.reports.append(report)
        sp = self.driver.setpoint
        if sp.version != self._version:
            self._version = sp.version
            self._on_new_setpoint(sp, t, q, tendon)
            new_pos, vel, acc = ref.sample(t)
        self._until_sensing -= 1
        if self._until_sensing <= 0:  # the sensors sample at their own rate
            self._until_sensing = self._sensing_every
            self.sensor_distances = b.proximity_distances()
        if self._lifting:
            b.set_lift(self.lift_reference.sample(t)[0])
            self._lifting = not self.lift_reference.finished(t - b.timestep)
        if sp.mode == Mode.RELEASED:
            self.torques = (0.0,) * 4
            b.set_joint_torques(self.torques)
        else:
            if self.actuation == "coupled":
                half = 0.5 * new_pos
                self.targets = (half,) * 4
                self.torques = (sp.torque,) * 4
                b.set_position_targets(self.targets, self.torques)
            else:
                self._algorithm1(sp, new_pos, vel, acc, q, qd)
        b.step()

    def _algorithm1(self, sp, new_pos, vel, acc, q, qd):
        fires = self.sensors_firing()
        targets, vrefs, arefs = [], [], []
        for k, finger in enumerate(self.fingers):
            base, tip = finger.step(new_pos, q[2 * k], q[2 * k + 1], fires[2 * k],
                                    fires[2 * k + 1])
            wb, wt = _FOLLOWS[finger.phase]
            targets += (base, tip)
            vrefs += (wb * vel, wt * vel)
            arefs += (wb * acc, wt * acc)
        self.targets = tuple(targets)
        self.torques = tuple(self.servo.torques(targets, vrefs, arefs, q, qd, sp.torque,
                                                self.backend.timestep))
        self.backend.set_joint_torques(self.torques)

    def _on_new_setpoint(self, sp, t, q, tendon):
        if sp.mode == Mode.RELEASED:
            self._active = False
            return
        if not self._active:  # leaving release: start from where the springs left the fingers
            self._active = True
            for k, finger in enumerate(self.fingers):
                finger.reset(q[2 * k], q[2 * k + 1])
            self.servo.reset()
        # The real servo's position is the tendon's: a new move starts from where the
        # fingers are, not from where a blocked reference had run ahead to.
        self.reference.hold(tendon, t)
        self.reference.retarget(sp.closure, t)

    def lift_to(self, height):
        """Moves the mount to ``height`` (m) on a minimum-jerk path at the lift's speed."""
        t = self.backend.time
        if not self._lifting:
            self.lift_reference.hold(self.backend.lift_position(), t)
        self.lift_reference.retarget(min(max(height, P.LIFT_LOWER), P.LIFT_UPPER), t,
                                     max_speed=P.LIFT_SPEED)
        self._lifting = True

    def mean_torque(self):
        return sum(abs(x) for x in self.torques) / 4.0

    def run(self, seconds):
        """Steps for ``seconds`` of simulated time."""
        for _ in range(int(round(seconds / self.backend.timestep))):
            self.step()
