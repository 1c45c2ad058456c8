"""The Backend interface: everything the core, the node and the tools may ask of an engine.

Only ``bullet.py`` imports pybullet and only ``dart.py`` imports dartpy. Joint
vectors are always the four finger joints in :data:`sake_sim.model.names.FINGER_JOINTS`
order (base 1, tip 1, base 2, tip 2), SI units.

The mount (what carries the palm: sake_sim.mounts) is whatever movable joints
the loaded model has besides the fingers (``mount_joints``, in the URDF's
order); a backend only reads them and drives their velocity motors, the mount
in the core owns their trajectories and servo. An arm's joints (model.mounts.ARMS)
are moved as prescribed, exactly at their commanded velocities
(backends.prescribed), the gripper a body of its own held on the flange.

Commands (motors, torques, the mount's motors) are held until changed: ``step(n)``
advances n physics steps on them, so a controller running at a lower rate than
the physics pays the engine's per-call costs once per control period.
"""
import abc
import math

from sake_sim.gripper import params as P
from sake_sim.model import build_urdf, geometry, sensors
from sake_sim.model.names import ALL_SENSORS, SENSORS
from sake_sim import mounts
from sake_sim.model.mounts import DEFAULT_MOUNT, check_mount


_HUGE = 1e9  # rad: any real joint sum is far below this


