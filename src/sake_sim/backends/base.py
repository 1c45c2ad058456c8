"""The Backend interface: everything the core, the node and the tools may ask of an engine.

Only ``bullet.py`` imports pybullet and only ``dart.py`` imports dartpy. Joint
vectors are always the four finger joints in :data:`sake_sim.model.names.FINGER_JOINTS`
order (base 1, tip 1, base 2, tip 2), SI units.
"""
import abc
import math

from sake_sim.gripper import params as P
from sake_sim.model import build_urdf


_HUGE = 1e9  # rad: any real joint sum is far below this


class PhysicsError(RuntimeError):
    """The engine diverged (NaN or exploding velocities); the state is garbage."""


class Contact:
    """One contact between a finger (or palm) link and an object."""

    __slots__ = ("link", "object", "point", "normal", "penetration", "normal_force")

    def __init__(self, link, obj, point, normal, penetration, normal_force):
        self.link = link  # gripper link name
        self.object = obj  # object name
        self.point = point  # world (x, y, z), m
        self.normal = normal  # unit vector, world
        self.penetration = penetration  # m, >= 0 when overlapping
        self.normal_force = normal_force  # N, or None where the engine cannot tell

    def __repr__(self):
        return "Contact(%s-%s, pen=%.4f, f=%s)" % (self.link, self.object, self.penetration,
                                                   self.normal_force)


class Backend(abc.ABC):
    """One physics engine holding one gripper on its lift and a scene."""

    #: Engine name as given on the command line.
    name = None

    def __init__(self, timestep=P.PHYSICS_TIMESTEP):
        if not (timestep > 0 and math.isfinite(timestep)):
            raise ValueError("timestep must be positive, got %r" % (timestep,))
        self.timestep = timestep
        self.urdf_path = build_urdf.ON_LIFT_URDF

    # --- life cycle ---------------------------------------------------------
    @abc.abstractmethod
    def load(self, scene):
        """Builds the world: floor, the gripper over ``scene``, the scene's objects."""

    @abc.abstractmethod
    def reset(self, seed=0):
        """Back to the scene's initial state, objects placed with ``seed``'s offsets."""

    @abc.abstractmethod
    def step(self):
        """Advances one time step; raises PhysicsError on divergence."""

    @abc.abstractmethod
    def close(self):
        """Releases the engine."""

    @property
    @abc.abstractmethod
    def time(self):
        """Simulated time since reset, s."""

    # --- gripper ------------------------------------------------------------
    @abc.abstractmethod
    def joint_positions(self):
        """Finger joint angles, rad (4-tuple)."""

    @abc.abstractmethod
    def joint_velocities(self):
        """Finger joint velocities, rad/s (4-tuple)."""

    @abc.abstractmethod
    def joint_efforts(self):
        """Torques applied at the finger joints by the actuator last step, N m."""

    @abc.abstractmethod
    def set_joint_torques(self, torques):
        """Actuator torques for the next step, N m; the springs and damping act on top."""

    @abc.abstractmethod
    def set_position_targets(self, positions, max_torques):
        """The engine's own position servo for each joint (the comparison's baseline).

        Springs while it runs: DART keeps its native springs; pybullet cannot add a
        torque to a joint under its position motor, so Bullet's springs are off in
        this mode. They are at most ~0.05 N m against a servo limit of >= 0.3 N m.
        """

    @abc.abstractmethod
    def proximity_distances(self):
        """Distance from each sensor's face to the nearest object along its ray, m
        (``inf`` when nothing is within range); never the gripper itself."""

    @abc.abstractmethod
    def contacts(self):
        """Contacts between gripper links and objects (list of Contact)."""

    @abc.abstractmethod
    def set_lift(self, height):
        """Target of the lift axis, m above its start (the engine's servo moves it)."""

    @abc.abstractmethod
    def lift_position(self):
        """Lift axis position, m."""

    @abc.abstractmethod
    def link_pose(self, link):
        """World pose ((x, y, z), (qx, qy, qz, qw)) of a gripper link."""

    # --- objects ------------------------------------------------------------
    @abc.abstractmethod
    def object_pose(self, name):
        """World pose ((x, y, z), (qx, qy, qz, qw)) of an object."""

    @abc.abstractmethod
    def set_object_pose(self, name, position, orientation=(0.0, 0.0, 0.0, 1.0)):
        """Teleports an object (at rest)."""

    # --- helpers shared by the engines ------------------------------------
    def check_finite(self, positions, velocities):
        """Raises PhysicsError on NaN, infinities or exploding joint speeds (every step)."""
        total = sum(positions)
        fastest = max(velocities, key=abs)
        # NaN fails every comparison, and an infinity makes the sum one.
        if not (-_HUGE < total < _HUGE and -P.DIVERGENCE_VELOCITY <= fastest
                <= P.DIVERGENCE_VELOCITY):
            raise PhysicsError("%s diverged at t=%.3f s: q=%s qd=%s"
                               % (self.name, self.time, positions, velocities))


def spring_torque(q, qd, rate):
    """Torsion spring with preload toward the open stop plus viscous damping, N m."""
    return -rate * (q - P.SPRING_REST_ANGLE) - P.SPRING_PRELOAD - P.JOINT_DAMPING * qd
