"""Generates the EZGripper URDFs in ``urdf/`` from :mod:`sake_sim.gripper.params`.

The URDF is derived, not hand-edited, so that every number has one source.
Run ``python -m sake_sim.model.build_urdf`` after changing a parameter; a test
fails when the committed files are stale.
"""
import argparse
import math
import os
from xml.sax.saxutils import quoteattr

from sake_sim.gripper import params as P
from sake_sim.gripper import tendon
from sake_sim.model import names

URDF_DIR = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "..", "urdf"))
GRIPPER_URDF = os.path.join(URDF_DIR, "ezgripper_dual_gen2.urdf")
ON_LIFT_URDF = os.path.join(URDF_DIR, "ezgripper_on_lift.urdf")
#: ``robot_description`` of the simulator: ON_LIFT_URDF with an inertia-free root.
DESCRIPTION_URDF = os.path.join(URDF_DIR, "ezgripper_on_lift_description.urdf")

_MOUNT_MASS = 1.0  # kg, CHOSEN: the mount is welded to the world, mass irrelevant.
_SENSOR_MASS = 1e-4  # kg, CHOSEN: sensor frames carry no real mass.


def box_of(extent):
    """Size and centre of an axis-aligned box given (min, max) per axis."""
    size = tuple(hi - lo for lo, hi in extent)
    centre = tuple(0.5 * (lo + hi) for lo, hi in extent)
    return size, centre


def box_inertia(mass, size):
    """Principal moments of a solid box about its centre, kg m^2."""
    x, y, z = size
    return (mass * (y * y + z * z) / 12.0, mass * (x * x + z * z) / 12.0,
            mass * (x * x + y * y) / 12.0)


def _v(t):
    return " ".join("%.6g" % c for c in t)


def _link(name, mass=None, size=None, centre=None, friction=None, collide=True):
    out = ["  <link name=%s>" % quoteattr(name)]
    if mass is not None:
        ixx, iyy, izz = box_inertia(mass, size) if size else (1e-8, 1e-8, 1e-8)
        out.append('    <inertial><origin xyz="%s" rpy="0 0 0"/><mass value="%.6g"/>'
                   '<inertia ixx="%.6g" ixy="0" ixz="0" iyy="%.6g" iyz="0" izz="%.6g"/></inertial>'
                   % (_v(centre or (0, 0, 0)), mass, ixx, iyy, izz))
    if size:
        geom = '<origin xyz="%s" rpy="0 0 0"/><geometry><box size="%s"/></geometry>' % (
            _v(centre), _v(size))
        out.append("    <visual>%s<material name=\"sake_grey\"/></visual>" % geom)
        if collide:
            out.append("    <collision>%s</collision>" % geom)
    if friction is not None:
        # pybullet reads lateral friction from <contact>; DART from the backend.
        out.append('    <contact><lateral_friction value="%.6g"/></contact>' % friction)
    out.append("  </link>")
    return "\n".join(out)


def _joint(name, kind, parent, child, xyz, rpy, axis=None, lower=None, upper=None,
           effort=None, velocity=None, damping=None):
    out = ['  <joint name=%s type="%s">' % (quoteattr(name), kind),
           "    <parent link=%s/><child link=%s/>" % (quoteattr(parent), quoteattr(child)),
           '    <origin xyz="%s" rpy="%s"/>' % (_v(xyz), _v(rpy))]
    if axis is not None:
        out.append('    <axis xyz="%s"/>' % _v(axis))
    if lower is not None:
        out.append('    <limit lower="%.6g" upper="%.6g" effort="%.6g" velocity="%.6g"/>'
                   % (lower, upper, effort, velocity))
    if damping is not None:
        out.append('    <dynamics damping="%.6g" friction="0"/>' % damping)
    out.append("  </joint>")
    return "\n".join(out)


