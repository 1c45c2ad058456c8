"""DART backend (dartpy). The only module that imports dartpy.

DART knowledge kept here: the URDF loader's default free root joint is
replaced by a fixed one; joint limits are only enforced when asked; springs
and damping are native (the spring preload toward the open stop is folded
into the rest position: -k (q - r) - p = -k (q - (r - p / k))); the default
FCL collision detector gives poor contacts and no ray casts, so Bullet's
collision detector is the default here for the box model and ODE's for the
meshes (DEFAULT_DETECTOR), and the proximity rays use Bullet's
``CollisionGroup.raycast`` against a group holding the objects and floor
only; ``Contact.force`` holds the solved contact force (the normal force of a
contact is its component along the normal). The
finger joints' velocity motors are DART's SERVO actuator; ``World.step(False)``
keeps commands and external forces between steps. DART's joint constraint
skips the servo while a joint sits on (or a hair past) a limit, so a motor
driving a joint off its stop would never move it: that stop is moved out by
_STOP_EASE while the joint's motor drives it off (faster than a creep), until it
is well inside (moved, not lifted: a lifted stop let pushes carry tips 0.5 rad
through it, 20 times in a 600-goal fuzz). The velocity limits are lifted for the same
reason (see load). Under ODE's detector with the mesh model, box objects collide as
12-triangle meshes (ODE's box-trimesh contacts were many and deep) and the rays see
a plain box in their place (Bullet's ray cast, DART's only one, misses a MeshShape:
the rays meet a URDF object's mesh triangles in Python instead, sensors.first_hits);
the two fingers meet each other through boxes of the box model's size (ODE's trimesh
pairs sank).
"""
import math
import operator
import os
import time
from xml.sax.saxutils import quoteattr

import dartpy as dart
import numpy as np

from sake_sim.backends.base import Backend, Contact, wrench_about
from sake_sim.gripper import params as P
from sake_sim.model import build_urdf, geometry, names, sensors
from sake_sim.model.geometry import DEFAULT_MODEL
from sake_sim.model.names import ALL_SENSORS
from sake_sim.model.sensors import RAY_LENGTH, distance_from_fraction, first_hits
from sake_sim.model.mounts import ARMS, DEFAULT_MOUNT
from sake_sim.backends.prescribed import PrescribedArm
from sake_sim.scenes import extent

COLLISION_DETECTORS = ("bullet", "dart", "fcl", "ode")
#: The collision detector per gripper shape. CHOSEN by measurement (urdf/README.md):
#: boxes: Bullet's (penetration < 0.9 mm, the fastest). Meshes: ODE's. DART hands
#: every MeshShape, convex piece or not, to Bullet's detector as a concave triangle
#: soup (btGImpactMeshShape): a soup-can trial ran at 0.36x real time (~3 ms a
#: step with the gripper's 40 pieces); rebuilt as MultiSphereConvexHullShapes
#: the pieces were as slow and sank 6-13 mm into the can. ODE's trimesh
#: colliders take the same pieces at ~85 us a step (urdf/README.md).
DEFAULT_DETECTOR = {"boxes": "bullet", "mesh": "ode"}
#: The link pairs of the two different fingers (see load: meshes).
_CROSS_FINGER_PAIRS = tuple((names.link_of(names.FINGERS[0], a), names.link_of(names.FINGERS[1], b))
                            for a in names.SEGMENTS for b in names.SEGMENTS)
#: The static skeletons the gripper's floor contacts are with.
_SURFACES = ("floor", "table")
#: A joint closer than this to a stop counts as sitting on it, rad (solver slop).
_ON_STOP = 1e-6
#: A motor commanded off a stop faster than this lifts that stop until the joint
#: is back inside, rad/s. CHOSEN: above the controller's creep commands, so a
#: joint held on its stop by its spring does not flap between the two states.
_LEAVING_SPEED = 0.05
#: ... inside by this much, rad: DART still skipped the servo a hair inside a stop
#: (a tip driven off it at 0.5 rad/s one step at a time never left). CHOSEN.
_INSIDE = 0.01
#: How far a stop moves out while a motor drives its joint off it, rad: enough that the
#: joint on the real stop is well inside the moved one (_INSIDE), so DART runs its servo;
#: the most a push can then carry the joint through the real stop. CHOSEN: 3 _INSIDE.
#: A joint pushed more than half of it through gets the real stop back (DART's limit
#: then pushes it inside): on the moved stop DART would skip its servo again (a fuzzed
#: tip sat there, its motor ignored, until DART's state blew up).
_STOP_EASE = 0.03


