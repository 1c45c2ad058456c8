"""Generates the EZGripper URDFs in ``urdf/`` from :mod:`sake_sim.gripper.params`
and SAKE's meshes (urdf/meshes/).

The URDF is derived, not hand-edited, so that every number has one source.
Run ``python -m sake_sim.model.build_urdf`` after changing a parameter; a test
fails when the committed files are stale. One URDF per gripper model
(:data:`sake_sim.model.geometry.MODELS`) and mount (:data:`sake_sim.model.mounts.MOUNTS`);
:func:`sim_urdf` is the one place a model and a mount name become a file.
"""
import argparse
import math
import os
import xml.etree.ElementTree as ET
from xml.sax.saxutils import quoteattr

from sake_sim.gripper import params as P
from sake_sim.gripper import tendon
from sake_sim.model import arm, decompose, geometry, names
from sake_sim.model.geometry import DEFAULT_MODEL, MODELS, box_of  # noqa: F401 (box_of: API)
from sake_sim.model import iiwa, mounts
from sake_sim.model.mounts import DEFAULT_MOUNT, MOUNTS, check_mount

URDF_DIR = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "..", "urdf"))
#: How the URDFs name their meshes: the engines' URDFs (sim_urdf) by paths
#: relative to the URDF, which pybullet and DART resolve from the file's place
#: (pybullet would look for package://sake_sim/... in a folder named sake_sim,
#: which a checkout need not be); the ROS tools' (robot_description, the gripper
#: alone) as package://sake_sim/urdf/..., which rviz resolves through the ROS
#: package path and DART through its package resource retriever.
PACKAGE = "sake_sim"
PACKAGE_URI = "package://%s/urdf/" % PACKAGE
#: File name suffix per model: none for the default model.
_SUFFIX = {m: "" if m == DEFAULT_MODEL else "_" + m.replace("-", "_") for m in MODELS}


def _path(stem, model, tail=""):
    return os.path.join(URDF_DIR, "%s%s%s.urdf" % (stem, _SUFFIX[model], tail))


def _stem(mount):
    return "ezgripper_on_" + check_mount(mount)


def sim_urdf(model=DEFAULT_MODEL, mount=DEFAULT_MOUNT):
    """The URDF the engines load for a gripper model on a mount."""
    return _path(_stem(mount), geometry.check_model(model))


def description_urdf(model=DEFAULT_MODEL, mount=DEFAULT_MOUNT):
    """``robot_description`` for a model on a mount: its simulator URDF with an
    inertia-free root (the raw-mesh model shows as the mesh model: same visuals and
    frames)."""
    return _path(_stem(mount), "boxes" if model == "boxes" else "mesh", "_description")


def root_link(path):
    """A URDF's root link (the one link that is no joint's child): the frame the model
    stands on in the world (Backend.root_position; the node's world -> root transform)."""
    tree = ET.parse(path).getroot()
    children = {j.find("child").get("link") for j in tree.findall("joint")}
    roots = [l.get("name") for l in tree.findall("link") if l.get("name") not in children]
    if len(roots) != 1:
        raise ValueError("%s has %d root links" % (path, len(roots)))
    return roots[0]


def mount_joints(path):
    """The mount joints a URDF declares: its movable joints that are not finger joints,
    in the file's order."""
    fingers = set(names.FINGER_JOINTS)
    return tuple(j.get("name") for j in ET.parse(path).getroot().findall("joint")
                 if j.get("type") != "fixed" and j.get("name") not in fingers)


def arm_urdf_path():
    """The arm alone, as the engines load it under an arm mount (its links moved as
    prescribed: sake_sim.backends.prescribed)."""
    return os.path.join(URDF_DIR, "iiwa_arm.urdf")


def flange_gripper_urdf_path(model=DEFAULT_MODEL):
    """The gripper alone, palm as root, as the engines load it under an arm mount: a
    body of its own whose palm follows the flange."""
    return _path(_stem("iiwa"), geometry.check_model(model), "_gripper")


def gripper_urdf_path(model=DEFAULT_MODEL):
    return _path("ezgripper_dual_gen2", "boxes" if model == "boxes" else "mesh")


GRIPPER_URDF = gripper_urdf_path()
ON_LIFT_URDF = sim_urdf()
#: ``robot_description`` of the simulator: ON_LIFT_URDF with an inertia-free root.
DESCRIPTION_URDF = description_urdf()

_MOUNT_MASS = 1.0  # kg, CHOSEN: the mount is welded to the world, mass irrelevant.
_SENSOR_MASS = 1e-4  # kg, CHOSEN: sensor frames carry no real mass.
def _v(t):
    return " ".join("%.6g" % c for c in t)


