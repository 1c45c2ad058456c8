"""The arm's kinematics from its URDF, by Orocos KDL (Debian's python3-pykdl).

The URDF's chain from a root link to a tip link becomes a KDL chain (what ROS's
kdl_parser does; kdl_parser_py is not in Debian); forward kinematics and
inverse kinematics are KDL's solvers (ChainFkSolverPos_recursive,
ChainIkSolverPos_NR_JL), not ours; so are the links' frames along the chain and
the joint torques a motion and a load at the tip need (ChainIdSolver_RNE, over
the URDF's link inertias).
"""
import functools
import math
import xml.etree.ElementTree as ET

import PyKDL as KDL

from sake_sim.gripper import params as P

#: IK: KDL's Newton-Raphson position solver within the joints' limits
#: (ChainIkSolverPos_NR_JL over the pseudo-inverse velocity solver), which weighs
#: the pose error's twist (m, rad) as it is. CHOSEN: stops below 1e-6 (1 um, 1 urad),
#: after at most 100 iterations (KDL's defaults); seeded from the last solution it
#: needs two or three. (KDL's Levenberg-Marquardt solver weighs rotation 0.01 by
#: default and left the palm tilted by up to 0.9 deg; its weighted form crashes in
#: the Python binding.)
IK_TOLERANCE = 1e-6
IK_ITERATIONS = 100
#: Gravity along the chain root's z, m/s^2 (an arm's base stands upright: params).
GRAVITY = P.GRAVITY


def _frame(origin):
    xyz = [0.0, 0.0, 0.0]
    rpy = [0.0, 0.0, 0.0]
    if origin is not None:
        xyz = [float(v) for v in origin.get("xyz", "0 0 0").split()]
        rpy = [float(v) for v in origin.get("rpy", "0 0 0").split()]
    return KDL.Frame(KDL.Rotation.RPY(*rpy), KDL.Vector(*xyz))


def _inertia(link):
    """A URDF link's <inertial> as KDL's RigidBodyInertia (zero without one)."""
    inertial = link.find("inertial") if link is not None else None
    if inertial is None:
        return KDL.RigidBodyInertia()
    origin = inertial.find("origin")
    if origin is not None and any(float(v) for v in origin.get("rpy", "0 0 0").split()):
        raise ValueError("link %s: an inertial frame turned from the link's is not supported"
                         % link.get("name"))
    m = float(inertial.find("mass").get("value"))
    i = {k: float(v) for k, v in inertial.find("inertia").attrib.items()}
    # RigidBodyInertia(m, c, Ic): Ic about the centre of mass c, in the link's axes.
    return KDL.RigidBodyInertia(m, _frame(origin).p, KDL.RotationalInertia(
        i["ixx"], i["iyy"], i["izz"], i["ixy"], i["ixz"], i["iyz"]))


def chain_from_urdf(path, root, tip, text=None, massless=()):
    """(KDL.Chain, [movable joint names], [(lower, upper)]) from ``root`` to ``tip`` of
    the URDF file ``path`` (or the URDF ``text``, e.g. robot_description); each segment
    carries its child link's inertia, but for the links in ``massless``."""
    tree = ET.fromstring(text) if text is not None else ET.parse(path).getroot()
    links = {l.get("name"): l for l in tree.findall("link")}
    joints = {j.find("child").get("link"): j for j in tree.findall("joint")}
    path_joints = []
    link = tip
    while link != root:
        if link not in joints:
            raise ValueError("%s: no chain from %s to %s" % (path, root, tip))
        path_joints.append(joints[link])
        link = joints[link].find("parent").get("link")
    chain = KDL.Chain()
    names, limits = [], []
    for j in reversed(path_joints):
        f = _frame(j.find("origin"))
        kind = j.get("type")
        if kind == "fixed":
            joint = KDL.Joint(j.get("name"), KDL.Joint.Fixed)
        else:
            axis = [float(v) for v in j.find("axis").get("xyz").split()]
            jt = KDL.Joint.RotAxis if kind in ("revolute", "continuous") else KDL.Joint.TransAxis
            joint = KDL.Joint(j.get("name"), f.p, f.M * KDL.Vector(*axis), jt)
            names.append(j.get("name"))
            lim = j.find("limit")
            limits.append((float(lim.get("lower")), float(lim.get("upper")))
                          if lim is not None and kind != "continuous" else (-math.inf, math.inf))
        child = j.find("child").get("link")
        inertia = KDL.RigidBodyInertia() if child in massless else _inertia(links.get(child))
        chain.addSegment(KDL.Segment(child, joint, f, inertia))
    return chain, names, limits


