"""MuJoCo backend (the ``mujoco`` bindings). The only module that imports mujoco.

The world is one MjSpec built from the same generated URDFs as the other engines
(MuJoCo's own URDF import: links, joints, inertias, the collision geometry; a mesh
collides as its convex hull, so the mesh model's convex pieces are exactly its
collision), compiled once the scene's objects are in (_finish_load).

How each part of the Backend maps onto MuJoCo:

* finger and mount motors: constraint motors, as the other engines' (_add_motor):
  a tendon's friction loss, up to the core's torque limit, ties each joint to a
  drive turned at the commanded velocity;
* the springs: MuJoCo's joint stiffness about a spring reference placed so that the
  open stop carries params.SPRING_PRELOAD (as DART's rest position);
* an arm (model.mounts.ARMS): its links are mocap bodies placed where the prescribed
  arm (backends.prescribed) has them, the gripper's palm on a free joint welded to a
  mocap flange that follows the arm's at every substep (_hold_on_flange);
* the proximity sensors: mj_ray against the objects' and surfaces' geom group only
  (the gripper and the arm are in groups the rays do not see);
* friction: MuJoCo takes the higher-priority geom's friction; the surfaces rank
  over the objects over the fingers, so a contact gets the smaller coefficient of
  its pair, as DART's;
* divergence: MuJoCo resets a state whose accelerations go bad and counts a
  warning; a new warning of that kind, a non-finite state or the checks every
  engine runs raise PhysicsError.
"""
import importlib
import math
import os
import time
import xml.etree.ElementTree as ET

import mujoco
import numpy as np

from sake_sim.backends.base import Backend, Contact, PhysicsError, wrench_about
from sake_sim.backends.prescribed import PrescribedArm
from sake_sim.gripper import params as P
from sake_sim.model import build_urdf, names, sensors
from sake_sim.model.geometry import DEFAULT_MODEL
from sake_sim.model.mounts import ARMS, DEFAULT_MOUNT
from sake_sim.model.names import ALL_SENSORS
from sake_sim.model.sensors import distance_from_fraction

#: The motors' drives (_add_motor): the stiffness of their position servo on a 1 kg m^2
#: (1 kg) body, following the commanded velocity's integral (MuJoCo's intvelocity
#: actuator, critically damped), N m/rad or N/m. CHOSEN by measurement: a velocity
#: servo on the drive let a held lift sink at the load over its gain (1.4 mm/s at 1e4)
#: and a velocity gain above 1e4 upset the grasp; this servo's error does not add up
#: (the lift sinks 0.015 mm/s at 1e6, the constraint's own give), and a soup can held
#: 20 s after a 0.1 m lift stays where it was lifted to within 0.1 mm.
DRIVE_STIFFNESS = 1.0e6
#: The motors' friction constraints and the fingers' joint stops: time constant, s
#: (MuJoCo's advice: at least two steps) and impedance. CHOSEN by measurement: with the
#: motors at 0.99-0.999 they gave way under a held soup can's weight (lifted 0.1 m, the
#: can came 0.054 m up and slid to 0.046 over 20 s); at 0.9999-0.99999 it came 0.094 m
#: up and crept 2 mm. MuJoCo's default stops (0.02 s, 0.9-0.95) let a tip driven closed
#: at 2 N m through its stop by 0.5 rad.
STIFF_TIME_CONSTANT = 2.0 * P.PHYSICS_TIMESTEP
STIFF_IMPEDANCE = (0.9999, 0.99999, 0.001, 0.5, 2.0)
#: Solver and contact settings. CHOSEN by measurement on the standard soup-can trial
#: (run_trial, seed 0) and the learning environment's wrapped grasp: Newton (MuJoCo's
#: default), an elliptic friction cone, 50 iterations to 1e-8 (SAKE's model: 1000 and
#: 1e-14, the same figures here). MuJoCo's default contacts (solref 0.02 s, solimp
#: 0.9-0.95, impratio 1) let the fingers sink 11.8 mm into the can and it slipped 34 mm
#: in the lift; stiff ones (0.99-0.999) sank 0.1-0.2 mm and slipped 0.1 mm. Their time
#: constant: at 2 ms (two steps, the least MuJoCo advises) the contacts of a low wrapped
#: grasp chattered (made and lost 51 times in the close, the can touched by one link of
#: each finger at the lift: grasp quality 0), at 3 ms half as often (quality 0.19, slip
#: 0.14 mm, 0.11 mm deep), at 10 ms 0.8 mm deep. impratio 100 (SAKE's) held two
#: fingertips pressed together level (0.0006 rad apart; 0.0019 at impratio 1).
ITERATIONS = 50
TOLERANCE = 1e-8
IMPRATIO = 100.0
CONTACT_SOLREF = (3.0 * P.PHYSICS_TIMESTEP, 1.0)
CONTACT_SOLIMP = (0.99, 0.999, 0.001, 0.5, 2.0)
#: Geom groups: what the rays see (objects, floor, table), the gripper, an arm's links.
SEEN, GRIPPER_GROUP, ARM_GROUP = 0, 3, 4
SLEEP = True
#: The mocap body an arm's flange is (_hold_on_flange).
FLANGE = "flange"
#: Collision bits: the gripper touches everything but the arm; the arm's links touch the
#: objects only (the arm's base stands on the floor).
_GRIPPER_BITS, _OBJECT_BITS, _SURFACE_BITS, _ARM_BITS = 1, 3, 1, 2
#: Friction priorities (module docstring): the surfaces' coefficient wins, then the
#: objects'.
_SURFACE_PRIORITY, _OBJECT_PRIORITY = 2, 1


