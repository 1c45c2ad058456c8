"""The Mount interface: what the controller and the tools ask of whatever carries the palm."""
import abc


class Mount(abc.ABC):
    """Moves the palm with the joints of one Backend's mount. Palm positions are offsets
    from the mount's start (joints at zero: the palm over the scene, Scene.mount_height)
    in the world frame, m."""

    #: The mount's name (sake_sim.model.mounts.MOUNTS).
    name = None

    def __init__(self, backend):
        self.backend = backend
        #: The mount's joints, in the order the backend reads and drives them.
        self.joints = tuple(backend.mount_joints)
        #: A palm move is running.
        self.moving = False
        #: Palm offset (x, y, z) where the last move stopped because it was blocked, m;
        #: None if it was not.
        self.stalled = None

    @abc.abstractmethod
    def palm_offset(self):
        """Measured palm offset (x, y, z) from the mount's start, m."""

    @abc.abstractmethod
    def move_palm(self, target, t, floor):
        """Starts a minimum-jerk move of the palm to ``target`` (x, y, z offsets, m) at
        time ``t``, clipped to the mount's travel and z to ``floor``; returns the
        clipped target."""

    @abc.abstractmethod
    def servo_to(self, target, velocity=(0.0, 0.0, 0.0)):
        """A streamed set point (no trajectory): the servo tracks ``target`` with
        ``velocity`` as feed-forward (m, m/s, world); ends a running move."""

    @abc.abstractmethod
    def step(self, t, period, pressing):
        """One control period from time ``t``: follows the running move (stopping it
        where it is blocked; ``pressing()`` says whether the gripper presses into
        something) and commands the mount's motors for the next ``period`` s."""
