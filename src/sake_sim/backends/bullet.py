"""Bullet backend (pybullet). The only module that imports pybullet.

Bullet knowledge kept here:

* The constraint solver is Bullet's exact MLCP one (``"dantzig"``, as DART uses),
  not pybullet's default, sequential impulses (``"si"``, a comparison variant):
  with the tendon's torque limits SI did not converge in 50 iterations on a
  grasp (25 g finger links against a 1 kg object): a pressing joint's motor gave
  0.57 of its 2.02 N m while the joint was pushed back at 0.3 rad/s, and the
  grasp slid out; it took 1000 iterations to hold. Dantzig solves the grasp
  exactly (each finger 39.8 N on the fixed 60 mm box, as DART) and lets held
  objects rest. (With the earlier per-joint motor model it had flung jammed
  fingertips in a close without object to pybullet's 100 rad/s clamp; with the
  tendon's routing they stay below ~20 rad/s.) Except while the two fingers touch
  each other (within _SELF_CONTACT_GAP): the MLCP mishandles a contact between two
  links of one multibody (the fingertips pressed together slid apart whatever their
  friction, and a tip was thrown through its open stop at the 100 rad/s clamp), so
  those steps are solved by sequential impulses with 1000 iterations, and the free
  close ends level, as on DART.
* pybullet has no joint springs: the spring torques go in with TORQUE_CONTROL,
  which acts on top of the joint's velocity motor but lasts one
  ``stepSimulation`` call. ``step(n)`` makes that one call with
  ``numSubSteps = n`` (fixedTimeStep n dt), which holds the torques over the n
  substeps (checked equal to n single calls). Motor forces, though, become
  impulses over the whole call applied at every substep, so they are sent
  divided by n; and the torques and contact forces it reports are the last
  substep's impulses over the whole call's time, so they are multiplied by n.
  pybullet's joint damping is added once per call, so it stays off (held over 10
  substeps it is unstable on a fingertip's inertia). The fingers' damping
  (params.JOINT_DAMPING) is pybullet's link damping instead, which Featherstone's
  dynamics applies every substep: a force -k m v (1 + |v|) on each link's centre
  of mass, mass-proportional, so stable at any inertia. Its v is the world's, so
  while the palm moves the damping of the palm's share of each link's motion is
  given back (as finger joint torques, and as forces on the links the mount
  carries): without that the lift's 0.2 m/s swung open fingers by 0.35 rad (1 rad
  at SAKE's 0.05 N m s/rad).
* Under an arm (model.mounts.ARMS) the arm is not part of the gripper's multibody:
  Featherstone's per-link work in every row of the MLCP made the arm-and-gripper
  body step at 2-3x the lift's, with nothing touching the arm. Its links are
  static bodies moved each period to where its prescribed joints put them
  (backends.prescribed); the gripper is a floating multibody whose palm a fixed
  constraint holds on the flange, the constraint's target moved every substep
  (one ``stepSimulation`` call per substep while the arm moves, as a target held
  over a call's substeps would jerk the palm once a period; one call of n
  substeps while it is at rest). The palm lags its target by about 4 substeps
  of its motion (0.4 mm at 0.1 m/s).
* The proximity rays are cast in the sensor links' frames, one ``rayTestBatch``
  per sensor, and see only collision group 1 (objects and floor), never the
  gripper (group 2).
* Objects get rolling and spinning friction rows only under sequential impulses
  (they are 15-18 % of a step); an angular damping carries the rolling resistance
  on both solvers. (With Bullet's friction cone, off here, the exact MLCP solver
  left such rows out of its problem altogether.)
* Bullet's friction cone is off (_CONE_FRICTION): at the fingertips' contact with
  each other it gave the sliding direction no friction.
"""
import math
import os
import time
import xml.etree.ElementTree as ET

import numpy as np
import pybullet
import pybullet_data
from pybullet_utils import bullet_client

from sake_sim.backends.base import Backend, Contact, wrench_about
from sake_sim.gripper.springs import spring_torque
from sake_sim.gripper import params as P
from sake_sim.model import build_urdf, geometry, names, sensors
from sake_sim.model.arm import MATERIALS
from sake_sim.model.geometry import DEFAULT_MODEL
from sake_sim.model.names import ALL_SENSORS
from sake_sim.model.sensors import distance_from_fraction
from sake_sim.model.mounts import ARMS, DEFAULT_MOUNT
from sake_sim.backends.prescribed import PrescribedArm