def _geom_type(shape):
    return {"box": mujoco.mjtGeom.mjGEOM_BOX, "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER,
            "sphere": mujoco.mjtGeom.mjGEOM_SPHERE}[shape]


def _half_sizes(spec):
    if spec.shape == "box":
        return [0.5 * v for v in spec.size]
    if spec.shape == "cylinder":
        return [0.5 * spec.size[0], 0.5 * spec.size[1], 0.0]
    return [0.5 * spec.size[0], 0.0, 0.0]


def _tree_roots(spec):
    """The bodies that start a moving kinematic tree (the first with a joint below
    bodies without one): where MuJoCo takes a sleep policy."""
    def moving_below(body):
        for child in body.bodies:
            if child.joints:
                yield child
            else:
                yield from moving_below(child)
    return list(moving_below(spec.worldbody))


def _quat_wxyz(q):
    x, y, z, w = q
    return [w, x, y, z]


class MujocoBackend(Backend):
    name = "mujoco"

    def __init__(self, timestep=P.PHYSICS_TIMESTEP, model=DEFAULT_MODEL, mount=DEFAULT_MOUNT,
                 gui=False):
        super().__init__(timestep, model, mount)
        if gui and not os.environ.get("DISPLAY"):
            raise ValueError("gui needs a display, and DISPLAY is not set; run headless "
                             "(gui:=false) or start an X server")
        self._gui = gui
        self._viewer = None
        self._m = self._d = None
        self._arm = None

    # --- life cycle ---------------------------------------------------------
    def _new_world(self):
        """The world starts as the gripper's model: MuJoCo's URDF import makes the URDF's
        root a body of the world (under an arm, the flange's gripper, its palm the root);
        _add_gripper places it."""
        arm = self.mount in ARMS
        s = mujoco.MjSpec.from_file(build_urdf.flange_gripper_urdf_path(self.model) if arm
                                    else self.urdf_path)
        s.compiler.fusestatic = False  # (the mount's root and fixed objects stay bodies)
        s.option.timestep = self.timestep
        s.option.gravity = [0.0, 0.0, P.GRAVITY]
        s.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        s.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
        s.option.impratio = IMPRATIO
        s.option.iterations = ITERATIONS
        s.option.tolerance = TOLERANCE
        # Dense: MuJoCo's sparse Jacobians (its choice from 60 DOFs, a soup can and eight
        # resting objects here) threw the grasped can off at 100+ m/s within a second of
        # the close, every time, with or without resting objects when forced; dense never.
        s.option.jacobian = mujoco.mjtJacobian.mjJAC_DENSE
        if SLEEP:  # objects at rest sleep (their trees), and wake when touched
            s.option.enableflags |= int(mujoco.mjtEnableBit.mjENBL_SLEEP)
        self._spec = s
        self._surface_geoms = []

    def _add_surfaces(self, table):
        w = self._spec.worldbody
        self._surface_geoms.append(self._static_geom(
            w, "floor", mujoco.mjtGeom.mjGEOM_PLANE, [5.0, 5.0, 0.1], (0.0, 0.0, 0.0)))
        if table is not None:
            self._surface_geoms.append(self._static_geom(
                w, "table", mujoco.mjtGeom.mjGEOM_BOX, [0.5 * v for v in table.size],
                table.centre, table.rgba))

    @staticmethod
    def _static_geom(body, name, kind, size, pos, rgba=None):
        g = body.add_geom(name=name, type=kind, size=size, pos=list(pos), group=SEEN,
                          contype=_SURFACE_BITS, conaffinity=_SURFACE_BITS,
                          priority=_SURFACE_PRIORITY)
        g.friction[0] = P.FLOOR_FRICTION
        if rgba is not None:
            g.rgba = list(rgba)
        return name

    def _add_gripper(self, root):
        s = self._spec
        top = s.worldbody.first_body()  # the URDF's root link
        if self.mount in ARMS:
            self._arm = PrescribedArm(self.urdf_path, names.PALM_LINK, root)
            self._hold_on_flange(top)
            self._add_arm_links()
        else:
            top.pos = list(root)
        for j, segment in zip(names.FINGER_JOINTS, names.SEGMENTS * 2):
            self._set_up_finger_joint(s.joint(j), segment)
        for name in self.mount_joints:
            if self._arm is None:
                self._add_motor(name, s.joint(name).type)
        for body in _tree_roots(s):  # the gripper, its mount and the drives stay awake
            body.sleep = mujoco.mjtSleepPolicy.mjSLEEP_NEVER
        for link in names.GRIPPER_LINKS:
            for g in s.body(link).geoms:
                g.group, g.contype, g.conaffinity = GRIPPER_GROUP, _GRIPPER_BITS, _GRIPPER_BITS
                g.friction[0] = P.FINGER_FRICTION

    def _set_up_finger_joint(self, joint, segment):
        rate = P.BASE_SPRING_RATE if segment == "base" else P.TIP_SPRING_RATE
        joint.stiffness = [rate, 0.0, 0.0]  # (MuJoCo 4: linear, then nonlinear terms)
        joint.springref = P.SPRING_REST_ANGLE - P.SPRING_PRELOAD / rate
        joint.damping = [P.JOINT_DAMPING, 0.0, 0.0]
        joint.range = [P.JOINT_LOWER, P.JOINT_UPPER]
        joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
        joint.solref_limit = [STIFF_TIME_CONSTANT, 1.0]
        joint.solimp_limit = list(STIFF_IMPEDANCE)
        self._add_motor(joint.name, mujoco.mjtJoint.mjJNT_HINGE)

    def _add_motor(self, joint, kind):
        """A velocity motor with a torque (or force) limit on ``joint``, solved by MuJoCo's
        constraint solver as Bullet's and DART's motors are by theirs: a fixed tendon
        (the joint minus a drive joint) with friction loss up to the limit, the drive a
        1 kg m^2 body on a joint of its own turned at the commanded velocity by a stiff,
        unlimited servo (DRIVE_STIFFNESS). A force-limited velocity actuator on
        the joint itself oscillated: once clamped, its force on a 25 g link changed the
        speed by 100 rad/s a step, with no implicit damping to stop it."""
        s = self._spec
        drive = s.worldbody.add_body(name=joint + "_drive", pos=[0.0, 0.0, -1.0])
        drive.explicitinertial, drive.mass, drive.inertia = True, 1.0, [1.0, 1.0, 1.0]
        drive.add_joint(name=joint + "_drive", type=kind)
        a = s.add_actuator(name=joint + "_drive", target=joint + "_drive",
                           trntype=mujoco.mjtTrn.mjTRN_JOINT)
        a.set_to_intvelocity(kp=DRIVE_STIFFNESS, dampratio=1.0)
        tendon = s.add_tendon(name=joint + "_motor")
        tendon.wrap_joint(joint, 1.0)
        tendon.wrap_joint(joint + "_drive", -1.0)
        tendon.frictionloss = 0.0  # the limit, set every period (step, set_mount_velocities)
        tendon.solref_friction = [STIFF_TIME_CONSTANT, 1.0]
        tendon.solimp_friction = list(STIFF_IMPEDANCE)

    def _hold_on_flange(self, palm):
        """The palm on a free joint, welded to a mocap body placed where the flange is
        (_place_arm). A mocap palm would carry the fingers without giving them its
        velocity, and a lifted can slid out of them: contacts' friction acts on the
        bodies' velocities."""
        s = self._spec
        palm.add_freejoint()
        s.worldbody.add_body(name=FLANGE, mocap=True)
        weld = s.add_equality(type=mujoco.mjtEq.mjEQ_WELD, objtype=mujoco.mjtObj.mjOBJ_BODY,
                              name1=palm.name, name2=FLANGE)
        weld.solref, weld.solimp = [STIFF_TIME_CONSTANT, 1.0], list(STIFF_IMPEDANCE)

    def _add_arm_links(self):
        """The arm's links as mocap bodies with their convex hulls (urdf/meshes), moved to
        the prescribed arm's pose every period."""
        s = self._spec
        for link in ET.parse(build_urdf.arm_urdf_path()).getroot().findall("link"):
            mesh = link.find("collision/geometry/mesh")
            body = s.worldbody.add_body(name=link.get("name"), mocap=True)
            if mesh is None:
                continue
            s.add_mesh(name=link.get("name") + "_hull",
                       file=os.path.join(build_urdf.URDF_DIR, mesh.get("filename")))
            body.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname=link.get("name") + "_hull",
                          group=ARM_GROUP, contype=_ARM_BITS, conaffinity=_ARM_BITS)

    def _add_object(self, spec):
        w = self._spec.worldbody
        if spec.shape == "urdf":
            child = mujoco.MjSpec.from_file(spec.urdf)
            body = w.add_frame().attach_body(child.worldbody.first_body(), spec.name + "/", "")
        else:
            body = w.add_body(name=spec.name + "/")
            g = body.add_geom(type=_geom_type(spec.shape), size=_half_sizes(spec),
                              rgba=list(spec.rgba))
            if not spec.fixed:
                g.mass = spec.mass
        if not spec.fixed:
            body.add_freejoint()
        for g in body.geoms:
            g.group, g.contype, g.conaffinity = SEEN, _OBJECT_BITS, _OBJECT_BITS
            g.priority = _OBJECT_PRIORITY
            g.friction[0] = P.OBJECT_FRICTION
        return body.name

    def _finish_load(self):
        for g in self._spec.geoms:
            g.solref, g.solimp = list(CONTACT_SOLREF), list(CONTACT_SOLIMP)
        self._m = m = self._spec.compile()
        self._d = mujoco.MjData(m)
        self._index_gripper(m)
        self._index_objects(m)
        self._rays = [(m.body(link).id, np.array([a for a, _ in rays]),
                       np.array([b for _, b in rays]))
                      for link, rays in sensors.link_rays(self.model)]
        self._seen = np.array([1 if g == SEEN else 0 for g in range(6)], dtype=np.uint8)
        self._hit = np.zeros(1, dtype=np.int32)
        if self._gui:  # MuJoCo's own viewer, in a thread of its own
            self._viewer = importlib.import_module("mujoco.viewer").launch_passive(m, self._d)

    def _index_gripper(self, m):
        joint = [m.joint(j) for j in names.FINGER_JOINTS]
        self._finger_qpos = [int(j.qposadr[0]) for j in joint]
        self._finger_dofs = [int(j.dofadr[0]) for j in joint]
        self._finger_motors = [m.tendon(j + "_motor").id for j in names.FINGER_JOINTS]
        self._finger_drives = [m.actuator(j + "_drive").id for j in names.FINGER_JOINTS]
        self._finger_drive_dofs = [int(m.joint(j + "_drive").dofadr[0])
                                   for j in names.FINGER_JOINTS]
        own = [] if self._arm is not None else list(self.mount_joints)
        self._mount_qpos = [int(m.joint(j).qposadr[0]) for j in own]
        self._mount_dofs = [int(m.joint(j).dofadr[0]) for j in own]
        self._mount_motors = [m.tendon(j + "_motor").id for j in own]
        self._mount_drives = [m.actuator(j + "_drive").id for j in own]
        efforts = {j.get("name"): float(j.find("limit").get("effort"))
                   for j in ET.parse(self.urdf_path).getroot().findall("joint")
                   if j.find("limit") is not None}
        self._mount_limits = [efforts[j] for j in own]  # the URDF's effort, as Bullet's
        self._link_body = {link: m.body(link).id for link in names.GRIPPER_LINKS}
        self._palm_body = m.body(names.PALM_LINK).id
        self._gripper_geoms = {g: m.body(int(m.geom_bodyid[g])).name for g in range(m.ngeom)
                               if int(m.geom_bodyid[g]) in self._link_body.values()}
        if self._arm is not None:
            self._palm_mocap = int(m.body_mocapid[m.body(FLANGE).id])
            self._palm_qpos = int(m.jnt_qposadr[int(m.body_jntadr[self._palm_body])])
            self._arm_mocap = {name: int(m.body_mocapid[m.body(name).id])
                               for name in self._arm.link_poses()}

    def _index_objects(self, m):
        self._object_body, self._object_qpos, self._object_dof = {}, {}, {}
        self._object_geoms = {}
        for name, body_name in list(self._objects.items()):
            b = m.body(body_name)
            self._object_body[name] = b.id
            if m.body_jntnum[b.id]:
                j = int(m.body_jntadr[b.id])
                self._object_qpos[name] = int(m.jnt_qposadr[j])
                self._object_dof[name] = int(m.jnt_dofadr[j])
                # No rolling resistance with condim 3: damp the free joint's rotation
                # (its last three DOFs) to the torque of params' rolling resistance at
                # OBJECT_ROLLING_REFERENCE_SPIN, as the DART backend does.
                damping = (P.OBJECT_ROLLING_FRICTION * float(m.body_subtreemass[b.id])
                           * -P.GRAVITY / P.OBJECT_ROLLING_REFERENCE_SPIN)
                dof = self._object_dof[name]
                m.dof_damping[dof + 3:dof + 6] = damping
            for g in range(m.ngeom):
                if int(m.body_rootid[int(m.geom_bodyid[g])]) == b.id:
                    self._object_geoms[g] = name
        self._surface_ids = {m.geom(n).id for n in self._surface_geoms}

    def _home_bodies(self):
        m, d = self._m, self._d
        mujoco.mj_resetData(m, d)
        for i, q in zip(self._mount_qpos, self.mount_home):
            d.qpos[i] = q
        if self._arm is not None:
            self._arm.reset(self.mount_home)
            palm = self._arm.tip_pose()
            self._place_arm(palm)
            d.qpos[self._palm_qpos:self._palm_qpos + 3] = palm[0]
            d.qpos[self._palm_qpos + 3:self._palm_qpos + 7] = _quat_wxyz(palm[1])
        # kinematics only: the objects are not placed yet (at the origin, all of them:
        # a collision pass now found 3,763 contacts among 64 objects)
        mujoco.mj_kinematics(m, d)
        self._warnings = self._bad_accelerations()

    def _clear_engine_state(self):
        self._motor_limits = None
        self._mount_command = ((0.0,) * len(self._mount_motors), ())

    def _place_arm(self, palm):
        d = self._d
        for name, (position, orientation) in self._arm.link_poses().items():
            k = self._arm_mocap[name]
            d.mocap_pos[k], d.mocap_quat[k] = position, _quat_wxyz(orientation)
        d.mocap_pos[self._palm_mocap] = palm[0]
        d.mocap_quat[self._palm_mocap] = _quat_wxyz(palm[1])

    def close(self):
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None
        self._m = self._d = None

    def step(self, n=1):
        m, d = self._m, self._d
        velocities, limits = self._motors
        d.ctrl[self._finger_drives] = velocities
        if limits != self._motor_limits:
            self._motor_limits = limits
            m.tendon_frictionloss[self._finger_motors] = limits
        d.qfrc_applied[self._finger_dofs] = self._torques
        t = time.perf_counter()
        if self._arm is not None:
            self._step_on_arm(n)
        else:
            d.ctrl[self._mount_drives] = self._mount_command[0]
            mujoco.mj_step(m, d, n)
        self.engine_seconds += time.perf_counter() - t
        if self._bad_accelerations() != self._warnings:
            self._warnings = self._bad_accelerations()
            raise PhysicsError("%s diverged at t=%.3f s: MuJoCo reset a state with bad "
                               "accelerations" % (self.name, self.time))
        if self._viewer is not None:
            self._viewer.sync()
        self._after_step(n)

    def _step_on_arm(self, n):
        """The arm advanced by the period; the palm on the flange at every substep (the
        flange's pose interpolated along the period, as Bullet's flange target)."""
        arm, d = self._arm, self._d
        start = arm.tip_pose()
        arm.command(self._mount_command[0])
        arm.advance(n * self.timestep)
        end = arm.tip_pose()
        if end == start:
            mujoco.mj_step(self._m, d, n)
            return
        self._place_arm(start)
        q0, q1 = np.array(_quat_wxyz(start[1])), np.array(_quat_wxyz(end[1]))
        p0, p1 = np.array(start[0]), np.array(end[0])
        for k in range(1, n + 1):
            f = k / n
            d.mocap_pos[self._palm_mocap] = p0 + f * (p1 - p0)
            q = q0 + f * (q1 - q0)
            d.mocap_quat[self._palm_mocap] = q / np.linalg.norm(q)
            mujoco.mj_step(self._m, d)
        self._place_arm(end)

    def _bad_accelerations(self):
        return int(self._d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number)

    def _read_state(self):
        d = self._d
        self._q = tuple(d.qpos[self._finger_qpos].tolist())
        self._qd = tuple(d.qvel[self._finger_dofs].tolist())
        if self._arm is not None:
            self._mount_q, self._mount_qd = self._arm.positions, self._arm.velocities
        else:
            self._mount_q = tuple(d.qpos[self._mount_qpos].tolist())
            self._mount_qd = tuple(d.qvel[self._mount_dofs].tolist())

    # --- gripper ------------------------------------------------------------
    def joint_efforts(self):
        # the motor's friction force on the finger: minus its reaction on the drive,
        # the only constraint force on that joint
        return tuple((-self._d.qfrc_constraint[self._finger_drive_dofs]).tolist())

    def set_joint_torques(self, torques):
        self._torques = list(torques)

    def _command_motors(self, velocities, max_torques):
        self._motors = (tuple(velocities), tuple(max_torques))  # sent by step()

    def proximity_distances(self, sensors=ALL_SENSORS):
        m, d = self._m, self._d
        out = [math.nan] * 4
        for i in sensors:
            body, starts, ends = self._rays[i]
            R, p = d.xmat[body].reshape(3, 3), d.xpos[body]
            best = math.inf
            for a, b in zip(starts @ R.T + p, ends @ R.T + p):
                f = mujoco.mj_ray(m, d, a, b - a, self._seen, 1, -1, self._hit)
                if 0.0 <= f < best:
                    best = f
            out[i] = distance_from_fraction(best) if best <= 1.0 else math.inf
        return tuple(out)

    def _gripper_contacts(self):
        """(contact index, gripper link, other geom, normal out of the other geom)."""
        d = self._d
        for i in range(d.ncon):
            c = d.contact[i]
            g1, g2 = int(c.geom1), int(c.geom2)
            normal = c.frame[:3]  # from geom1 towards geom2
            if g1 in self._gripper_geoms and g2 not in self._gripper_geoms:
                yield i, self._gripper_geoms[g1], g2, -normal, c
            elif g2 in self._gripper_geoms and g1 not in self._gripper_geoms:
                yield i, self._gripper_geoms[g2], g1, normal, c

    def contacts(self):
        out, force = [], np.zeros(6)
        for i, link, other, normal, c in self._gripper_contacts():
            if other in self._object_geoms:
                mujoco.mj_contactForce(self._m, self._d, i, force)
                out.append(Contact(link, self._object_geoms[other], tuple(c.pos.tolist()),
                                   tuple(normal.tolist()), max(-float(c.dist), 0.0),
                                   abs(float(force[0]))))
        return out

    def floor_contacts(self):
        return [Contact(link, "floor", tuple(c.pos.tolist()), tuple(normal.tolist()),
                        max(-float(c.dist), 0.0), None)
                for _, link, other, normal, c in self._gripper_contacts()
                if other in self._surface_ids]

    # --- mount --------------------------------------------------------------
    def set_mount_velocities(self, velocities, max_forces):
        self._mount_command = (tuple(velocities), tuple(max_forces))
        if self._arm is None and self._m is not None:
            self._m.tendon_frictionloss[self._mount_motors] = max_forces

    def flange_load(self):
        """Quasi-static, as the other engines': the gripper's weight and the contact
        forces on it, about the palm's origin."""
        if self._arm is None:
            return None
        m, d = self._m, self._d
        bodies = list(self._link_body.values())
        applied = [(d.xipos[b].tolist(), (0.0, 0.0, float(m.body_mass[b]) * P.GRAVITY))
                   for b in bodies]
        force = np.zeros(6)
        for i, _, _, normal, c in self._gripper_contacts():
            mujoco.mj_contactForce(m, d, i, force)
            frame = c.frame.reshape(3, 3)
            world = force[:3] @ frame  # on geom2 from geom1, in the world
            sign = 1.0 if np.dot(frame[0], normal) > 0 else -1.0  # onto the gripper
            applied.append((c.pos.tolist(), (sign * world).tolist()))
        return wrench_about(d.xpos[self._palm_body].tolist(), applied)

    def _link_pose(self, link):
        if self._arm is not None and link not in self._link_body:
            return self._arm.link_poses()[link]
        d, b = self._d, self._m.body(link).id
        w, x, y, z = d.xquat[b].tolist()
        return tuple(d.xpos[b].tolist()), (x, y, z, w)

    # --- objects ------------------------------------------------------------
    def object_pose(self, name):
        d, b = self._d, self._object_body[name]
        w, x, y, z = d.xquat[b].tolist()
        return tuple(d.xpos[b].tolist()), (x, y, z, w)

    def _object_motion(self, name):
        if name not in self._object_qpos:
            return super()._object_motion(name)
        d, i, k = self._d, self._object_qpos[name], self._object_dof[name]
        v = d.qvel[k:k + 6].tolist()  # linear (world), angular (the body's frame)
        return d.qpos[i:i + 3].tolist(), v[:3], v[3:]

    def asleep(self, name):
        return not self._d.body_awake[self._object_body[name]]

    def object_velocity(self, name):
        if name not in self._object_dof:
            return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
        d, k, b = self._d, self._object_dof[name], self._object_body[name]
        v = d.qvel[k:k + 6]
        R = d.xmat[b].reshape(3, 3)
        return tuple(v[:3].tolist()), tuple((R @ v[3:]).tolist())

    def set_object_pose(self, name, position, orientation=(0.0, 0.0, 0.0, 1.0)):
        m, d = self._m, self._d
        if name in self._object_qpos:
            i, k = self._object_qpos[name], self._object_dof[name]
            d.qpos[i:i + 3] = position
            d.qpos[i + 3:i + 7] = _quat_wxyz(orientation)
            d.qvel[k:k + 6] = 0.0
        else:  # a fixed object: its body's place in the model
            b = self._object_body[name]
            m.body_pos[b], m.body_quat[b] = position, _quat_wxyz(orientation)
        mujoco.mj_kinematics(m, d)