def _box_mesh(size):
    """A box of ``size`` (m) as a MeshShape of its 12 triangles. dartpy builds a
    MeshShape only from a loaded mesh, so the box goes through an STL (trimesh) and
    DART's URDF loader; the mesh is in memory once parsed."""
    import tempfile

    import trimesh
    with tempfile.TemporaryDirectory(prefix="sake_box_") as d:
        path = os.path.join(d, "box.stl")
        trimesh.creation.box(extents=size).export(path)
        urdf = ('<robot name="box"><link name="box"><collision><geometry>'
                '<mesh filename=%s/></geometry></collision></link></robot>' % quoteattr(path))
        sk = dart.utils.DartLoader().parseSkeletonString(urdf, dart.common.Uri.createFromPath(path))
        if sk is None:
            raise RuntimeError("DART could not load a box mesh of size %s" % (size,))
        return sk.getBodyNode(0).getShapeNode(0).getShape()


def _collision_shape_nodes(bn):
    return [bn.getShapeNode(i) for i in range(bn.getNumShapeNodes())
            if bn.getShapeNode(i).hasCollisionAspect()]


def _detector(name):
    if name == "bullet":
        return dart.collision.BulletCollisionDetector()
    if name == "dart":
        return dart.collision.DARTCollisionDetector()
    if name == "fcl":
        return dart.collision.FCLCollisionDetector()
    if name == "ode":
        return dart.collision.OdeCollisionDetector()
    raise ValueError("unknown DART collision detector %r; choose one of: %s"
                     % (name, ", ".join(COLLISION_DETECTORS)))


def parse_urdf(path, free=False):
    """The gripper's Skeleton from one of its URDFs, root welded to the world (or on
    a free joint: ``free``).

    Meshes named relative to the URDF resolve from its place; package://sake_sim/...
    (robot_description) through DART's package resource retriever, given this
    checkout (or install space) as the package's directory."""
    loader = dart.utils.DartLoader()
    opts = dart.utils.DartLoaderOptions()
    opts.mDefaultRootJointType = (dart.utils.DartLoaderRootJointType.FLOATING if free
                                  else dart.utils.DartLoaderRootJointType.FIXED)
    loader.setOptions(opts)
    loader.addPackageDirectory(build_urdf.PACKAGE, os.path.dirname(build_urdf.URDF_DIR))
    g = loader.parseSkeleton(path)
    if g is None:
        raise RuntimeError("DART could not load %s" % path)
    return g


def _iso(position, orientation=(0.0, 0.0, 0.0, 1.0)):
    T = dart.math.Isometry3()
    T.set_rotation(_rot(*orientation))
    T.set_translation(np.asarray(position, dtype=float))
    return T


def _rot(x, y, z, w):
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def _quat(R):
    """Rotation matrix -> (x, y, z, w)."""
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    if tr > 0:
        s = 2.0 * math.sqrt(tr + 1.0)
        return (float(R[2, 1] - R[1, 2]) / s, float(R[0, 2] - R[2, 0]) / s,
                float(R[1, 0] - R[0, 1]) / s, 0.25 * s)
    i = int(np.argmax([R[0, 0], R[1, 1], R[2, 2]]))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2.0 * math.sqrt(max(1.0 + R[i, i] - R[j, j] - R[k, k], 1e-12))
    q = [0.0, 0.0, 0.0]
    q[i] = 0.25 * s
    q[j] = float(R[j, i] + R[i, j]) / s
    q[k] = float(R[k, i] + R[i, k]) / s
    return (q[0], q[1], q[2], float(R[k, j] - R[j, k]) / s)