_OBJECTS_GROUP = 1
_GRIPPER_GROUP = 2
_MOUNT_GROUP = 4
_ALL = 0xFFFF
#: The arm's colours by material name (the arm's URDF).
_ARM_COLOURS = {k: [float(v) for v in rgba.split()] for k, rgba in MATERIALS.items()}
SOLVERS = ("si", "dantzig")
#: Sequential impulses stop iterating below this residual. CHOSEN: pybullet's
#: 1e-7 ran all 50 iterations on every grasp step; with 1e-4 the soup can, coffee
#: can, tennis ball, cracker box and baseball trials held, slipped and tilted as
#: before (within the seeds' spread) and ran ~10 % faster.
_SI_RESIDUAL = 1e-4
#: Constraint regularisation for the Dantzig solver. CHOSEN on the soup-can,
#: coffee-can and cracker-box trials: 0 left the held soup can rocking (0.2 rad/s
#: RMS at the joints); 1e-6 and 1e-5 hold it still with < 0.03 mm penetration,
#: 1e-5 with the least slip of the box (0.5 mm).
_DANTZIG_CFM = 1e-5
#: Bullet's implicit friction cone (its default) is off: each contact's two friction
#: directions are bounded by mu N each (a pyramid), as DART bounds them. Under the cone
#: (btMultiBodyConstraintSolver::resolveConeFrictionConstraintRows) both directions
#: share one circle of radius mu N, split by the angle of their unclipped impulses; at
#: the fingertips' contact with each other one direction is the joints' axis, along
#: which neither finger can move, so its row has no mobility, its impulse is noise over
#: a vanishing effective mass, and it took the whole circle: the sliding direction got
#: no friction at all (0.04 N of 18.6 N allowed). Two fingers pressed tip to tip past
#: the vertical (their free close) then toggled: one pushed the other open whatever
#: the friction (the same with mu 0, 1 and 10), where DART holds them symmetric from
#: mu 0.3 up. The cone acts in sequential impulses only (the MLCP bounds each row,
#: and falls back to them when it fails); with the fingers' contact solved by them
#: (_SELF_CONTACT_GAP) the free close ended 0.57 rad apart under the cone, 0.0003 rad
#: without it (bench/fidelity.py).
_CONE_FRICTION = 0
#: pybullet's own defaults for its sequential impulses (getPhysicsEngineParameters; the
#: residual as above), which the exact solver falls back to when its MLCP fails.
_PYBULLET_ITERATIONS = 50
_PYBULLET_RESIDUAL = 1e-7
#: While the two fingers are this close to each other (any link of one to any of the
#: other, m), the step is solved by sequential impulses, not the exact MLCP solver:
#: Bullet's MLCP mishandles a contact between two links of one multibody (two sibling
#: links of a test body went through each other under it and not under sequential
#: impulses; the fingertips pressed together past the vertical slid apart, one pushing
#: the other open, whatever their friction, where DART holds them level). CHOSEN: more
#: than the fingers close on each other in a control period before they touch (two
#: 0.11 m fingers on bases at the servo's 4.6 rad/s: 10 mm in 10 ms; a tip alone at
#: the joints' 7.7 rad/s, 0.06 m long: 5 mm), so the switch comes before the contact.
_SELF_CONTACT_GAP = 0.02
#: Sequential impulses' iterations while the fingers touch. CHOSEN: with fewer a grasp
#: under the tendon's torque limits does not converge (module docstring); with them as
#: the whole solver, 300 left the held mustard bottle rocking at 0.023 rad/s, 1000 held
#: it at 0.006 (Dantzig: 0.005) and met every figure of bench/fidelity.py, at 6-8x
#: Dantzig's time per grasp. The residual (_SI_RESIDUAL) ends easy steps early.
_SELF_CONTACT_ITERATIONS = 1000
#: The most force the flange's fixed constraint applies to hold the palm, N. CHOSEN:
#: far above any load on the gripper (a 20 kg pinch is 196 N) and below what would
#: fling it; the arm's own limits are its joints' torques, checked by the mount.
_FLANGE_FORCE = 5000.0
#: A Cartesian mount's joint slower than this counts as still, m/s. CHOSEN: its motor
#: holds it to ~1e-9; the palm's drag is then below 1e-5 N.
_STILL = 1e-6


