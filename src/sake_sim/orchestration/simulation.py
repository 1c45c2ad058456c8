"""A running simulation of one or more grippers, with a thread-safe command API.

Engine-free and ROS-free: the ROS node and ``python -m sake_sim.run`` both
drive it. Each gripper gets its own backend (its own world) over the same
scene, so several names give several independent grippers, as on the real
driver.
"""
import threading

from sake_sim import backends
from sake_sim.backends.base import PhysicsError
from sake_sim.gripper import command as C
from sake_sim.gripper import params as P
from sake_sim.orchestration.controller import GripperController
from sake_sim.gripper.driver import Driver, DriverRules, NoeticRules, Outcome, Report
from sake_sim.model.geometry import DEFAULT_MODEL
from sake_sim.model.mounts import DEFAULT_MOUNT
from sake_sim.scenes import validate


class Ticket:
    """A goal handed to a gripper; ``done`` is set when its Report is in ``report``."""

    def __init__(self, goal):
        self.goal = goal
        self.report = None
        self.done = threading.Event()

    def finish(self, report):
        self.report = report
        self.done.set()


class SimGripper:
    """One simulated gripper: backend + controller, guarded by a lock."""

    def __init__(self, name, servo_ids, backend, interface="driver", servo_form="standard",
                 calibration_duration=None):
        self.name = name
        self.servo_ids = list(servo_ids)
        self.backend = backend
        rules = NoeticRules() if interface == "noetic" else DriverRules()
        if calibration_duration is None:
            calibration_duration = P.CALIBRATION_DURATION
        driver = Driver(rules, calibration_duration, C.Stroke.default(backend.name, backend.model))
        self._servo_form = servo_form
        self.controller = GripperController(backend, driver, servo_form=servo_form)
        self.lock = threading.RLock()
        self._ticket = None
        self._calibration = None
        #: Divergences recovered from, oldest first: (sim time, cause), for diagnostics.
        self.faults = []
        #: Why the world was last put back to the scene's initial state (a divergence's
        #: recovery or reset_world), or None: what ends the arm's goal that was running.
        self.reset_reason = None

    @property
    def driver(self):
        return self.controller.driver

    def start(self, goal):
        """Starts a goal (from any thread); returns its Ticket."""
        ticket = Ticket(goal)
        with self.lock:
            c = self.controller
            preempted = c.command(goal)
            self._finish(preempted)
            self._ticket = ticket
        return ticket

    def cancel(self):
        """Cancels the running goal: the fingers hold where they are."""
        with self.lock:
            self._finish(self.controller.driver.cancel(self.controller.tendon))

    def calibrate(self):
        """Starts calibration; returns an Event set when it (and the opening after it) ends.

        A call while a calibration runs joins it: it gets the running calibration's
        Event, so every caller returns when that one has finished (restarting it would
        orphan the first caller's Event: its service call never returned).
        """
        with self.lock:
            c = self.controller
            if self._calibration is not None and c.driver.calibrating:
                return self._calibration
            if self._calibration is not None:
                # A goal ended that calibration since the last period (its Event is set
                # at the end of the next one): its callers return now, not never.
                self._calibration.set()
            self._finish(c.driver.calibrate(self.backend.time, c.tendon))
            self._calibration = threading.Event()
            return self._calibration

    def _finish(self, report):
        if report is not None and self._ticket is not None:
            self._ticket.finish(report)
            self._ticket = None

    def step(self):
        with self.lock:
            c = self.controller
            try:
                c.step()
            except PhysicsError as e:
                self._recover(e)
                return
            while c.reports:
                self._finish(c.reports.pop(0))
            if self._calibration is not None and not c.driver.calibrating:
                self._calibration.set()
                self._calibration = None

    def reset_world(self):
        """Puts the world back to the scene's initial state, as Gazebo's reset_world does
        (objects where the scene put them, the mount home, the fingers open), the clock
        running on (ROS time never goes back). The servo comes back released (the springs
        hold the fingers open), as after a power cycle; a goal in flight ends ABORTED
        saying so, and a calibration's callers return."""
        with self.lock:
            self._restart("the world was reset to the scene's initial state (reset_world)")

    def _recover(self, error):
        """After a divergence: as reset_world, with the cause in the aborted goal's text and
        in ``faults`` for the node's diagnostics."""
        text = "simulation diverged (%s); the world was reset to the scene's initial state" % (
            error,)
        self._restart(text)
        self.faults.append((self.backend.time, text))
        del self.faults[:-10]  # the latest few are enough for diagnostics

    def _restart(self, text):
        old = self.controller.driver
        self.backend.restart()
        # The driver keeps its calibration: the real one calibrates only when asked.
        self.controller = GripperController(
            self.backend, Driver(old.rules, old.calibration_duration, old.stroke),
            servo_form=self._servo_form)
        self.reset_reason = text
        if self._ticket is not None:
            self._ticket.finish(Report(Outcome.ABORTED, self.controller.tendon, 0.0, False, False,
                                       text))
            self._ticket = None
        if self._calibration is not None:
            self._calibration.set()
            self._calibration = None

    def abort_all(self):
        """Ends every waiting goal (at shutdown) so no client is left hanging."""
        with self.lock:
            if self._ticket is not None:
                self._ticket.finish(Report(Outcome.ABORTED, self.controller.tendon, 0.0,
                                           False, False, "simulator shutting down"))
                self._ticket = None
            if self._calibration is not None:
                self._calibration.set()

    # measured quantities, SI
    def sim_time(self):
        with self.lock:
            return self.backend.time

    def closure(self):
        return C.tendon_closure(self.backend.joint_positions())

    @property
    def stroke(self):
        """The servo's calibrated stroke (command.Stroke): what its percent is measured on."""
        return self.controller.driver.stroke


class Simulation:
    """Grippers stepping together in lock-step simulated time, one control period a step."""

    def __init__(self, grippers, engine="bullet", scene=None, interface="driver", gui=False,
                 servo_form="standard", timestep=None, calibration_duration=None,
                 model=DEFAULT_MODEL, mount=DEFAULT_MOUNT):
        self.grippers = {}
        if scene is not None:
            validate.check_scene(scene)  # a bad object file fails here, naming file and field
        for i, (name, ids) in enumerate(grippers.items()):
            b = backends.create(engine, gui=(gui and i == 0), timestep=timestep, model=model,
                                mount=mount)
            b.load(scene)
            self.grippers[name] = SimGripper(name, ids, b, interface, servo_form,
                                             calibration_duration)
        #: Simulated seconds per step(): one control period (a whole number of physics steps).
        self.period = next(iter(self.grippers.values())).controller.period

    @property
    def time(self):
        return next(iter(self.grippers.values())).backend.time

    def step(self):
        for g in self.grippers.values():
            g.step()

    def run(self, seconds):
        for _ in range(int(round(seconds / self.period))):
            self.step()

    def close(self):
        for g in self.grippers.values():
            g.abort_all()
            g.backend.close()