class DartBackend(Backend):
    name = "dart"
    surfaces_first = False  # (Backend.surfaces_first: the gripper's skeleton first)

    def __init__(self, timestep=P.PHYSICS_TIMESTEP, collision_detector=None,
                 model=DEFAULT_MODEL, mount=DEFAULT_MOUNT):
        super().__init__(timestep, model, mount)
        if collision_detector is None:
            collision_detector = DEFAULT_DETECTOR[geometry.shape_of(self.model)]
        if collision_detector not in COLLISION_DETECTORS:
            _detector(collision_detector)  # raises with the list of choices
        self.collision_detector = collision_detector
        #: Box objects collide as meshes where the gripper does under ODE's detector:
        #: ODE's box-trimesh collider returns a contact per touching triangle (76-80 on a
        #: cracker box between two fingertips' pieces: ~2.4 ms a step, 11 mm deep), its
        #: trimesh-trimesh one a few (6: ~0.15 ms, < 1 mm). See _box_mesh.
        self._boxes_as_meshes = (collision_detector == "ode"
                                 and geometry.shape_of(self.model) == "mesh")
        self._world = None
        self._arm = None  # the prescribed arm under an arm mount (model.mounts.ARMS)

    # --- life cycle ---------------------------------------------------------
    def _new_world(self):
        w = dart.simulation.World()
        w.setTimeStep(self.timestep)
        w.setGravity(np.array([0.0, 0.0, P.GRAVITY]))
        detector = _detector(self.collision_detector)
        w.getConstraintSolver().setCollisionDetector(detector)
        self._world = w
        # getCollisionOption() is a copy, but its filter is the solver's own (shared).
        self._filter = w.getConstraintSolver().getCollisionOption().collisionFilter
        # Rays always go through Bullet's detector (the only one of DART's four that
        # casts rays), whichever detector the contacts use.
        self._ray_detector = (detector if self.collision_detector == "bullet"
                              else dart.collision.BulletCollisionDetector())
        self._sensed = self._ray_detector.createCollisionGroup()
        self._ray_targets = {}  # object name -> the shape nodes the rays see, if not its own
        self._ray_meshes = []  # (body node, triangles in its frame, centre, radius)

    def _add_gripper(self, root):
        if self.mount in ARMS:
            # The gripper on its own free joint, its palm's motion prescribed (VELOCITY,
            # commanded by _advance_arm); the arm immobile, moved each period.
            self._arm = PrescribedArm(self.urdf_path, names.PALM_LINK, root)
            g = parse_urdf(build_urdf.flange_gripper_urdf_path(self.model), free=True)
            g.getRootJoint().setActuatorType(dart.dynamics.ActuatorType.VELOCITY)
        else:
            g = parse_urdf(self.urdf_path)
            g.getRootJoint().setTransformFromParentBodyNode(_iso(root))
        g.enableSelfCollisionCheck()
        g.disableAdjacentBodyCheck()
        self._gripper = g
        self._gripper_links = frozenset(names.GRIPPER_LINKS)
        self._index_dofs(g)
        self._set_up_finger_joints()
        self._set_up_mount_joints(g)
        mount_links = self._mount_links(g, root)
        self._finger_boxes = self._add_finger_boxes(g)
        self._weld_root(g, mount_links)
        for bn_name in names.GRIPPER_LINKS + tuple(b.getName() for b in self._finger_boxes):
            bn = g.getBodyNode(bn_name)
            for i in range(bn.getNumShapeNodes()):
                sn = bn.getShapeNode(i)
                if sn.hasDynamicsAspect():
                    sn.getDynamicsAspect().setFrictionCoeff(P.FINGER_FRICTION)
        self._world.addSkeleton(g)
        # Per sensor, its finger link's body node and a 2n x 4 matrix of homogeneous ray
        # starts then ends in that link's frame: one product with the node's transform
        # puts all its rays in the world, as C-contiguous rows (handed to DART as is).
        segments = sensors.link_rays(self.model)
        self._rays_per_sensor = len(segments[0][1])
        self._sensor_rays = [
            (g.getBodyNode(link),
             np.array([a + (1.0,) for a, _ in rays] + [b + (1.0,) for _, b in rays]))
            for link, rays in segments]

    def _index_dofs(self, g):
        """Where the finger joints, the mount's and (on an arm) the free root are among
        the gripper skeleton's DOFs, and the one command vector over them."""
        self._finger_joints = [g.getJoint(j) for j in names.FINGER_JOINTS]
        self._dof_names = dof_names = [g.getDof(i).getName() for i in range(g.getNumDofs())]
        self._dof_index = [dof_names.index(j) for j in names.FINGER_JOINTS]
        # (an arm's joints are not the gripper skeleton's: the arm is one of its own)
        self._mount_dofs = [dof_names.index(j) for j in self.mount_joints if j in dof_names]
        self._root_dofs = list(range(6)) if self._arm is not None else []
        self._pick_fingers = operator.itemgetter(*self._dof_index)  # a DOF list -> 4-tuple
        # One setCommands per step: the mount's motors (or the palm's twist on an arm),
        # then the fingers'.
        self._command_dofs = self._mount_dofs + self._root_dofs + self._dof_index
        self._commands = np.zeros(len(self._command_dofs))

    def _set_up_finger_joints(self):
        for j, segment in zip(self._finger_joints, names.SEGMENTS * 2):
            rate = P.BASE_SPRING_RATE if segment == "base" else P.TIP_SPRING_RATE
            j.setActuatorType(dart.dynamics.ActuatorType.SERVO)
            j.setLimitEnforcement(True)
            j.setSpringStiffness(0, rate)
            j.setRestPosition(0, P.SPRING_REST_ANGLE - P.SPRING_PRELOAD / rate)
            # No joint damping (params.JOINT_DAMPING, which Bullet applies): DART's
            # implicit joint damping lets a SERVO joint hold past its force limit (a still
            # base motor limited to 0.2 N m held 0.22 N m at 0.01 N m s/rad and 0.33 N m
            # at SAKE's 0.05; without damping it gave way above 0.2, tested), the wrong
            # physics for a tendon at its torque limit; DART's held grips are still
            # without it (hold jitter 3e-4 rad/s).
            j.setDampingCoefficient(0, 0.0)
            # DART's joint constraint checks the velocity limit before the servo: a
            # finger flung past the URDF's 3.67 rad/s (a squeezed object letting go)
            # stayed pinned at the limit with its servo skipped. The motors set the
            # speeds; divergence is caught by check_finite.
            j.setVelocityLowerLimit(0, -P.DIVERGENCE_VELOCITY)
            j.setVelocityUpperLimit(0, P.DIVERGENCE_VELOCITY)
        # Extra joint torques act as equal and opposite torques on the joint's child
        # and parent links about its axis (a SERVO joint takes no joint force); the
        # axis is fixed in both links' frames.
        self._torque_axes = []
        for j in self._finger_joints:
            axis = np.asarray(j.getAxis(), dtype=float)
            self._torque_axes.append(
                (j.getChildBodyNode(), j.getTransformFromChildBodyNode().rotation() @ axis,
                 j.getParentBodyNode(), j.getTransformFromParentBodyNode().rotation() @ axis))

    def _set_up_mount_joints(self, g):
        """The gripper's own mount joints (a Cartesian mount's prismatic axes) are
        velocity-driven (prescribed, not force-limited servos): with the SERVO actuator,
        DART's LCP let the palm sink at full lift speed whenever the fingers pressed on
        their joint limits (seen in a hard close). An arm's joints are not in the
        gripper's skeleton (backends.prescribed)."""
        self._mount_limits = []
        for name in self.mount_joints:
            if name not in self._dof_names:
                continue
            j = g.getJoint(name)
            j.setActuatorType(dart.dynamics.ActuatorType.VELOCITY)
            j.setLimitEnforcement(True)
            j.setDampingCoefficient(0, 0.0)
            self._mount_limits.append(j.getForceUpperLimit(0))  # the URDF's effort

    def _mount_links(self, g, root):
        """The mount's links (an arm's, in a skeleton of its own, immobile), colliding as
        boxes (_box_collision) with the objects and the floor only."""
        gripper = set(names.GRIPPER_LINKS + names.SENSORS)
        mount_links = [g.getBodyNode(i) for i in range(g.getNumBodyNodes())
                       if g.getBodyNode(i).getName() not in gripper]
        if self._arm is not None:
            arm = parse_urdf(build_urdf.arm_urdf_path())
            arm.getRootJoint().setTransformFromParentBodyNode(_iso(root))
            arm.setMobile(False)
            self._world.addSkeleton(arm)
            self._arm_skeleton = arm
            mount_links = [arm.getBodyNode(i) for i in range(arm.getNumBodyNodes())]
        for bn in mount_links:
            self._box_collision(bn)
        return mount_links

    def _add_finger_boxes(self, g):
        """The two fingers' pieces do not touch each other on meshes (but through
        Bullet's slow detector): ODE's (and FCL's) trimesh pairs let the tips sink 28 mm
        into each other in a free close, and the fingers then stayed locked (a 100 % open
        goal left them at 63 %) or the solve diverged (1418 contacts over 44 piece pairs)
        closing from half open. Objects between them still touch both. The fingers meet
        each other as the box model's links do: a box per finger link (its mesh's
        extent) on a welded body that touches only the other finger's boxes (ODE's
        box-box collider is sound). Without them a free close closed the fingers through
        each other (closure 0.99)."""
        if geometry.shape_of(self.model) != "mesh" or self.collision_detector == "bullet":
            return []
        for a, b in _CROSS_FINGER_PAIRS:
            self._filter.addBodyNodePairToBlackList(g.getBodyNode(a), g.getBodyNode(b))
        return [self._finger_box(g.getBodyNode(names.link_of(f, s)), s)
                for f in names.FINGERS for s in names.SEGMENTS]

    def _weld_root(self, g, mount_links):
        """A mount with collision shapes: its links' contacts with the gripper do nothing
        (nor, _finish_load, its welded root's with the floor)."""
        self._welded_root = None
        if not any(bn.getNumShapeNodes() for bn in mount_links):
            return
        self._welded_root = (self._arm_skeleton if self._arm is not None
                             else g).getRootBodyNode()
        others = [g.getBodyNode(i) for i in range(g.getNumBodyNodes())]
        if self._arm is not None:
            others += mount_links
        for a in mount_links:
            for b in others:
                if a is not b:
                    self._filter.addBodyNodePairToBlackList(a, b)

    def _add_surfaces(self, table):
        floor = self._static_box("floor", (10.0, 10.0, 0.1), (0.0, 0.0, -0.05), P.FLOOR_FRICTION)
        self._sensed.addShapeFramesOf(floor.getBodyNode(0))
        self._surfaces = [floor]
        if table is not None:  # a static box, as the floor (contacts count as its)
            body = self._static_box("table", table.size, table.centre, P.FLOOR_FRICTION)
            self._sensed.addShapeFramesOf(body.getBodyNode(0))
            self._surfaces.append(body)

    def _add_object(self, spec):
        sk = self._make_object(spec)
        if spec.name in self._ray_targets:
            for sn in self._ray_targets[spec.name]:
                self._sensed.addShapeFrame(sn)
        else:
            self._sensed.addShapeFramesOf(sk.getBodyNode(0))
        return sk

    def _finish_load(self):
        if self._welded_root is not None:  # an arm's base standing on the floor
            for sk in self._surfaces:
                self._filter.addBodyNodePairToBlackList(self._welded_root, sk.getBodyNode(0))
        self._isolate_finger_boxes(self._filter)
        # The group's contents never change after load: update it once per sample
        # rather than at each of the 12 ray casts (47 instead of 59 us a sample).
        self._sensed.setAutomaticUpdate(False)
        self._ray_option = dart.collision.RaycastOption()  # closest hit only (the default)
        self._ray_result = dart.collision.RaycastResult()

    @staticmethod
    def _box_collision(bn):
        """A mount link collides as the box around its convex hull: DART hands any mesh to
        Bullet's detector as a concave triangle soup, and the arm's seven hulls cost
        ~145 us a step with nothing touching them (2.8x the whole lift stack's step)."""
        for i in range(bn.getNumShapeNodes()):
            sn = bn.getShapeNode(i)
            shape = sn.getShape()
            if not (sn.hasCollisionAspect() and isinstance(shape, dart.dynamics.MeshShape)):
                continue
            box = shape.getBoundingBox()
            lo, hi = np.asarray(box.getMin()), np.asarray(box.getMax())
            T = sn.getRelativeTransform()
            sn.removeCollisionAspect()
            new = bn.createShapeNode(dart.dynamics.BoxShape(hi - lo))
            centre = dart.math.Isometry3()
            centre.set_rotation(T.rotation())
            centre.set_translation(T.translation() + T.rotation() @ (0.5 * (lo + hi)))
            new.setRelativeTransform(centre)
            new.createCollisionAspect()
            new.createDynamicsAspect()

    @staticmethod
    def _finger_box(link, segment):
        """The box model's box of a finger link, on a body welded to it (1 mg: DART
        needs a mass) so that a collision filter can tell it from the link's pieces."""
        _, bn = link.createWeldJointAndBodyNodePair()
        bn.setName(link.getName() + "_box")
        bn.setInertia(dart.dynamics.Inertia(1e-6, np.zeros(3), np.eye(3) * 1e-12))
        size, centre = geometry.box_of(geometry.EXTENTS[segment])
        sn = bn.createShapeNode(dart.dynamics.BoxShape(np.array(size)))
        sn.setRelativeTranslation(np.array(centre))
        sn.createCollisionAspect()
        sn.createDynamicsAspect()
        return bn

    def _isolate_finger_boxes(self, solver_filter):
        """The finger boxes touch the other finger's boxes and nothing else."""
        boxes = self._finger_boxes
        if not boxes:
            return
        finger_of = {bn.getName(): k // len(names.SEGMENTS) for k, bn in enumerate(boxes)}
        w = self._world
        for i in range(w.getNumSkeletons()):
            sk = w.getSkeleton(i)
            for j in range(sk.getNumBodyNodes()):
                other = sk.getBodyNode(j)
                for box in boxes:
                    if finger_of.get(other.getName(), finger_of[box.getName()]) == \
                            finger_of[box.getName()]:
                        solver_filter.addBodyNodePairToBlackList(box, other)

    def _static_box(self, name, size, centre, friction):
        sk = dart.dynamics.Skeleton(name)
        _, bn = sk.createWeldJointAndBodyNodePair()
        bn.getParentJoint().setTransformFromParentBodyNode(_iso(centre))
        self._add_shape(bn, dart.dynamics.BoxShape(np.array(size)), friction)
        self._world.addSkeleton(sk)
        return sk

    @staticmethod
    def _add_shape(bn, shape, friction, rgba=None):
        sn = bn.createShapeNode(shape)
        va = sn.createVisualAspect()
        if rgba is not None:
            va.setRGBA(np.array(rgba))
        sn.createCollisionAspect()
        sn.createDynamicsAspect().setFrictionCoeff(friction)
        return sn

    def _load_urdf_object(self, spec):
        loader = dart.utils.DartLoader()
        sk = loader.parseSkeleton(spec.urdf)
        if sk is None:
            raise ValueError("DART could not load %s" % spec.urdf)
        sk.setName(spec.name)
        self._world.addSkeleton(sk)
        triangles = extent.mesh_triangles(spec.urdf)
        if len(triangles):
            # Bullet's ray cast (DART's only one) hits a MeshShape at the wrong place
            # or not at all (a ray through a 10 cm box mesh "hit" 14 cm below it):
            # the rays meet these triangles instead (proximity_distances).
            points = triangles.reshape(-1, 3)
            centre = 0.5 * (points.min(0) + points.max(0))
            radius = float(np.linalg.norm(points - centre, axis=1).max())
            self._ray_meshes.append((sk.getBodyNode(0), triangles, centre, radius))
            self._ray_targets[spec.name] = [
                sn for i in range(sk.getNumBodyNodes())
                for sn in _collision_shape_nodes(sk.getBodyNode(i))
                if not isinstance(sn.getShape(), dart.dynamics.MeshShape)]
        return sk

    def _make_object(self, spec):
        if spec.shape == "urdf":
            return self._load_urdf_object(spec)
        sk = dart.dynamics.Skeleton(spec.name)
        if spec.fixed:  # welded to the world where set_object_pose puts it
            _, bn = sk.createWeldJointAndBodyNodePair()
        else:
            _, bn = sk.createFreeJointAndBodyNodePair()
        m = spec.mass
        if spec.shape == "box":
            x, y, z = spec.size
            shape = (_box_mesh(spec.size) if self._boxes_as_meshes
                     else dart.dynamics.BoxShape(np.array(spec.size)))
            moments = (m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12)
        elif spec.shape == "cylinder":
            r, h = 0.5 * spec.size[0], spec.size[1]
            shape = dart.dynamics.CylinderShape(r, h)
            side = m * (3 * r * r + h * h) / 12
            moments = (side, side, 0.5 * m * r * r)
        elif spec.shape == "sphere":
            r = 0.5 * spec.size[0]
            shape = dart.dynamics.SphereShape(r)
            moments = (0.4 * m * r * r,) * 3
        else:
            raise ValueError("unknown shape %r" % spec.shape)
        self._add_shape(bn, shape, P.OBJECT_FRICTION, spec.rgba)
        if spec.shape == "box" and self._boxes_as_meshes:
            # Bullet's ray cast misses a MeshShape (see the URDF objects above): the
            # sensors see the box itself, in a shape node with no aspect (nothing
            # collides with it).
            self._ray_targets[spec.name] = [bn.createShapeNode(
                dart.dynamics.BoxShape(np.array(spec.size)))]
        inertia = dart.dynamics.Inertia(m, np.zeros(3), np.diag(moments))
        bn.setInertia(inertia)
        # No rolling resistance in DART: damp the free joint's rotation (its DOFs 0-2)
        # to the same torque at OBJECT_ROLLING_REFERENCE_SPIN (params).
        damping = P.OBJECT_ROLLING_FRICTION * m * -P.GRAVITY / P.OBJECT_ROLLING_REFERENCE_SPIN
        joint = bn.getParentJoint()
        for i in range(3):
            joint.setDampingCoefficient(i, damping)
        self._world.addSkeleton(sk)
        return sk

    def _home_bodies(self):
        g = self._gripper
        q0 = np.zeros(g.getNumDofs())
        if self._arm is None:
            q0[self._mount_dofs] = self.mount_home
        else:
            self._arm.reset(self.mount_home)
            self._arm_skeleton.setPositions(np.array(self._arm.positions))
            self._palm_moving, self._palm_still = False, np.zeros(6)
            q0[:6] = dart.dynamics.FreeJoint.convertToPositions(_iso(*self._arm.tip_pose()))
        g.setPositions(q0)
        g.setVelocities(np.zeros(g.getNumDofs()))
        g.resetCommands()
        g.clearExternalForces()

    def _clear_engine_state(self):
        self._world.setTime(0.0)
        self._motor_limits = None
        self._limits_on = [True] * 4  # per finger joint: its stops where they are (else eased)
        self._all_limits_on = True
        for j in self._finger_joints:
            j.setLimitEnforcement(True)
            j.setPositionLowerLimit(0, P.JOINT_LOWER)
            j.setPositionUpperLimit(0, P.JOINT_UPPER)

    def close(self):
        self._world = None

    def step(self, n=1):
        g = self._gripper
        velocities, limits = self._motors
        commands = self._commands  # the mount's motors (or palm twist), then the fingers'
        if self._arm is not None:
            commands[:6] = self._advance_arm(n)
            commands[6:] = velocities
        else:
            k = len(self._mount_dofs)
            commands[:k] = self._mount_command
            commands[k:] = velocities
        g.setCommands(self._command_dofs, commands)
        if limits != self._motor_limits:
            self._motor_limits = limits
            f = np.array(limits)
            g.setForceLowerLimits(self._dof_index, -f)
            g.setForceUpperLimits(self._dof_index, f)
        q = self._q
        if not (self._all_limits_on and P.JOINT_LOWER + _INSIDE < min(q)
                and max(q) < P.JOINT_UPPER - _INSIDE):  # else: all well inside their stops
            self._update_stops(velocities)
        w = self._world
        t = time.perf_counter()
        for _ in range(n):
            w.step(False)
        self.engine_seconds += time.perf_counter() - t
        self._after_step(n)

    def _advance_arm(self, n):
        """Moves the prescribed arm on by the period of n steps (the immobile arm's links
        placed at its end) and returns the palm's velocity over it: the free root's
        (angular, then linear of the palm's origin, both in the world frame, as DART
        6.20's FreeJoint takes them) that carries the palm from where it is onto the
        flange's pose at the period's end (closing any lag)."""
        arm = self._arm
        before = arm.positions
        arm.command(self._mount_command)
        arm.advance(n * self.timestep)
        moved = arm.positions != before
        if not (moved or self._palm_moving):  # at rest, the palm on the flange
            return self._palm_still
        self._palm_moving = moved  # one more period after a stop closes the lag
        self._arm_skeleton.setPositions(np.array(arm.positions))
        here = self._gripper.getRootBodyNode().getWorldTransform()
        there = _iso(*arm.tip_pose())
        turn = dart.math.Isometry3()
        turn.set_rotation(there.rotation() @ here.rotation().T)
        out = dart.dynamics.FreeJoint.convertToPositions(turn)  # rotation vector, 0
        out[3:] = there.translation() - here.translation()
        return out / (n * self.timestep)

    def _update_stops(self, velocities):
        """Moves out the stops of a joint whose motor drives it off one (DART would skip
        the servo there) and puts them back once the joint is well inside."""
        lo, hi = P.JOINT_LOWER, P.JOINT_UPPER
        for k, (j, q, v) in enumerate(zip(self._finger_joints, self._q, velocities)):
            leaving = ((q <= lo + _INSIDE and v > _LEAVING_SPEED)
                       or (q >= hi - _INSIDE and v < -_LEAVING_SPEED))
            through = q < lo - 0.5 * _STOP_EASE or q > hi + 0.5 * _STOP_EASE
            if self._limits_on[k]:
                change = leaving and (q <= lo + _ON_STOP or q >= hi - _ON_STOP) and not through
            else:  # inside again, no longer driven off the stop, or pushed through it
                change = not leaving or through
            if change:
                self._limits_on[k] = on = not self._limits_on[k]
                ease = 0.0 if on else _STOP_EASE
                j.setPositionLowerLimit(0, lo - ease)
                j.setPositionUpperLimit(0, hi + ease)
        self._all_limits_on = all(self._limits_on)

    def _read_state(self):
        q = self._gripper.getPositions().tolist()
        qd = self._gripper.getVelocities().tolist()
        self._q = self._pick_fingers(q)
        self._qd = self._pick_fingers(qd)
        if self._arm is not None:
            self._mount_q, self._mount_qd = self._arm.positions, self._arm.velocities
        else:
            self._mount_q = tuple(q[i] for i in self._mount_dofs)
            self._mount_qd = tuple(qd[i] for i in self._mount_dofs)

    # --- gripper ------------------------------------------------------------
    def joint_efforts(self):
        # One call for every DOF's constraint impulse (four joint calls cost ~4x more).
        dt = self.timestep
        return tuple(i / dt for i in self._pick_fingers(
            self._gripper.getJointConstraintImpulses().tolist()))

    def set_joint_torques(self, torques):
        self._torques = list(torques)
        per_link = {}  # a base link is the child of one joint and the parent of another
        for t, (child, c_axis, parent, p_axis) in zip(self._torques, self._torque_axes):
            for node, torque in ((child, t * c_axis), (parent, -t * p_axis)):
                key = node.getName()
                per_link[key] = (node, per_link.get(key, (node, 0.0))[1] + torque)
        for node, torque in per_link.values():
            node.setExtTorque(torque, True)

    def _command_motors(self, velocities, max_torques):
        self._motors = (tuple(velocities), tuple(max_torques))  # sent by step(), in one call

    def proximity_distances(self, sensors=ALL_SENSORS):
        out = [math.nan] * 4
        option, result = self._ray_option, self._ray_result
        self._sensed.update()
        raycast = self._sensed.raycast
        n = self._rays_per_sensor
        # mesh objects' poses, once a sample: (rotation, translation, triangles, reach)
        meshes = [(T[:3, :3], T[:3, 3], triangles, centre, radius + RAY_LENGTH)
                  for body, triangles, centre, radius in self._ray_meshes
                  for T in (body.getTransform().matrix(),)]
        for i in sensors:
            node, local = self._sensor_rays[i]
            # getTransform() (world by default) is ~1.5 us cheaper than getWorldTransform()
            world = local @ node.getTransform().matrix()[:3].T  # rows: starts, then ends
            best = math.inf
            for k in range(n):
                if raycast(world[k], world[n + k], option, result):  # result is reset
                    f = result.mRayHits[0].mFraction
                    if f < best:
                        best = f
            for R, t, triangles, centre, reach in meshes:
                rays = (world - t) @ R  # in the object's frame
                if np.linalg.norm(rays - centre, axis=1).min() > reach:
                    continue  # out of reach
                f = float(first_hits(rays[:n], rays[n:], triangles).min())
                if f < best:
                    best = f
            out[i] = distance_from_fraction(best) if best < math.inf else math.inf
        return tuple(out)

    def contacts(self):
        out = []
        gripper_links = set(names.GRIPPER_LINKS)
        objects = set(self._objects)
        for c in self._world.getLastCollisionResult().getContacts():
            b1 = c.collisionObject1.getShapeFrame().asShapeNode().getBodyNodePtr()
            b2 = c.collisionObject2.getShapeFrame().asShapeNode().getBodyNodePtr()
            n1, n2 = b1.getName(), b2.getName()
            s1, s2 = b1.getSkeleton().getName(), b2.getSkeleton().getName()
            normal = c.normal
            if n2 in gripper_links and s1 in objects:
                n1, n2, s1, s2 = n2, n1, s2, s1
                normal = -normal
            if n1 in gripper_links and s2 in objects:
                # DART fills Contact.force (N, world) after the solve: its component
                # along the normal is the normal force, compressive and so >= 0.
                out.append(Contact(n1, s2, tuple(float(x) for x in c.point),
                                   tuple(float(x) for x in normal),
                                   float(c.penetrationDepth), abs(float(c.force @ c.normal))))
        return out

    def floor_contacts(self):
        out = []
        gripper_links = set(names.GRIPPER_LINKS)
        for c in self._world.getLastCollisionResult().getContacts():
            b1 = c.collisionObject1.getShapeFrame().asShapeNode().getBodyNodePtr()
            b2 = c.collisionObject2.getShapeFrame().asShapeNode().getBodyNodePtr()
            s1, s2 = b1.getSkeleton().getName(), b2.getSkeleton().getName()
            if s1 in _SURFACES and b2.getName() in gripper_links:
                b1, b2 = b2, b1
            elif not (s2 in _SURFACES and b1.getName() in gripper_links):
                continue
            out.append(Contact(b1.getName(), "floor", tuple(float(x) for x in c.point),
                               tuple(float(x) for x in c.normal), float(c.penetrationDepth), None))
        return out

    # --- mount --------------------------------------------------------------
    def set_mount_velocities(self, velocities, max_forces):
        # The mount's joints are prescribed velocities (load), an arm's as well (step):
        # their force limits are not DART's to enforce.
        self._mount_command = tuple(velocities)  # sent by step(), with the fingers'

    def flange_load(self):
        if self._arm is None:
            return None
        # Quasi-static: the gripper's weight and the contact forces on it, about the
        # palm's origin (a prescribed joint's getForces() is not its load in DART 6.20;
        # the gripper's own inertia, 0.4 kg at the arm's accelerations, is left out).
        g = self._gripper
        applied = [(g.getCOM().tolist(), (0.0, 0.0, g.getMass() * P.GRAVITY))]
        links = self._gripper_links
        for c in self._world.getLastCollisionResult().getContacts():
            on_1, on_2 = (o.getShapeFrame().asShapeNode().getBodyNodePtr().getName() in links
                          for o in (c.collisionObject1, c.collisionObject2))
            if on_1 != on_2:  # between the gripper and something else; force on object 1
                sign = 1.0 if on_1 else -1.0
                applied.append((c.point.tolist(), [sign * v for v in c.force.tolist()]))
        return wrench_about(g.getRootBodyNode().getWorldTransform().translation().tolist(),
                            applied)

    def _link_pose(self, link):
        if self._arm is not None and self._gripper.getBodyNode(link) is None:
            return self._arm.link_poses()[link]
        T = self._gripper.getBodyNode(link).getWorldTransform()
        return tuple(float(x) for x in T.translation()), _quat(T.rotation())

    # --- objects ------------------------------------------------------------
    def object_pose(self, name):
        T = self._objects[name].getBodyNode(0).getWorldTransform()
        return tuple(float(x) for x in T.translation()), _quat(T.rotation())

    def _object_motion(self, name):
        # A free joint's state in two calls (~4x cheaper than transforms and world
        # velocities): positions (rotation vector, world translation), velocities
        # (angular, linear) in the body's frame, whose norms are what the check needs.
        sk = self._objects[name]
        q, v = sk.getPositions().tolist(), sk.getVelocities().tolist()
        if len(q) != 6:  # a welded (fixed) object
            return super()._object_motion(name)
        return q[3:6], v[3:6], v[0:3]

    def object_velocity(self, name):
        bn = self._objects[name].getBodyNode(0)
        return (tuple(float(x) for x in bn.getLinearVelocity()),
                tuple(float(x) for x in bn.getAngularVelocity()))

    def set_object_pose(self, name, position, orientation=(0.0, 0.0, 0.0, 1.0)):
        sk = self._objects[name]
        joint = sk.getRootJoint()
        T = _iso(position, orientation)
        if isinstance(joint, dart.dynamics.FreeJoint):
            sk.setPositions(dart.dynamics.FreeJoint.convertToPositions(T))
            sk.setVelocities(np.zeros(sk.getNumDofs()))
        else:
            joint.setTransformFromParentBodyNode(T)