def wrench_about(origin, applied):
    """The sum of forces applied at points and their moment about ``origin``:
    ((fx, fy, fz) N, (tx, ty, tz) N m) from (point, force) pairs, all world frame (the
    engines' flange_load). Plain floats: numpy's cross costs ~10 us on 3-vectors."""
    ox, oy, oz = origin
    fx = fy = fz = tx = ty = tz = 0.0
    for (px, py, pz), (ax, ay, az) in applied:
        rx, ry, rz = px - ox, py - oy, pz - oz
        fx, fy, fz = fx + ax, fy + ay, fz + az
        tx, ty, tz = tx + ry * az - rz * ay, ty + rz * ax - rx * az, tz + rx * ay - ry * ax
    return (fx, fy, fz), (tx, ty, tz)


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
    """One physics engine holding one gripper on its mount and a scene."""

    #: Engine name as given on the command line.
    name = None
    #: Whether load adds the floor and table before the gripper. Both engines' solvers
    #: take bodies' contacts in the order the bodies were added, so the order moves the
    #: last digits of a grasp (swapped, DART's held grip read 37.8 N instead of 37.0 and
    #: Bullet's mesh fingers tilted a tennis ball 0.17 degrees instead of 0.20); each
    #: engine keeps the order its figures are measured in.
    surfaces_first = True

    def __init__(self, timestep=P.PHYSICS_TIMESTEP, model=geometry.DEFAULT_MODEL,
                 mount=DEFAULT_MOUNT):
        if not (timestep > 0 and math.isfinite(timestep)):
            raise ValueError("timestep must be positive, got %r" % (timestep,))
        self.timestep = timestep
        #: The gripper model (geometry.MODELS): its shape, collision and sensor faces.
        self.model = geometry.check_model(model)
        #: What carries the gripper (sake_sim.model.mounts.MOUNTS).
        self.mount = check_mount(mount)
        self.urdf_path = build_urdf.sim_urdf(model, mount)
        #: The mount's joints, as the model declares them (its movable joints that are
        #: not finger joints, in the URDF's order): the order of every mount vector.
        self.mount_joints = build_urdf.mount_joints(self.urdf_path)
        #: The mount joints' positions after reset (place_mount).
        self.mount_home = (0.0,) * len(self.mount_joints)
        #: The model's root link and where it stands in the world (x, y, z, m; upright),
        #: set by place_mount: the world -> root transform a ROS client's tf needs.
        self.root_link = build_urdf.root_link(self.urdf_path)
        self.root_position = None
        #: Wall seconds spent inside the engine's own step calls (pybullet.stepSimulation,
        #: dartpy's World.step) since the backend was made: with the sim time, the most
        #: any stack on this engine could reach here (bench_engines' "ceiling").
        self.engine_seconds = 0.0
        self.scene = None
        self._objects = {}  # object name -> the engine's handle
        self._steps = 0  # physics steps since reset: the clock

    # --- life cycle ---------------------------------------------------------
    def place_mount(self, scene):
        """Where the model's root stands in the world for ``scene`` (x, y, z), m; sets
        mount_home (the engines call it in load)."""
        root, self.mount_home = mounts.placement(self.mount, scene, self.urdf_path)
        self.root_position = tuple(root)
        return root

    def load(self, scene):
        """Builds the world in the same named steps on every engine, then resets it: a
        new world, the surfaces (the floor, the scene's table) and the gripper on its
        mount at the scene's placement (in the engine's order: surfaces_first), the
        scene's objects, and what needs all of them (_finish_load)."""
        self.scene = scene
        self._objects = {}
        self._new_world()
        if self.surfaces_first:
            self._add_surfaces(scene.table)
        self._add_gripper(self.place_mount(scene))
        if not self.surfaces_first:
            self._add_surfaces(scene.table)
        for spec in scene.objects:
            self._objects[spec.name] = self._add_object(spec)
        self._finish_load()
        self.reset(0)

    @abc.abstractmethod
    def _new_world(self):
        """An empty world: the engine's time step, gravity and solver settings."""

    @abc.abstractmethod
    def _add_gripper(self, root):
        """The gripper's model (and an arm's links) with its root at ``root`` (x, y, z)."""

    @abc.abstractmethod
    def _add_surfaces(self, table):
        """The floor and, if the scene has one (scenes.objects.Table), the table: static."""

    @abc.abstractmethod
    def _add_object(self, spec):
        """One of the scene's objects (scenes.objects.ObjectSpec); returns its handle."""

    def _finish_load(self):
        """What needs the whole world built (collision filters over every body)."""

    def reset(self, seed=0):
        """Back to the scene's initial state, objects placed with ``seed``'s offsets,
        every command zero and the clock at zero."""
        self._home_bodies()
        for name, (xyz, quat) in zip(self._objects, self.scene.placements(seed)):
            self.set_object_pose(name, xyz, quat)
        self._steps = 0
        self._torques = [0.0] * 4
        self._clear_engine_state()
        self._command_motors((0.0,) * 4, (0.0,) * 4)
        self.set_mount_velocities((0.0,) * len(self.mount_joints), self._mount_limits)
        self._read_state()

    @abc.abstractmethod
    def _home_bodies(self):
        """The gripper's joints at zero and at rest, the mount at mount_home."""

    def _clear_engine_state(self):
        """What an engine keeps between steps that a reset must forget."""

    def restart(self):
        """Back to the scene's initial state (seed 0) with the clock running on: a
        recovery from a divergence must not send ROS time backwards."""
        steps = self._steps
        self.reset(0)
        self._steps = steps

    @abc.abstractmethod
    def step(self, n=1):
        """Advances ``n`` time steps holding every command; raises PhysicsError on
        divergence. Each engine ends it with _after_step."""

    def _after_step(self, n):
        """What every engine does after its ``n`` steps: counts them, reads the state
        once (_read_state) and checks it, the objects first (a thrown object is the
        cause when the fingers blow up too)."""
        self._steps += n
        self._read_state()
        if self._objects:
            self.check_objects()
        self.check_finite(self._q, self._qd)

    @abc.abstractmethod
    def _read_state(self):
        """Reads the fingers' and the mount's state once: _q, _qd, _mount_q, _mount_qd."""

    @abc.abstractmethod
    def close(self):
        """Releases the engine."""

    @property
    def time(self):
        """Simulated time since reset, s."""
        return self._steps * self.timestep

    # --- gripper ------------------------------------------------------------
    def joint_positions(self):
        """Finger joint angles, rad (4-tuple), as read after the last step."""
        return self._q

    def joint_velocities(self):
        """Finger joint velocities, rad/s (4-tuple)."""
        return self._qd

    @abc.abstractmethod
    def joint_efforts(self):
        """Torques applied at the finger joints by the actuator last step, N m."""

    def set_joint_motors(self, velocities, max_torques):
        """Each joint's motor drives it toward ``velocities`` (rad/s) with at most
        ``max_torques`` (N m, >= 0); 0 leaves the joint free. Solved by the engine's
        constraint solver, so it is stable on any inertia. Held until changed."""
        self._command_motors(velocities, max_torques)

    @abc.abstractmethod
    def _command_motors(self, velocities, max_torques):
        """The engine's velocity motors (see set_joint_motors)."""

    @abc.abstractmethod
    def set_joint_torques(self, torques):
        """Extra joint torques, N m, on top of the springs and the motors; held until changed."""

    @abc.abstractmethod
    def proximity_distances(self, sensors=ALL_SENSORS):
        """Distance from each sensor's face to the nearest object along its rays, m
        (``inf`` when nothing is within range); never the gripper itself. A 4-tuple in
        names.SENSORS order: only the sensors whose indices are in ``sensors`` are
        sampled, the others read NaN (not measured, as REP 117's invalid reading)."""

    @abc.abstractmethod
    def contacts(self):
        """Contacts between gripper links and objects (list of Contact)."""

    @abc.abstractmethod
    def floor_contacts(self):
        """Contacts between gripper links and the floor (list of Contact, object "floor")."""

    # --- mount --------------------------------------------------------------
    def mount_positions(self):
        """Mount joint positions, m or rad (a tuple in mount_joints order)."""
        return self._mount_q

    def mount_velocities(self):
        """Mount joint velocities, m/s or rad/s (mount_joints order)."""
        return self._mount_qd

    @abc.abstractmethod
    def set_mount_velocities(self, velocities, max_forces):
        """Each mount joint's motor drives it at ``velocities`` with at most ``max_forces``
        (N or N m); held until changed. ``reset`` holds every joint still at the model's
        effort limit. An engine may drive a prismatic mount as prescribed motion (DART);
        an arm's joints (model.mounts.ARMS) are prescribed on both, ``max_forces`` unused
        there (the arm's mount keeps its torques: mounts.iiwa)."""

    def flange_load(self):
        """The gripper's load on an arm's flange (model.mounts.ARMS) over the last step:
        (force (N), torque (N m) about the palm's origin), world frame; None on a
        mount that is not an arm. The arm's mount checks its joints' torques with it."""
        return None

    def link_pose(self, link):
        """World pose ((x, y, z), (qx, qy, qz, qw)) of a gripper link, or of a proximity
        sensor's frame (names.SENSORS; sensor_pose)."""
        if link in SENSORS:
            return self.sensor_pose(link)
        return self._link_pose(link)

    @abc.abstractmethod
    def _link_pose(self, link):
        """World pose of a link of the engine's model."""

    def sensor_pose(self, sensor):
        """World pose of a proximity sensor's frame: its finger link's pose composed with
        the frame's place on the link (the engines' models carry no sensor links)."""
        from scipy.spatial.transform import Rotation  # (tests and tools only: lazily)
        link, xyz, q = sensors.pose_in_link(self.model, sensor)
        p, lq = self._link_pose(link)
        r = Rotation.from_quat(lq)
        d = r.apply(xyz)
        return (tuple(float(a + b) for a, b in zip(p, d)),
                tuple(float(v) for v in (r * Rotation.from_quat(q)).as_quat()))

    # --- objects ------------------------------------------------------------
    @abc.abstractmethod
    def object_pose(self, name):
        """World pose ((x, y, z), (qx, qy, qz, qw)) of an object."""

    @abc.abstractmethod
    def set_object_pose(self, name, position, orientation=(0.0, 0.0, 0.0, 1.0)):
        """Teleports an object (at rest)."""

    def _object_motion(self, name):
        """(world position, linear velocity, angular velocity) of an object for the check
        of every step; an engine may give the velocities in a cheaper frame (only their
        norms are checked)."""
        return (self.object_pose(name)[0],) + tuple(self.object_velocity(name))

    def asleep(self, name):
        """Whether the engine has put an object at rest to sleep (it wakes when touched):
        a sleeping object does not move, so the checks after a step skip it. DART has no
        sleep: False."""
        return False

    @abc.abstractmethod
    def object_velocity(self, name):
        """World linear (m/s) and angular (rad/s) velocity of an object, two 3-tuples."""

    # --- helpers shared by the engines ------------------------------------
    def check_finite(self, positions, velocities):
        """Raises PhysicsError on NaN, infinities, exploding joint speeds or a joint far
        past its stop (every step): the state is not one the real gripper can be in."""
        total = sum(positions) + sum(velocities)
        limit = P.DIVERGENCE_VELOCITY
        past = P.JOINT_STOP_VIOLATION
        # NaN fails every comparison (max() may step over one: the sum does not), and
        # an infinity makes the sum one.
        if not (-_HUGE < total < _HUGE and max(velocities) <= limit
                and min(velocities) >= -limit and max(positions) < P.JOINT_UPPER + past
                and min(positions) > P.JOINT_LOWER - past):
            raise PhysicsError("%s diverged at t=%.3f s: q=%s qd=%s"
                               % (self.name, self.time, positions, velocities))


    def check_objects(self):
        """Raises PhysicsError when an object's pose or speed is not finite, it left the
        world (OBJECT_WORLD_BOUND) or it moves faster than OBJECT_DIVERGENCE_SPEED (every
        step, as the joints): a thrown or vanished object is a divergence, not silence."""
        bound, v_max, w_max = P.OBJECT_WORLD_BOUND, P.OBJECT_DIVERGENCE_SPEED, \
            P.OBJECT_DIVERGENCE_SPIN
        for spec in self.scene.objects:
            if self.asleep(spec.name):
                continue
            (x, y, z), v, w = self._object_motion(spec.name)
            total = x + y + z + sum(v) + sum(w)
            if not (-_HUGE < total < _HUGE and abs(x) < bound and abs(y) < bound
                    and -bound < z < bound and v[0] * v[0] + v[1] * v[1] + v[2] * v[2] < v_max * v_max
                    and w[0] * w[0] + w[1] * w[1] + w[2] * w[2] < w_max * w_max):
                raise PhysicsError("%s diverged at t=%.3f s: object %r at %s moving %s m/s, %s rad/s"
                                   % (self.name, self.time, spec.name, (x, y, z), v, w))