class Kinematics:
    """Palm pose <-> joint angles of one chain (positions in the chain root's frame, m;
    rotations as 3x3 row lists). One thread's at a time, as KDL's solvers are (they
    keep their working state between calls, and so do the frames here)."""

    def __init__(self, path, root, tip, text=None, massless=()):
        self.chain, self.joints, self.limits = chain_from_urdf(path, root, tip, text, massless)
        self._n = self.chain.getNrOfJoints()
        self._fk = KDL.ChainFkSolverPos_recursive(self.chain)
        self._id = KDL.ChainIdSolver_RNE(self.chain, KDL.Vector(0.0, 0.0, GRAVITY))
        self._ik_velocity = KDL.ChainIkSolverVel_pinv(self.chain)
        lower, upper = KDL.JntArray(self._n), KDL.JntArray(self._n)
        for i, (lo, hi) in enumerate(self.limits):
            lower[i], upper[i] = max(lo, -1e3), min(hi, 1e3)
        self._ik = KDL.ChainIkSolverPos_NR_JL(self.chain, lower, upper, self._fk,
                                              self._ik_velocity, IK_ITERATIONS, IK_TOLERANCE)
        # link_poses' frames, one per segment, refilled in place: a prescribed arm's
        # links are placed every period it moves (each binding call costs ~1 us here).
        self._segments = [(self.chain.getSegment(k).getName(), KDL.Frame())
                          for k in range(self.chain.getNrOfSegments())]
        self._unloaded = [KDL.Wrench() for _ in range(self.chain.getNrOfSegments() - 1)]
        self._joints_in = [KDL.JntArray(self._n) for _ in range(3)]
        self._torques_out, self._tip_frame = KDL.JntArray(self._n), KDL.Frame()

    def _array(self, q):
        a = KDL.JntArray(self._n)
        for i, v in enumerate(q):
            a[i] = v
        return a

    def link_poses(self, q):
        """(link name, position, quaternion (x, y, z, w)) of every link along the chain
        after the root, root to tip, for joint angles ``q``."""
        a, out, fk = self._array(q), [], self._fk
        for k, (name, f) in enumerate(self._segments, 1):
            fk.JntToCart(a, f, k)
            p = f.p
            out.append((name, (p[0], p[1], p[2]), f.M.GetQuaternion()))
        return out

    def torques(self, q, qd, qdd, force=(0.0, 0.0, 0.0), torque=(0.0, 0.0, 0.0)):
        """Joint torques (N m) the motion q, qd, qdd needs under gravity (world -z along
        the root's z) with a load on the tip: ``force`` (N) and ``torque`` (N m, about
        the tip frame's origin), both in the root's frame, acting on the tip."""
        a_q, a_qd, a_qdd = self._joints_in  # (refilled: once a period while the arm moves)
        for i in range(self._n):
            a_q[i], a_qd[i], a_qdd[i] = q[i], qd[i], qdd[i]
        tip, out = self._tip_frame, self._torques_out
        self._fk.JntToCart(a_q, tip)
        # RNE takes each segment's external wrench in that segment's frame.
        load = tip.M.Inverse() * KDL.Wrench(KDL.Vector(*force), KDL.Vector(*torque))
        self._id.CartToJnt(a_q, a_qd, a_qdd, self._unloaded + [load], out)
        return tuple(out[i] for i in range(self._n))

    def _tip(self, q):
        f = KDL.Frame()
        self._fk.JntToCart(self._array(q), f)
        return f

    def forward_pose(self, q):
        """(position (x, y, z), quaternion (x, y, z, w)) of the tip for joint angles q."""
        f = self._tip(q)
        return (f.p[0], f.p[1], f.p[2]), f.M.GetQuaternion()

    def forward(self, q):
        """(position (x, y, z), rotation rows) of the tip for joint angles ``q``."""
        f = self._tip(q)
        return (f.p[0], f.p[1], f.p[2]), [[f.M[r, c] for c in range(3)] for r in range(3)]

    def inverse(self, position, rotation, seed):
        """Joint angles putting the tip at ``position`` with ``rotation``, the solution
        KDL finds from ``seed``; None if it finds none within the joints' limits."""
        R = KDL.Rotation(*[rotation[r][c] for r in range(3) for c in range(3)])
        goal = KDL.Frame(R, KDL.Vector(*position))
        out = KDL.JntArray(self._n)
        if self._ik.CartToJnt(self._array(seed), goal, out) < 0:
            return None
        q = tuple(out[i] for i in range(self._n))
        p, _ = self.forward(q)
        if math.dist(p, position) > 1e-4:  # KDL gave up short of it (0.1 mm)
            return None
        if any(not lo - 1e-9 <= v <= hi + 1e-9 for v, (lo, hi) in zip(q, self.limits)):
            return None
        return q


@functools.lru_cache(maxsize=8)
def for_urdf(path, root, tip, massless=()):
    return Kinematics(path, root, tip, massless=massless)