def _uri(path, ros):
    rel = os.path.relpath(path, URDF_DIR).replace(os.sep, "/")
    return PACKAGE_URI + rel if ros else rel


def _geometries(part, model, ros):
    """(visual, [collisions]) geometry XML of a link for a model ('palm', 'base', 'tip');
    ``ros``: meshes as package:// resources, else relative to the URDF."""
    if model == "boxes":
        size, centre = box_of(geometry.EXTENTS[part])
        box = '<origin xyz="%s" rpy="0 0 0"/><geometry><box size="%s"/></geometry>' % (
            _v(centre), _v(size))
        return box, [box]

    def mesh(path):
        return '<origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="%s"/></geometry>' % (
            _uri(path, ros))
    stl = os.path.join(decompose.VISUAL_DIR, geometry.MESH_FILES[part])
    if model == "raw-mesh":
        return mesh(stl), [mesh(stl)]
    return mesh(stl), [mesh(p) for p in decompose.pieces(geometry.MESH_FILES[part])]


def _link(name, mass=None, part=None, model=None, friction=None, ros=False):
    out = ["  <link name=%s>" % quoteattr(name)]
    if mass is not None:
        if part is None:
            centre, inertia = (0.0, 0.0, 0.0), ((1e-8, 0, 0), (0, 1e-8, 0), (0, 0, 1e-8))
        else:
            centre, inertia = geometry.inertial(part, geometry.shape_of(model))
        (ixx, ixy, ixz), (_, iyy, iyz), (_, _, izz) = inertia
        out.append('    <inertial><origin xyz="%s" rpy="0 0 0"/><mass value="%.6g"/>'
                   '<inertia ixx="%.6g" ixy="%.6g" ixz="%.6g" iyy="%.6g" iyz="%.6g" izz="%.6g"/>'
                   '</inertial>' % (_v(centre), mass, ixx, ixy, ixz, iyy, iyz, izz))
    if part is not None:
        visual, collisions = _geometries(part, model, ros)
        out.append("    <visual>%s<material name=\"sake_grey\"/></visual>" % visual)
        for c in collisions:
            out.append("    <collision>%s</collision>" % c)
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


def gripper_body(model, ros):
    """Links and joints of the gripper, palm first (no root declaration). The proximity
    sensor frames are links of the ROS URDFs only (``ros``: tf, RViz, Range frames):
    the engines cast the sensors' rays from the finger links (model.sensors.link_rays),
    as a fixed link costs Bullet a step's share of its solve (urdf/README.md)."""
    parts = [_link(names.PALM_LINK, P.PALM_MASS, "palm", model, P.FINGER_FRICTION, ros)]
    for i, finger in enumerate(names.FINGERS):
        for segment in names.SEGMENTS:
            link = names.link_of(finger, segment)
            parts.append(_link(link, P.FINGER_LINK_MASS, segment, model, P.FINGER_FRICTION, ros))
            joint = names.joint_of(finger, segment)
            parent = names.PALM_LINK if segment == "base" else names.link_of(finger, "base")
            xyz = P.KNUCKLE_XYZ[i] if segment == "base" else P.TIP_JOINT_XYZ
            rpy = P.KNUCKLE_RPY[i] if segment == "base" else (0, 0, 0)
            # The effort limit: what the tendon gives this joint at 100 % effort.
            effort = tendon.joint_torques(P.SERVO_TORQUE_AT_FULL_EFFORT)[
                0 if segment == "base" else 1]
            # The joint's share of the fingers' mass-proportional damping (JOINT_DAMPING).
            damping = geometry.finger_damping(geometry.shape_of(model))[1][
                0 if segment == "base" else 1]
            parts.append(_joint(joint, "revolute", parent, link, xyz, rpy, (0, 1, 0),
                                P.JOINT_LOWER, P.JOINT_UPPER, effort,
                                P.JOINT_VELOCITY_LIMIT, damping))
            if not ros:
                continue
            # The proximity sensor frame on the inner face, x along the face normal
            # (sensor_msgs/Range's axis), z along the face (geometry.sensor_face).
            sensor = names.sensor_of(finger, segment)
            face = geometry.sensor_face(segment, geometry.shape_of(model))
            parts.append(_link(sensor, _SENSOR_MASS))
            parts.append(_joint(sensor + "_joint", "fixed", link, sensor, face.origin,
                                (0.0, face.pitch, 0.0)))
    return parts