class BulletBackend(Backend):
    name = "bullet"

    def __init__(self, timestep=P.PHYSICS_TIMESTEP, gui=False, solver="dantzig",
                 solver_iterations=None, model=DEFAULT_MODEL, mount=DEFAULT_MOUNT):
        super().__init__(timestep, model, mount)
        if solver not in SOLVERS:
            raise ValueError("unknown Bullet solver %r; choose one of: %s"
                             % (solver, ", ".join(SOLVERS)))
        self.solver = solver
        if gui and not os.environ.get("DISPLAY"):
            # pybullet's GUI calls exit() when it cannot reach an X server.
            raise ValueError("gui needs a display, and DISPLAY is not set; run headless "
                             "(gui:=false) or start an X server")
        self._p = bullet_client.BulletClient(connection_mode=pybullet.GUI if gui else pybullet.DIRECT)
        self._solver_iterations = solver_iterations
        self._gripper = None
        self._arm = None  # the prescribed arm under an arm mount (model.mounts.ARMS)

    # --- life cycle ---------------------------------------------------------
    def _new_world(self):
        p = self._p
        p.resetSimulation()
        p.setTimeStep(self.timestep)
        p.setGravity(0, 0, P.GRAVITY)
        if self.solver == "dantzig":
            self._use_sequential_impulses(False)
        else:
            p.setPhysicsEngineParameter(solverResidualThreshold=_SI_RESIDUAL)
            if self._solver_iterations:
                p.setPhysicsEngineParameter(numSolverIterations=int(self._solver_iterations))
        p.setPhysicsEngineParameter(enableConeFriction=_CONE_FRICTION)
        p.setAdditionalSearchPath(pybullet_data.getDataPath())
        self._inertial = {}  # object body -> its base's inertial frame in its link frame

    def _add_surfaces(self, table):
        p = self._p
        floor = p.createMultiBody(0, p.createCollisionShape(p.GEOM_PLANE))
        p.changeDynamics(floor, -1, lateralFriction=P.FLOOR_FRICTION)
        self._floor = floor
        self._surfaces = [floor]  # what the gripper's floor contacts are with
        if table is not None:  # a static box, as the floor
            half = [0.5 * v for v in table.size]
            body = p.createMultiBody(
                0, p.createCollisionShape(p.GEOM_BOX, halfExtents=half),
                p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=table.rgba),
                basePosition=table.centre)
            p.changeDynamics(body, -1, lateralFriction=P.FLOOR_FRICTION)
            self._surfaces.append(body)

    def _add_gripper(self, root):
        p = self._p
        flags = p.URDF_USE_SELF_COLLISION | p.URDF_USE_SELF_COLLISION_EXCLUDE_PARENT
        if self.mount in ARMS:
            self._arm = PrescribedArm(self.urdf_path, names.PALM_LINK, root)
            g = p.loadURDF(build_urdf.flange_gripper_urdf_path(self.model), flags=flags)
        else:
            g = p.loadURDF(self.urdf_path, basePosition=root, useFixedBase=True, flags=flags)
        self._gripper = g
        self._index_joints(g)
        if self._arm is not None:
            self._load_arm()
        self._rates = [P.BASE_SPRING_RATE if s == "base" else P.TIP_SPRING_RATE
                       for _ in names.FINGERS for s in names.SEGMENTS]
        self._filter_collisions(g)
        self._set_damping(g)
        self._rays = self._sensor_rays(g)

    def _index_joints(self, g):
        """The engine's indices of the finger joints, the mount's and every link."""
        p = self._p
        index = {p.getJointInfo(g, j)[1].decode(): j for j in range(p.getNumJoints(g))}
        links = {p.getJointInfo(g, j)[12].decode(): j for j in range(p.getNumJoints(g))}
        links[p.getBodyInfo(g)[0].decode()] = -1  # the root (base) link
        self._links = links
        self._link_names = {i: n for n, i in links.items()}
        self._joints = [index[j] for j in names.FINGER_JOINTS]
        one, other = ([links[names.link_of(f, part)] for part in names.SEGMENTS]
                      for f in names.FINGERS)
        self._finger_pairs = [(a, b) for a in one for b in other]  # _fingers_meet
        self._mount = [index[j] for j in self.mount_joints if j in index]  # the body's own
        self._mount_limits = [p.getJointInfo(g, j)[10] for j in self._mount]  # effort, URDF
        self._state_joints = self._joints + self._mount  # one getJointStates call

    def _filter_collisions(self, g):
        """The gripper's links touch everything; the mount's links (an arm's) the objects
        and the floor only: the mask keeps them from the gripper's rays, the pairs from
        self-collision (which ignores masks; an arm's hulls overlapping each other
        tripled the step)."""
        p = self._p
        gripper = set(names.GRIPPER_LINKS + names.SENSORS)
        every = range(-1, p.getNumJoints(g))
        for j in every:
            if self._link_names[j] in gripper:
                p.setCollisionFilterGroupMask(g, j, _GRIPPER_GROUP, _ALL)
            else:
                p.setCollisionFilterGroupMask(g, j, _MOUNT_GROUP, _OBJECTS_GROUP)
                if p.getCollisionShapeData(g, j):
                    for k in every:
                        if k != j:
                            p.setCollisionFilterPair(g, g, j, k, 0)
            p.changeDynamics(g, j, lateralFriction=P.FINGER_FRICTION, jointDamping=0.0)

    def _set_damping(self, g):
        """The fingers' damping (params.JOINT_DAMPING) as pybullet's link damping: a force
        -k m v (1 + |v|) on every link's centre of mass, every substep (joint damping is
        added once per call: see the module's docstring). Its v is the world's: the
        share of the palm's motion is given back each period (_palm_drag)."""
        p = self._p
        self._damping_rate = geometry.finger_damping(geometry.shape_of(self.model))[0]
        p.changeDynamics(g, -1, linearDamping=self._damping_rate, angularDamping=0.0)
        self._finger_masses = [p.getDynamicsInfo(g, j)[0] for j in self._joints]
        self._palm_index = self._links[names.PALM_LINK]
        self._carried = [j for j in range(p.getNumJoints(g))  # the palm and carriages
                         if j not in self._joints and p.getDynamicsInfo(g, j)[0] > 0.0]
        self._carried_masses = [p.getDynamicsInfo(g, j)[0] for j in self._carried]
        # where the palm's own state comes in _palm_drag's one read (a Cartesian mount's)
        self._palm_state = (len(self._joints) + self._carried.index(self._palm_index)
                            if self._palm_index in self._carried else None)

    def _sensor_rays(self, g):
        """One batch of rays per sensor, from its finger link (model.sensors.link_rays).
        rayTestBatch takes a link's rays in its inertial (centre of mass) frame, not
        the URDF link frame: they are moved there."""
        p = self._p
        batches = []
        for link, rays in sensors.link_rays(self.model):
            i = self._links[link]
            _, _, _, com, com_q = p.getDynamicsInfo(g, i)[:5]
            inv_pos, inv_q = p.invertTransform(com, com_q)
            local = [[p.multiplyTransforms(inv_pos, inv_q, point, (0, 0, 0, 1))[0]
                      for point in ends] for ends in zip(*rays)]
            batches.append((local[0], local[1], i))
        return batches

    def _load_arm(self):
        """The arm's links as static bodies (moved by _place_arm) and the fixed
        constraint holding the gripper's palm (its base) on the flange."""
        p = self._p
        self._arm_links = []  # (link name, static body)
        for link in ET.parse(build_urdf.arm_urdf_path()).getroot().findall("link"):
            shapes = {}
            for kind in ("collision", "visual"):
                mesh = link.find(kind + "/geometry/mesh")
                if mesh is not None:
                    shapes[kind] = os.path.join(build_urdf.URDF_DIR, mesh.get("filename"))
            col = p.createCollisionShape(p.GEOM_MESH, fileName=shapes["collision"])
            vis = p.createVisualShape(p.GEOM_MESH, fileName=shapes["visual"],
                                      rgbaColor=_ARM_COLOURS[link.find("visual/material")
                                                             .get("name")])
            body = p.createMultiBody(0.0, col, vis)
            # Objects and floor only: the mask keeps them from the rays; pairs keep the
            # gripper off them (the masks alone let the palm touch link 7 on its flange).
            p.setCollisionFilterGroupMask(body, -1, _MOUNT_GROUP, _OBJECTS_GROUP)
            for j in range(-1, p.getNumJoints(self._gripper)):
                p.setCollisionFilterPair(self._gripper, body, j, -1, 0)
            self._arm_links.append((link.get("name"), body))
        # The constraint's frame on the gripper is the palm's link frame, given in the
        # base's inertial frame (pybullet's frame for a base).
        com, com_q = p.getDynamicsInfo(self._gripper, -1)[3:5]
        self._palm_com = (com, com_q)
        self._palm_in_com = p.invertTransform(com, com_q)
        # The gripper's links and masses (its weight on the flange: flange_load).
        self._finger_links = list(range(p.getNumJoints(self._gripper)))
        self._link_masses = [p.getDynamicsInfo(self._gripper, j)[0]
                             for j in [-1] + self._finger_links]
        self._flange = p.createConstraint(self._gripper, -1, -1, -1, p.JOINT_FIXED, (0, 0, 0),
                                          self._palm_in_com[0], (0, 0, 0),
                                          self._palm_in_com[1], (0, 0, 0, 1))
        p.changeConstraint(self._flange, maxForce=_FLANGE_FORCE)

    def _place_arm(self, palm_too):
        """Moves the arm's static links to its joints' pose (and the gripper's palm onto
        the flange, at rest, when ``palm_too``: a reset or a drawn pose). Every period
        the arm moves: pybullet's own functions, as in step (the client wrapper builds
        a partial on every call)."""
        p, poses, cid = self._p, self._arm.link_poses(), self._p._client
        place = pybullet.resetBasePositionAndOrientation
        for name, body in self._arm_links:
            position, orientation = poses[name]
            place(body, position, orientation, physicsClientId=cid)
        palm = self._arm.tip_pose()
        pybullet.changeConstraint(self._flange, palm[0], palm[1], maxForce=_FLANGE_FORCE,
                                  physicsClientId=cid)
        if palm_too:
            p.resetBasePositionAndOrientation(self._gripper,
                                              *p.multiplyTransforms(*palm, *self._palm_com))
            p.resetBaseVelocity(self._gripper, (0, 0, 0), (0, 0, 0))

    def _add_object(self, spec):
        p = self._p
        if spec.shape == "urdf":
            # Implicit cylinders: by default pybullet turns a URDF cylinder into a convex
            # hull with a collision margin, and a 90 mm pipe stood 1 mm above the floor.
            body = p.loadURDF(spec.urdf, flags=p.URDF_USE_IMPLICIT_CYLINDER)
            # pybullet places a body by its base's centre of mass (inertial frame); the
            # Backend speaks of the URDF link frame: keep the link -> inertial transform.
            info = p.getDynamicsInfo(body, -1)
            if tuple(info[3]) != (0.0, 0.0, 0.0) or tuple(info[4]) != (0.0, 0.0, 0.0, 1.0):
                self._inertial[body] = (info[3], info[4])
        else:
            if spec.shape == "box":
                half = [0.5 * s for s in spec.size]
                col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half)
                vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=spec.rgba)
            elif spec.shape == "cylinder":
                r, h = 0.5 * spec.size[0], spec.size[1]
                col = p.createCollisionShape(p.GEOM_CYLINDER, radius=r, height=h)
                vis = p.createVisualShape(p.GEOM_CYLINDER, radius=r, length=h, rgbaColor=spec.rgba)
            elif spec.shape == "sphere":
                r = 0.5 * spec.size[0]
                col = p.createCollisionShape(p.GEOM_SPHERE, radius=r)
                vis = p.createVisualShape(p.GEOM_SPHERE, radius=r, rgbaColor=spec.rgba)
            else:
                raise ValueError("unknown shape %r" % spec.shape)
            body = p.createMultiBody(0.0 if spec.fixed else spec.mass, col, vis)  # 0: static
        # Rolling and spinning friction rows only for sequential impulses: under the exact
        # MLCP solver the angular damping below carries the rolling resistance, and the
        # rows would cost ~10 us a step (15-18 % of it, holding the soup can). (Under
        # Bullet's friction cone the MLCP left them out of its problem: with and without
        # them the can's push, creep, pinch and hold jitter came out bit for bit equal;
        # with the cone off it solves them, test_object_validation.)
        rows = self.solver == "si"
        # An object at rest sleeps (Bullet's deactivation: still 2 s below its thresholds)
        # and wakes when anything touches it: resting objects cost the solver nothing.
        p.changeDynamics(body, -1, lateralFriction=P.OBJECT_FRICTION,
                         rollingFriction=P.OBJECT_ROLLING_FRICTION if rows else 0.0,
                         spinningFriction=P.OBJECT_SPINNING_FRICTION if rows else 0.0,
                         activationState=p.ACTIVATION_STATE_ENABLE_SLEEPING)
        info = p.getDynamicsInfo(body, -1)
        if info[0] > 0.0:
            # The exact MLCP solver has no rolling friction rows (above; a rolling can lost a
            # third of its speed in 20 s, against a stop in 4 s with sequential impulses),
            # so the rolling resistance is also an angular damping, as in the DART backend:
            # the torque of the weight's rolling resistance at OBJECT_ROLLING_REFERENCE_SPIN.
            # pybullet's damping scales the spin by (1 - d) per second: d = 1 - exp(-c / I).
            c = P.OBJECT_ROLLING_FRICTION * info[0] * -P.GRAVITY / P.OBJECT_ROLLING_REFERENCE_SPIN
            inertia = sum(info[2]) / 3.0
            p.changeDynamics(body, -1, angularDamping=1.0 - math.exp(-c / inertia))
        return body

    def _home_bodies(self):
        p = self._p
        for q_index in self._joints:
            p.resetJointState(self._gripper, q_index, 0.0, 0.0)
        for q_index, q in zip(self._mount, self.mount_home):
            p.resetJointState(self._gripper, q_index, q, 0.0)
        if self._arm is not None:
            self._arm.reset(self.mount_home)
            self._place_arm(palm_too=True)

    def _clear_engine_state(self):
        self._substeps = None  # step() sets the engine's substeps on its first call

    def close(self):
        if self._p is not None:
            self._p.disconnect()
            self._p = None

    def step(self, n=1):
        # The hot path calls pybullet's functions directly: BulletClient's __getattr__
        # builds a partial on every call (~1 us each).
        cid = self._p._client
        g = self._gripper
        if self.solver == "dantzig":
            meet = self._fingers_meet()
            if meet != self._sequential:
                self._use_sequential_impulses(meet)
        path = self._advance_arm(n) if self._arm is not None else None
        calls, substeps = (n, 1) if path is not None else (1, n)
        if substeps != self._substeps:
            self._substeps = substeps
            pybullet.setPhysicsEngineParameter(fixedTimeStep=substeps * self.timestep,
                                               numSubSteps=substeps, physicsClientId=cid)
            self._send_motors()
            self._mount_sent = None
        q, rates, extra = self._q, self._rates, self._torques
        springs = [extra[i] + spring_torque(q[i], rates[i]) for i in range(4)]
        carried = ()
        if self._palm_moves(path):
            given, carried = self._palm_drag()
            springs = [a + b for a, b in zip(springs, given)]
        mount = self._mount_command
        if self._mount and mount != self._mount_sent:  # forces over the substeps: see
            self._mount_sent = mount  # _send_motors
            pybullet.setJointMotorControlArray(g, self._mount, pybullet.VELOCITY_CONTROL,
                                               targetVelocities=mount[0],
                                               forces=[f / n for f in mount[1]],
                                               physicsClientId=cid)
        if path is not None:
            (x0, y0, z0), q0, (x1, y1, z1), q1 = path
        for k in range(1, calls + 1):
            if path is not None and k < calls:  # the palm's pose after substep k of n
                f = k / n
                pybullet.changeConstraint(
                    self._flange, (x0 + f * (x1 - x0), y0 + f * (y1 - y0), z0 + f * (z1 - z0)),
                    pybullet.getQuaternionSlerp(q0, q1, f), maxForce=_FLANGE_FORCE,
                    physicsClientId=cid)
            pybullet.setJointMotorControlArray(g, self._joints, pybullet.TORQUE_CONTROL,
                                               forces=springs, physicsClientId=cid)
            for link, force, at in carried:  # (external forces, too, last one call)
                pybullet.applyExternalForce(g, link, force, at, pybullet.WORLD_FRAME,
                                            physicsClientId=cid)
            t = time.perf_counter()
            pybullet.stepSimulation(physicsClientId=cid)
            self.engine_seconds += time.perf_counter() - t
        self._after_step(n)

    def _use_sequential_impulses(self, on):
        """The exact MLCP solver (``on`` False) or, while the fingers touch each other,
        sequential impulses (_SELF_CONTACT_GAP); each as pybullet would run it alone
        (pybullet prints two lines at each switch)."""
        p = self._p
        if on:
            p.setPhysicsEngineParameter(constraintSolverType=p.CONSTRAINT_SOLVER_LCP_SI,
                                        globalCFM=0.0, solverResidualThreshold=_SI_RESIDUAL,
                                        numSolverIterations=_SELF_CONTACT_ITERATIONS)
        else:
            p.setPhysicsEngineParameter(
                constraintSolverType=p.CONSTRAINT_SOLVER_LCP_DANTZIG, globalCFM=_DANTZIG_CFM,
                solverResidualThreshold=_PYBULLET_RESIDUAL,
                numSolverIterations=int(self._solver_iterations or _PYBULLET_ITERATIONS))
        self._sequential = on

    def _fingers_meet(self):
        """Whether any link of one finger is within _SELF_CONTACT_GAP of the other's."""
        g, cid, gap = self._gripper, self._p._client, _SELF_CONTACT_GAP
        return any(pybullet.getClosestPoints(g, g, gap, a, b, physicsClientId=cid)
                   for a, b in self._finger_pairs)

    def _palm_moves(self, path):
        if self._arm is not None:
            return path is not None
        return any(abs(v) > _STILL for v in self._mount_qd)

    def _palm_drag(self):
        """What the link damping takes from the palm's motion, given back: the finger
        joints' torques of the forces m k (1 + |v|) u, u the velocity the palm's motion
        gives a link's centre of mass (the damping then acts on the fingers' motion
        relative to the palm only, as a joint's does), and the forces that cancel the
        damping of the links the mount carries (the palm, a gantry's carriages; on an
        arm the palm is the floating base, held by the flange's constraint)."""
        g, cid, k = self._gripper, self._p._client, self._damping_rate
        states = pybullet.getLinkStates(g, self._joints + self._carried, computeLinkVelocity=1,
                                        physicsClientId=cid)
        if self._palm_state is None:  # an arm's palm: the floating base
            (vp, wp), cp = (pybullet.getBaseVelocity(g, physicsClientId=cid),
                            pybullet.getBasePositionAndOrientation(g, physicsClientId=cid)[0])
        else:
            s = states[self._palm_state]
            vp, wp, cp = s[6], s[7], s[0]

        def rate(m, v):  # pybullet's damping force per unit velocity: m k (1 + |v|)
            return m * k * (1.0 + math.sqrt(v[0] ** 2 + v[1] ** 2 + v[2] ** 2))

        forces = []
        for st, m in zip(states, self._finger_masses):
            c, v = st[0], st[6]
            r = (c[0] - cp[0], c[1] - cp[1], c[2] - cp[2])
            u = (vp[0] + wp[1] * r[2] - wp[2] * r[1], vp[1] + wp[2] * r[0] - wp[0] * r[2],
                 vp[2] + wp[0] * r[1] - wp[1] * r[0])
            f = rate(m, v)
            forces.append((c, (f * u[0], f * u[1], f * u[2])))
        torques = []
        for i, st in enumerate(states[:4]):  # joint i turns its link and (a base) the tip
            o, (x, y, z, w) = st[4], st[5]
            # the joints' axis: y of the child link's frame (its rotation's 2nd column)
            axis = (2.0 * (x * y - w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z + w * x))
            t = 0.0
            for c, f in forces[i:i + 2 - i % 2]:
                r = (c[0] - o[0], c[1] - o[1], c[2] - o[2])
                t += (axis[0] * (r[1] * f[2] - r[2] * f[1]) + axis[1] * (r[2] * f[0] - r[0] * f[2])
                      + axis[2] * (r[0] * f[1] - r[1] * f[0]))
            torques.append(t)
        carried = []
        for link, st, m in zip(self._carried, states[4:], self._carried_masses):
            v = st[6]
            f = rate(m, v)
            carried.append((link, (f * v[0], f * v[1], f * v[2]), st[0]))
        return torques, carried

    def _advance_arm(self, n):
        """Moves the prescribed arm on by the period of n steps, its links placed at the
        period's end. Returns the palm's path (start position and quaternion, end
        position and quaternion) when it moves: the flange's target then moves along
        it every substep (one call each); at rest, None (one call of n substeps)."""
        arm = self._arm
        start = arm.tip_pose()
        arm.command(self._mount_command[0])
        arm.advance(n * self.timestep)
        end = arm.tip_pose()
        if end == start:
            return None
        self._place_arm(palm_too=False)  # (the target's pose at the period's end)
        return start + end

    def _read_state(self):
        s = pybullet.getJointStates(self._gripper, self._state_joints,
                                    physicsClientId=self._p._client)
        self._q = (s[0][0], s[1][0], s[2][0], s[3][0])
        self._qd = (s[0][1], s[1][1], s[2][1], s[3][1])
        # pybullet reports a motor's impulse of the last substep divided by the whole
        # call's time step (n dt): n times too small at n substeps. Same for contacts.
        n = self._substeps or 1
        self._efforts = (n * s[0][3], n * s[1][3], n * s[2][3], n * s[3][3])
        if self._arm is not None:
            self._mount_q, self._mount_qd = self._arm.positions, self._arm.velocities
        else:
            self._mount_q = tuple(m[0] for m in s[4:])
            self._mount_qd = tuple(m[1] for m in s[4:])

    # --- gripper ------------------------------------------------------------
    def joint_efforts(self):
        return self._efforts

    def set_joint_torques(self, torques):
        self._torques = list(torques)

    def _command_motors(self, velocities, max_torques):
        self._motors = (list(velocities), list(max_torques))
        self._send_motors()

    def _send_motors(self):
        # pybullet turns a motor's force into an impulse over the whole step call,
        # then applies that impulse at every substep: divide by the substeps (without
        # this, a 0.02 N m friction held a spring of 0.04 N m at 10 substeps).
        velocities, limits = self._motors
        share = 1.0 / (self._substeps or 1)
        pybullet.setJointMotorControlArray(self._gripper, self._joints, pybullet.VELOCITY_CONTROL,
                                           targetVelocities=velocities,
                                           forces=[f * share for f in limits],
                                           physicsClientId=self._p._client)

    def proximity_distances(self, sensors=ALL_SENSORS):
        # rayTestBatch takes one parent link per call: one call per sensor link.
        cid = self._p._client
        out = [math.nan] * 4
        for i in sensors:
            starts, ends, link = self._rays[i]
            hits = pybullet.rayTestBatch(starts, ends, parentObjectUniqueId=self._gripper,
                                         parentLinkIndex=link, collisionFilterMask=_OBJECTS_GROUP,
                                         physicsClientId=cid)
            seen = [h[2] for h in hits if h[0] >= 0 and h[0] != self._gripper]
            out[i] = distance_from_fraction(min(seen)) if seen else math.inf
        return tuple(out)

    def contacts(self):
        out = []
        p = self._p
        n = self._substeps or 1
        for name, body in self._objects.items():
            for c in p.getContactPoints(self._gripper, body):
                out.append(Contact(self._link_names.get(c[3], str(c[3])), name, c[6], c[7],
                                   max(-c[8], 0.0), n * c[9]))  # n: see _read_state
        return out

    def floor_contacts(self):
        return [Contact(self._link_names.get(c[3], str(c[3])), "floor", c[6], c[7],
                        max(-c[8], 0.0), c[9])
                for surface in self._surfaces
                for c in self._p.getContactPoints(self._gripper, surface)]

    # --- mount --------------------------------------------------------------
    def set_mount_velocities(self, velocities, max_forces):
        self._mount_command = (tuple(velocities), tuple(max_forces))  # sent by step()

    def flange_load(self):
        if self._arm is None:
            return None
        # Quasi-static, as DART's: the gripper's weight and the contact forces on it,
        # about the palm's origin. (The constraint's own state, getConstraintState, is
        # the load at rest, but while its target moves it reported the palm pulled down
        # by 9 N as it rose at 0.1 m/s.)
        p, g, n = self._p, self._gripper, self._substeps or 1
        base = p.getBasePositionAndOrientation(g)[0]  # (its centre of mass)
        coms = [base] + [s[0] for s in p.getLinkStates(g, self._finger_links)]
        applied = [(com, (0.0, 0.0, m * P.GRAVITY)) for com, m in zip(coms, self._link_masses)]
        for c in p.getContactPoints(bodyA=g):
            if c[2] == g:  # the fingers on each other: inside the gripper
                continue
            # normal (along B's normal, onto A) and the two friction forces, all on A;
            # n: pybullet's contact forces are the last substep's over the call (_read_state)
            nf, normal, f1, d1, f2, d2 = c[9], c[7], c[10], c[11], c[12], c[13]
            applied.append((c[5], [n * (nf * normal[i] + f1 * d1[i] + f2 * d2[i])
                                   for i in range(3)]))
        return wrench_about(self._link_pose(names.PALM_LINK)[0], applied)

    def _link_pose(self, link):
        if self._arm is not None and link not in self._links:
            return self._arm.link_poses()[link]
        i = self._links[link]
        if i < 0:
            pose = self._p.getBasePositionAndOrientation(self._gripper)
            if self._arm is not None:  # a floating base's pose is its inertial frame's
                pose = self._p.multiplyTransforms(*pose, *self._palm_in_com)
            return pose
        s = self._p.getLinkState(self._gripper, i, computeForwardKinematics=True)
        return s[4], s[5]

    # --- objects ------------------------------------------------------------
    def object_pose(self, name):
        body = self._objects[name]  # (every period: pybullet's own functions, as in step)
        pose = pybullet.getBasePositionAndOrientation(body, physicsClientId=self._p._client)
        if body in self._inertial:  # link = inertial * (link -> inertial)^-1
            pose = pybullet.multiplyTransforms(*pose, *pybullet.invertTransform(
                *self._inertial[body]))
        return pose

    def set_object_pose(self, name, position, orientation=(0.0, 0.0, 0.0, 1.0)):
        body = self._objects[name]
        if body in self._inertial:
            position, orientation = self._p.multiplyTransforms(position, orientation,
                                                               *self._inertial[body])
        self._p.resetBasePositionAndOrientation(body, position, orientation)
        self._p.resetBaseVelocity(body, (0, 0, 0), (0, 0, 0))

    def object_velocity(self, name):  # (every step's object check)
        return pybullet.getBaseVelocity(self._objects[name], physicsClientId=self._p._client)

    # Bullet-only extras used by the picture tools.
    @property
    def client(self):
        return self._p


