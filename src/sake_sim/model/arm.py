"""The KUKA LBR iiwa 14 R820 under the gripper: links and joints for the combined URDF.

Built on the iiwa model pybullet_data ships (``kuka_iiwa/model.urdf``, BSD,
Robert Krug & Todor Stoyanov, AASS Orebro, from rtkg/lbr_iiwa; its link
lengths are the 14 R820's: 0.36 m to A2, 0.42 m to A4, 0.40 m to A6). What is
changed, each for a reason:

* joint and link names are those of the ROS iiwa stacks (``iiwa_joint_1`` ...;
  sake_sim.model.iiwa), so a client written for them finds its joints;
* every joint's speed and torque limit are KUKA's published figures
  (model.iiwa.JOINT_SPEED_LIMITS, JOINT_TORQUE_LIMITS) instead of the file's
  10 rad/s and 300 N m placeholders; its damping is dropped (the engines' motors
  are the position control);
* the base (mass 0 in the file: pybullet's static base) gets the original xacro's
  5 kg (welded to the world, so only for engines that want a mass);
* visuals are the file's STL meshes, copied into the package (urdf/meshes/kuka_iiwa/,
  with the licence); collision is each link's convex hull (trimesh over qhull), as a
  moving body in Bullet can only be convex and DART's detectors are fastest on few
  vertices.
"""
import os
import xml.etree.ElementTree as ET

from sake_sim.model import iiwa

#: The source model (pybullet_data, pinned with pybullet in requirements.txt).
SOURCE_DIR = "kuka_iiwa"
SOURCE_URDF = "model.urdf"
#: Where the package keeps the arm's meshes, relative to urdf/.
MESH_SUBDIR = os.path.join("meshes", "kuka_iiwa")
LICENCE_FILE = "LICENSE-lbr_iiwa.txt"
#: The base's mass, kg: the original xacro's (the file's comment), welded anyway.
BASE_MASS = 5.0
#: The arm's colours (the source file's materials).
MATERIALS = {"kuka_grey": "0.2 0.2 0.2 1", "kuka_orange": "1.0 0.4235 0.0392 1"}


def source_dir():
    import pybullet_data  # a data package only: pybullet itself is not imported
    return os.path.join(pybullet_data.getDataPath(), SOURCE_DIR)


def _source():
    return ET.parse(os.path.join(source_dir(), SOURCE_URDF)).getroot()


def licence_text():
    """The BSD notice of the source file, as it stands in its header comment."""
    with open(os.path.join(source_dir(), SOURCE_URDF)) as f:
        text = f.read()
    start = text.index("<!--LICENSE:")
    end = text.index("<robot")
    lines = [line.strip()[4:-3].rstrip() for line in text[start:end].splitlines()
             if line.strip().startswith("<!--")]
    return ("The KUKA LBR iiwa meshes in this folder are copied from pybullet_data's\n"
            "kuka_iiwa/meshes (pybullet 3.2.7), from https://github.com/rtkg/lbr_iiwa;\n"
            "the collision/ hulls are computed from them. Their licence:\n\n"
            + "\n".join(lines).replace("LICENSE:", "").strip() + "\n")


def _link_index(name):
    return int(name.rsplit("_", 1)[1])


def mesh_outputs(urdf_dir):
    """{path: content} of the arm's mesh files: the visual STL copies (bytes), each
    link's convex hull as OBJ (text, deterministic) and the licence."""
    import trimesh
    out = {}
    mesh_dir = os.path.join(urdf_dir, MESH_SUBDIR)
    for i in range(len(iiwa.LINKS)):
        src = os.path.join(source_dir(), "meshes", "link_%d.stl" % i)
        with open(src, "rb") as f:
            out[os.path.join(mesh_dir, "link_%d.stl" % i)] = f.read()
        hull = trimesh.load(src).convex_hull
        out[os.path.join(mesh_dir, "collision", "link_%d_hull.obj" % i)] = \
            trimesh.exchange.obj.export_obj(hull, include_normals=False)
    out[os.path.join(mesh_dir, LICENCE_FILE)] = licence_text()
    return out


def arm_body(link_xml, joint_xml, mesh_uri):
    """The arm's links and joints as URDF XML strings, base first. ``link_xml(name,
    mass, origin, inertia, visual, collision, material)`` and ``joint_xml(...)`` are the
    generator's own writers; ``mesh_uri(relative path)`` names a mesh for the file."""
    root = _source()
    parts = []
    for link in root.findall("link"):
        i = _link_index(link.get("name"))
        inertial = link.find("inertial")
        mass = float(inertial.find("mass").get("value")) or BASE_MASS
        origin = tuple(float(v) for v in inertial.find("origin").get("xyz").split())
        m = inertial.find("inertia").attrib
        inertia = tuple(float(m[k]) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"))
        visual = mesh_uri(os.path.join(MESH_SUBDIR, "link_%d.stl" % i))
        collision = mesh_uri(os.path.join(MESH_SUBDIR, "collision", "link_%d_hull.obj" % i))
        material = "kuka_orange" if i in (2, 4, 6) else "kuka_grey"
        parts.append(link_xml(iiwa.LINKS[i], mass, origin, inertia, visual, collision, material))
    for joint in root.findall("joint"):
        k = _link_index(joint.get("name")) - 1
        o = joint.find("origin")
        limit = joint.find("limit")
        parts.append(joint_xml(
            iiwa.JOINTS[k], "revolute", iiwa.LINKS[k], iiwa.LINKS[k + 1],
            tuple(float(v) for v in o.get("xyz").split()),
            tuple(float(v) for v in o.get("rpy").split()),
            tuple(float(v) for v in joint.find("axis").get("xyz").split()),
            float(limit.get("lower")), float(limit.get("upper")),
            iiwa.JOINT_TORQUE_LIMITS[k], iiwa.JOINT_SPEED_LIMITS[k]))
    return parts