def gripper_urdf(model=DEFAULT_MODEL):
    """The gripper alone, palm as root (for RViz or mounting on an arm)."""
    head = ['<?xml version="1.0"?>',
            "<!-- Generated by sake_sim.model.build_urdf from sake_sim/gripper/params.py."
            " Do not edit; see urdf/README.md. -->",
            '<robot name="ezgripper_dual_gen2">',
            '  <material name="sake_grey"><color rgba="0.25 0.25 0.28 1"/></material>']
    return "\n".join(head + gripper_body(model, ros=True) + ["</robot>", ""])


def mounted_urdf(mount=DEFAULT_MOUNT, for_ros=False, model=DEFAULT_MODEL):
    """The gripper hanging palm-down from a Cartesian mount (the simulator's model).

    The mount link is the root (welded to the world at the scene's mount height).
    ``gantry``: an x axis carries a y axis carries the lift; the lift joint moves the
    palm along world z, positive up. The palm's x axis (the approach direction) points
    down. ``for_ros`` (the ``robot_description`` for ROS tools): the root has no
    inertia (KDL, under robot_state_publisher, warns about a root link with one, while
    pybullet warns about a link without one; the mount's mass is irrelevant: welded),
    and meshes are package:// URIs.
    """
    head = ['<?xml version="1.0"?>',
            "<!-- Generated by sake_sim.model.build_urdf from sake_sim/gripper/params.py."
            " Do not edit; see urdf/README.md. -->",
            '<robot name="%s">' % _stem(mount),
            '  <material name="sake_grey"><color rgba="0.25 0.25 0.28 1"/></material>',
            _link(mounts.MOUNT_LINK, None if for_ros else _MOUNT_MASS)]
    parent = mounts.MOUNT_LINK
    carriages = {mounts.GANTRY_X_JOINT: mounts.GANTRY_X_LINK,
                 mounts.GANTRY_Y_JOINT: mounts.GANTRY_Y_LINK}
    for axis in mounts.AXES[mount]:
        if axis.joint == mounts.LIFT_JOINT:
            # rpy (0, pi/2, 0) turns palm x to world -z, so world +z is palm -x.
            head.append(_joint(axis.joint, "prismatic", parent, names.PALM_LINK, (0, 0, 0),
                               (0.0, math.pi / 2, 0.0), (-1, 0, 0), axis.lower, axis.upper,
                               axis.force, axis.speed))
            continue
        direction = tuple(1 if i == axis.index else 0 for i in range(3))
        child = carriages[axis.joint]
        head.append(_joint(axis.joint, "prismatic", parent, child, (0, 0, 0), (0, 0, 0),
                           direction, axis.lower, axis.upper, axis.force, axis.speed))
        head.append(_link(child, mounts.GANTRY_CARRIAGE_MASS))
        parent = child
    return "\n".join(head + gripper_body(model, ros=for_ros) + ["</robot>", ""])


def _arm_link(ros):
    def link(name, mass, origin, inertia, visual, collision, material):
        ixx, ixy, ixz, iyy, iyz, izz = inertia
        return "\n".join([
            "  <link name=%s>" % quoteattr(name),
            '    <inertial><origin xyz="%s" rpy="0 0 0"/><mass value="%.6g"/>'
            '<inertia ixx="%.6g" ixy="%.6g" ixz="%.6g" iyy="%.6g" iyz="%.6g" izz="%.6g"/>'
            '</inertial>' % (_v(origin), mass, ixx, ixy, ixz, iyy, iyz, izz)
            if not (ros and name == iiwa.LINKS[0]) else "",
            '    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="%s"/>'
            '</geometry><material name="%s"/></visual>' % (visual, material),
            '    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="%s"/>'
            '</geometry></collision>' % collision,
            "  </link>"]).replace("\n\n", "\n")
    return link


