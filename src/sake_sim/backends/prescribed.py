"""An arm moved as its stiff position control moves it: prescribed joint motion.

The real iiwa's joint position control is stiff enough that a grasp's load does
not move it (KUKA rates the 14 R820 for 14 kg; the gripper lifts at most ~7 kg).
So the engines do not simulate the arm's dynamics: its joints go exactly where
their commanded velocities take them (within the URDF's joint limits), its links
are moved there as kinematic bodies (they still collide with the objects), and
the gripper is its own body whose palm follows the flange. That is what makes the
arm cheap: an arm inside the gripper's articulated body cost Bullet every row of
its solve (2-3x the lift's step, README, Speed). What a prescribed joint cannot
do, keep within its torque limit, the mount checks (mounts.iiwa: the torques the
motion and the gripper's load need, by inverse dynamics).

Engine-free; the backends call it once per control period.
"""
from sake_sim.model import build_urdf
from sake_sim.mounts import kinematics

#: Commanded joint speeds below this count as at rest, rad/s. CHOSEN: such a joint
#: moves < 1e-10 rad a period, far below KDL's IK tolerance (1e-6); a servo closing
#: its last error exponentially commands such speeds for ever, and the engines then
#: redo the arm's kinematics every period.
STILL = 1e-9


class PrescribedArm:
    """The arm's joint state, advanced by its commanded velocities, and its links'
    world poses (the base upright at ``base_position``), over the chain from the
    URDF's root to ``tip_link``."""

    def __init__(self, urdf_path, tip_link, base_position):
        root = build_urdf.root_link(urdf_path)
        self.kinematics = kinematics.for_urdf(urdf_path, root, tip_link)
        self.root_link, self.tip_link = root, tip_link
        self.base_position = tuple(base_position)
        self.reset((0.0,) * len(self.kinematics.joints))

    def reset(self, q):
        self.positions = tuple(float(v) for v in q)
        self.velocities = (0.0,) * len(self.positions)
        self._command = self.velocities
        self._poses = self._tip = None

    def command(self, velocities):
        """The joints' velocities from now on, rad/s (held until changed)."""
        self._command = tuple(float(v) for v in velocities)

    def advance(self, duration):
        """Moves the joints ``duration`` s on at their commanded velocities; a joint that
        reaches its limit stops there."""
        if all(-STILL < w < STILL for w in self._command):
            self.velocities = (0.0,) * len(self._command)
            return  # at rest: the poses stand
        q, v = [], []
        for p, w, (lo, hi) in zip(self.positions, self._command, self.kinematics.limits):
            x = p + w * duration
            if x < lo or x > hi:
                x, w = min(max(x, lo), hi), 0.0
            q.append(x)
            v.append(w)
        self.positions, self.velocities = tuple(q), tuple(v)
        self._poses = self._tip = None

    def link_poses(self):
        """{link: (world position, quaternion (x, y, z, w))} of the root and of every
        link after it down to the tip."""
        if self._poses is None:
            b = self.base_position
            poses = {self.root_link: (b, (0.0, 0.0, 0.0, 1.0))}
            for name, p, quat in self.kinematics.link_poses(self.positions):
                poses[name] = ((p[0] + b[0], p[1] + b[1], p[2] + b[2]), quat)
            self._poses = poses
        return self._poses

    def tip_pose(self):
        """World pose of the tip link (the gripper's palm on the flange)."""
        if self._tip is None:
            b = self.base_position
            p, quat = self.kinematics.forward_pose(self.positions)
            self._tip = ((p[0] + b[0], p[1] + b[1], p[2] + b[2]), quat)
        return self._tip