def gripper_body():
    """Links and joints of the gripper, palm first (no root declaration)."""
    parts = []
    size, centre = box_of(P.PALM_EXTENT)
    parts.append(_link(names.PALM_LINK, P.PALM_MASS, size, centre, P.FINGER_FRICTION))
    for i, finger in enumerate(names.FINGERS):
        for segment, extent in (("base", P.BASE_LINK_EXTENT), ("tip", P.TIP_LINK_EXTENT)):
            link = names.link_of(finger, segment)
            size, centre = box_of(extent)
            parts.append(_link(link, P.FINGER_LINK_MASS, size, centre, P.FINGER_FRICTION))
            joint = names.joint_of(finger, segment)
            parent = names.PALM_LINK if segment == "base" else names.link_of(finger, "base")
            xyz = P.KNUCKLE_XYZ[i] if segment == "base" else P.TIP_JOINT_XYZ
            rpy = P.KNUCKLE_RPY[i] if segment == "base" else (0, 0, 0)
            # The effort limit: what the tendon gives this joint at 100 % effort.
            effort = tendon.joint_torques(P.SERVO_TORQUE_AT_FULL_EFFORT)[
                0 if segment == "base" else 1]
            parts.append(_joint(joint, "revolute", parent, link, xyz, rpy, (0, 1, 0),
                                P.JOINT_LOWER, P.JOINT_UPPER, effort,
                                P.JOINT_VELOCITY_LIMIT, P.JOINT_DAMPING))
            # The proximity sensor frame: centre of the inner (-z) face, x along the ray.
            sensor = names.sensor_of(finger, segment)
            (x0, x1), _, (z0, _) = extent
            parts.append(_link(sensor, _SENSOR_MASS))
            parts.append(_joint(sensor + "_joint", "fixed", link, sensor,
                                (0.5 * (x0 + x1), 0.0, z0), (0.0, math.pi / 2, 0.0)))
    return parts


def gripper_urdf():
    """The gripper alone, palm as root (for RViz or mounting on an arm)."""
    head = ['<?xml version="1.0"?>',
            "<!-- Generated by sake_sim.model.build_urdf from sake_sim/gripper/params.py."
            " Do not edit; see urdf/README.md. -->",
            '<robot name="ezgripper_dual_gen2">',
            '  <material name="sake_grey"><color rgba="0.25 0.25 0.28 1"/></material>']
    return "\n".join(head + gripper_body() + ["</robot>", ""])


def on_lift_urdf(mount_inertial=True):
    """The gripper hanging palm-down from a vertical lift axis (the simulator's model).

    The mount link is the root (welded to the world at the scene's mount height);
    the lift joint moves the palm along world z, positive up. The palm's x axis
    (the approach direction) points down. Without ``mount_inertial`` (the
    ``robot_description`` for ROS tools) the root has no inertia: KDL, under
    robot_state_publisher, warns about a root link with one, while pybullet
    warns about a link without one (the mount's mass is irrelevant: welded).
    """
    head = ['<?xml version="1.0"?>',
            "<!-- Generated by sake_sim.model.build_urdf from sake_sim/gripper/params.py."
            " Do not edit; see urdf/README.md. -->",
            '<robot name="ezgripper_on_lift">',
            '  <material name="sake_grey"><color rgba="0.25 0.25 0.28 1"/></material>',
            _link(names.MOUNT_LINK, _MOUNT_MASS if mount_inertial else None),
            # rpy (0, pi/2, 0) turns palm x to world -z, so world +z is palm -x.
            _joint(names.LIFT_JOINT, "prismatic", names.MOUNT_LINK, names.PALM_LINK,
                   (0, 0, 0), (0.0, math.pi / 2, 0.0), (-1, 0, 0), P.LIFT_LOWER,
                   P.LIFT_UPPER, P.LIFT_FORCE, P.LIFT_SPEED)]
    return "\n".join(head + gripper_body() + ["</robot>", ""])


def outputs():
    return {GRIPPER_URDF: gripper_urdf(), ON_LIFT_URDF: on_lift_urdf(),
            DESCRIPTION_URDF: on_lift_urdf(mount_inertial=False)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--check", action="store_true", help="exit 1 if the files are stale")
    args = ap.parse_args(argv)
    stale = []
    for path, text in outputs().items():
        current = open(path).read() if os.path.exists(path) else None
        if current != text:
            stale.append(path)
            if not args.check:
                with open(path, "w") as f:
                    f.write(text)
    if args.check and stale:
        print("stale: " + ", ".join(stale))
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