def iiwa_urdf(for_ros=False, model=DEFAULT_MODEL):
    """The gripper on a KUKA LBR iiwa 14 R820's flange (sake_sim.model.arm): the arm's
    base is the root (welded to the world at model.iiwa.BASE_POSITION), the flange
    frame ``iiwa_link_ee`` FLANGE_OFFSET along link 7's z (``for_ros`` only), the palm's
    back on it with its x (the approach direction) along the flange's z. ``for_ros`` as
    in mounted_urdf."""
    head = ['<?xml version="1.0"?>',
            "<!-- Generated by sake_sim.model.build_urdf from sake_sim/gripper/params.py,"
            " sake_sim/model/iiwa.py and pybullet_data's kuka_iiwa/model.urdf (BSD, see"
            " urdf/meshes/kuka_iiwa/%s). Do not edit; see urdf/README.md. -->"
            % arm.LICENCE_FILE,
            '<robot name="%s">' % _stem("iiwa"),
            '  <material name="sake_grey"><color rgba="0.25 0.25 0.28 1"/></material>']
    head += ['  <material name="%s"><color rgba="%s"/></material>' % kv
             for kv in sorted(arm.MATERIALS.items())]
    head += arm.arm_body(_arm_link(for_ros), _joint,
                         lambda rel: _uri(os.path.join(URDF_DIR, rel), for_ros))
    # rpy (0, -pi/2, 0) turns palm x onto the flange's z (out of the flange). The flange
    # frame is a link of the ROS URDF only; the engines' palm sits on link 7 there.
    flange, offset = iiwa.LINKS[-1], (0.0, 0.0, iiwa.FLANGE_OFFSET)
    if for_ros:
        flange = iiwa.ROBOT + "_link_ee"
        head.append(_joint(iiwa.ROBOT + "_joint_ee", "fixed", iiwa.LINKS[-1], flange, offset,
                           (0.0, 0.0, 0.0)))
        head.append(_link(flange, _SENSOR_MASS))
        offset = (0.0, 0.0, 0.0)
    head.append(_joint(PREFIX_MOUNT_JOINT, "fixed", flange, names.PALM_LINK, offset,
                       (0.0, -math.pi / 2, 0.0)))
    return "\n".join(head + gripper_body(model, ros=for_ros) + ["</robot>", ""])


def _iiwa_head(name):
    head = ['<?xml version="1.0"?>',
            "<!-- Generated by sake_sim.model.build_urdf from sake_sim/gripper/params.py,"
            " sake_sim/model/iiwa.py and pybullet_data's kuka_iiwa/model.urdf (BSD, see"
            " urdf/meshes/kuka_iiwa/%s). Do not edit; see urdf/README.md. -->"
            % arm.LICENCE_FILE,
            '<robot name="%s">' % name,
            '  <material name="sake_grey"><color rgba="0.25 0.25 0.28 1"/></material>']
    return head + ['  <material name="%s"><color rgba="%s"/></material>' % kv
                   for kv in sorted(arm.MATERIALS.items())]


def arm_urdf():
    """The arm alone for the engines (arm_urdf_path): iiwa_urdf's arm, no gripper."""
    return "\n".join(_iiwa_head("iiwa_arm") + arm.arm_body(
        _arm_link(False), _joint, lambda rel: _uri(os.path.join(URDF_DIR, rel), False))
        + ["</robot>", ""])


def flange_gripper_urdf(model=DEFAULT_MODEL):
    """The gripper alone for the engines on an arm (flange_gripper_urdf_path): the
    engines' gripper body, palm as root."""
    return "\n".join(_iiwa_head(_stem("iiwa") + "_gripper")[:-len(arm.MATERIALS)]
                      + gripper_body(model, ros=False) + ["</robot>", ""])


#: The fixed joint between the arm's flange and the gripper's palm.
PREFIX_MOUNT_JOINT = P.PREFIX + "_ezgripper_flange_joint"


def _urdf_of(mount, for_ros, model):
    if mount == "iiwa":
        return iiwa_urdf(for_ros, model)
    return mounted_urdf(mount, for_ros, model)


def outputs():
    out = arm.mesh_outputs(URDF_DIR)
    for mount in MOUNTS:
        for m in MODELS:
            out[sim_urdf(m, mount)] = _urdf_of(mount, False, m)
        for m in ("mesh", "boxes"):
            out[description_urdf(m, mount)] = _urdf_of(mount, True, m)
    for m in ("mesh", "boxes"):
        out[gripper_urdf_path(m)] = gripper_urdf(m)
    out[arm_urdf_path()] = arm_urdf()
    for m in MODELS:
        out[flange_gripper_urdf_path(m)] = flange_gripper_urdf(m)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--check", action="store_true", help="exit 1 if the files are stale")
    args = ap.parse_args(argv)
    stale = []
    for path, content in outputs().items():
        binary = isinstance(content, bytes)
        current = None
        if os.path.exists(path):
            with open(path, "rb" if binary else "r") as f:
                current = f.read()
        if current != content:
            stale.append(path)
            if not args.check:
                os.makedirs(os.path.dirname(path), exist_ok=True)
                with open(path, "wb" if binary else "w") as f:
                    f.write(content)
    if args.check and stale:
        print("stale: " + ", ".join(stale))
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