class PoseRenderer:
    """Draws recorded poses of any engine's run with pybullet's software renderer.

    Needs no display (ER_TINY_RENDERER in DIRECT mode). A DART run is drawn
    from its poses the same way, so filmstrips of both engines look alike.
    """

    def __init__(self, scene, width=320, height=240, model=DEFAULT_MODEL, mount=DEFAULT_MOUNT):
        self.width, self.height = width, height
        self._backend = BulletBackend(model=model, mount=mount)
        self._backend.load(scene)
        p = self._backend.client
        p.changeVisualShape(self._backend._floor, -1, rgbaColor=(0.85, 0.85, 0.8, 1))

    def draw(self, joints, mount, objects, target=(0.0, 0.0, 0.14), distance=0.42, yaw=90.0,
             pitch=-15.0):
        """RGB image (height x width x 3 uint8 numpy array) of one pose: finger and mount
        joint positions, objects' poses."""
        b = self._backend
        p = b.client
        for j, q in zip(b._joints + b._mount, tuple(joints) + tuple(mount)):
            p.resetJointState(b._gripper, j, q)
        if b._arm is not None:
            b._arm.reset(mount)
            b._place_arm(palm_too=True)
        for name, (xyz, quat) in objects.items():
            b.set_object_pose(name, xyz, quat)
        view = p.computeViewMatrixFromYawPitchRoll(target, distance, yaw, pitch, 0, 2)
        proj = p.computeProjectionMatrixFOV(50, self.width / self.height, 0.01, 5.0)
        img = p.getCameraImage(self.width, self.height, view, proj,
                               renderer=pybullet.ER_TINY_RENDERER)
        return np.asarray(img[2], dtype=np.uint8).reshape(self.height, self.width, 4)[:, :, :3]

    def close(self):
        self._backend.close()
