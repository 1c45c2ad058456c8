"""The URDF: derived from params, loads and steps in every engine."""
import math
import os
import random
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from sake_sim import backends
from sake_sim.gripper import params as P
from sake_sim.gripper import tendon
from sake_sim.model import build_urdf, decompose, geometry, names, sensors
from sake_sim.model.mounts import MOUNT_LINK
from sake_sim.scenes.named import scene_for


def test_committed_urdfs_are_up_to_date():
    assert build_urdf.main(["--check"]) == 0, "run: python -m sake_sim.model.build_urdf"


def test_committed_collision_pieces_are_current():
    """The pieces' manifest matches the meshes, settings and libraries of now (the
    decomposition takes minutes, so it is not re-run here), and the pieces on disk
    are the ones it lists, unedited."""
    assert decompose.main(["--check"]) == 0, "run: python -m sake_sim.model.decompose"


def test_changed_decomposition_settings_make_the_pieces_stale(monkeypatch):
    settings = {m: dict(s) for m, s in decompose.SETTINGS.items()}
    settings[decompose.TIP_MESH]["max_convex_hull"] += 1
    monkeypatch.setattr(decompose, "SETTINGS", settings)
    assert decompose.stale() == ["settings changed"]


@pytest.mark.parametrize("part", ["palm", "base", "tip"])
def test_collision_pieces_are_convex_and_cover_their_mesh(part):
    import trimesh
    mesh = trimesh.load(os.path.join(decompose.VISUAL_DIR, geometry.MESH_FILES[part]))
    pieces = [trimesh.load(p) for p in decompose.pieces(geometry.MESH_FILES[part])]
    assert len(pieces) >= 2

    def outside(piece, points):  # the largest distance of points outside the piece's faces
        n = piece.face_normals
        d = np.einsum("ij,ij->i", n, piece.triangles[:, 0])
        return (points @ n.T - d).max(axis=1)
    for piece in pieces:  # convex: every vertex behind every face (closed, outward)
        assert piece.volume > 0
        assert outside(piece, piece.vertices).max() < 1e-6
    lo = np.min([p.bounds[0] for p in pieces], axis=0)
    hi = np.max([p.bounds[1] for p in pieces], axis=0)
    assert np.abs(lo - mesh.bounds[0]).max() < 1e-3 and np.abs(hi - mesh.bounds[1]).max() < 1e-3
    # every vertex of the mesh (its surface) lies in or on some piece, within 1.5 mm
    # (CoACD's hulls are decimated to at most 48 vertices: measured <= 1.34 mm, the tip)
    near = np.min([outside(p, mesh.vertices) for p in pieces], axis=0)
    assert near.max() < 1.5e-3


def _mesh_files(root):
    return [m.get("filename") for m in root.iter("mesh")]


def test_robot_description_is_the_simulated_model_with_an_inertia_free_root():
    """KDL (robot_state_publisher) warns about a root link with an inertia; the
    engines load the model whose root has one. The description names its meshes as
    package:// resources (rviz), the engines' URDF relative to itself. The sensor
    frames are links of the description only: each where model.sensors puts the
    engines' rays. Otherwise the two are the same, for each model."""
    for model in ("mesh", "boxes"):
        sim = ET.parse(build_urdf.sim_urdf(model)).getroot()
        ros = ET.parse(build_urdf.description_urdf(model)).getroot()
        root = {l.get("name"): l for l in ros.findall("link")}[MOUNT_LINK]
        assert root.find("inertial") is None
        sim_root = {l.get("name"): l for l in sim.findall("link")}[MOUNT_LINK]
        assert sim_root.find("inertial") is not None
        sim_root.remove(sim_root.find("inertial"))
        for m in ros.iter("mesh"):
            uri = m.get("filename")
            assert uri.startswith(build_urdf.PACKAGE_URI)
            m.set("filename", uri[len(build_urdf.PACKAGE_URI):])
        joints = {j.get("name"): j for j in ros.findall("joint")}
        for sensor, (link, origin, pitch) in zip(names.SENSORS, sensors.frames(model)):
            j = joints[sensor + "_joint"]
            assert j.find("parent").get("link") == link and j.find("child").get("link") == sensor
            xyz = [float(v) for v in j.find("origin").get("xyz").split()]
            rpy = [float(v) for v in j.find("origin").get("rpy").split()]
            assert xyz == pytest.approx(origin, abs=1e-6)
            assert rpy == pytest.approx((0.0, pitch, 0.0), abs=1e-4)  # %.6g in the file
            ros.remove(j)
            ros.remove([l for l in ros.findall("link") if l.get("name") == sensor][0])

        def elements(tree):
            return [(e.tag, sorted(e.attrib.items())) for e in tree.iter()]
        assert elements(sim) == elements(ros)


def test_the_mesh_model_shows_sakes_meshes_and_collides_with_the_pieces():
    root = ET.parse(build_urdf.sim_urdf("mesh")).getroot()
    links = {l.get("name"): l for l in root.findall("link")}
    tip = links[names.link_of("1", "tip")]
    assert tip.find("visual/geometry/mesh").get("filename") == \
        "meshes/ezgripper_gen2/SAKE_Finger_L2_Gen2.stl"
    collisions = [c.find("geometry/mesh").get("filename") for c in tip.findall("collision")]
    assert collisions == [os.path.relpath(p, build_urdf.URDF_DIR)
                          for p in decompose.pieces(decompose.TIP_MESH)]
    for f in _mesh_files(root):  # every mesh the engines load is there
        assert os.path.isfile(os.path.join(build_urdf.URDF_DIR, f)), f
    raw = ET.parse(build_urdf.sim_urdf("raw-mesh")).getroot()
    raw_tip = {l.get("name"): l for l in raw.findall("link")}[names.link_of("1", "tip")]
    assert [c.find("geometry/mesh").get("filename") for c in raw_tip.findall("collision")] == \
        ["meshes/ezgripper_gen2/SAKE_Finger_L2_Gen2.stl"]


def test_dart_resolves_the_descriptions_package_uris():
    """robot_description names meshes package://sake_sim/...: DART's loader finds
    them through the package directory the backend gives its resource retriever."""
    from sake_sim.backends.dart import parse_urdf
    g = parse_urdf(build_urdf.description_urdf("mesh"))
    meshes = 0
    for i in range(g.getNumBodyNodes()):
        bn = g.getBodyNode(i)
        for k in range(bn.getNumShapeNodes()):
            shape = bn.getShapeNode(k).getShape()
            if shape.getType() == "MeshShape":
                assert os.path.isfile(shape.getMeshPath()), shape.getMeshPath()
                assert min(shape.getBoundingBox().computeFullExtents()) > 1e-4  # loaded, not empty
                meshes += 1
    n_pieces = sum(len(decompose.pieces(m)) for m in decompose.MESHES[:1]) + 2 * sum(
        len(decompose.pieces(m)) for m in decompose.MESHES[1:])
    assert meshes == 5 + n_pieces  # five visuals, every collision piece


def test_joint_names_frames_and_limits_are_sakes():
    root = ET.parse(build_urdf.GRIPPER_URDF).getroot()
    joints = {j.get("name"): j for j in root.findall("joint")}
    for name in names.FINGER_JOINTS:
        j = joints[name]
        assert j.get("type") == "revolute"
        lim = j.find("limit")
        assert float(lim.get("lower")) == P.JOINT_LOWER
        assert float(lim.get("upper")) == P.JOINT_UPPER
        assert j.find("axis").get("xyz") == "0 1 0"
    o = joints["left_ezgripper_knuckle_palm_L1_1"].find("origin")
    assert o.get("xyz") == "0.072569 0.03 0" and o.get("rpy") == "-1.5708 0 1.57075"
    assert joints["left_ezgripper_knuckle_L1_L2_2"].find("origin").get("xyz") == "0.052 0 0"
    for sensor in names.SENSORS:  # four proximity sensor frames
        assert sensor + "_joint" in joints


def _inertial(path, link_name):
    root = ET.parse(path).getroot()
    link = [l for l in root.findall("link") if l.get("name") == link_name][0]
    i = link.find("inertial/inertia")
    xyz = [float(v) for v in link.find("inertial/origin").get("xyz").split()]
    return xyz, {k: float(v) for k, v in i.attrib.items()}


def test_box_inertias_are_computed_from_the_boxes_not_placeholders():
    _, i = _inertial(build_urdf.gripper_urdf_path("boxes"), names.link_of("1", "base"))
    size, _ = build_urdf.box_of(P.BASE_LINK_EXTENT)
    assert i["ixx"] == pytest.approx(P.FINGER_LINK_MASS * (size[1] ** 2 + size[2] ** 2) / 12,
                                     rel=1e-4)
    assert i["ixx"] < 1e-4  # SAKE's placeholder is 0.01


@pytest.mark.parametrize("part, link", [("palm", names.PALM_LINK),
                                        ("tip", names.link_of("2", "tip"))])
def test_mesh_inertias_come_from_the_meshs_volume_and_sakes_mass(part, link):
    """A solid of SAKE's mass filling the (watertight) mesh: its centre of mass and
    inertia about it, products included, checked against a brute-force sum over a
    voxel grid of the solid."""
    import trimesh
    com, i = _inertial(build_urdf.gripper_urdf_path("mesh"), link)
    mesh = trimesh.load(os.path.join(decompose.VISUAL_DIR, geometry.MESH_FILES[part]))
    mass = P.PALM_MASS if part == "palm" else P.FINGER_LINK_MASS
    pitch = 0.0015
    lo, hi = mesh.bounds
    zs = np.arange(lo[2] + pitch / 2, hi[2], pitch)
    pts = []
    for x in np.arange(lo[0] + pitch / 2, hi[0], pitch):
        for y in np.arange(lo[1] + pitch / 2, hi[1], pitch):
            hits = geometry.column_hits(mesh.triangles, x, y)
            inside = np.searchsorted(hits, zs) % 2 == 1  # odd crossings below: inside
            pts.extend((x, y, z) for z in zs[inside])
    pts = np.array(pts)
    c = pts.mean(axis=0)
    assert com == pytest.approx(c, abs=1e-3)
    d = pts - c
    m = mass / len(pts)
    ixx = m * (d[:, 1] ** 2 + d[:, 2] ** 2).sum()
    izz = m * (d[:, 0] ** 2 + d[:, 1] ** 2).sum()
    ixz = -m * (d[:, 0] * d[:, 2]).sum()
    scale = max(i["ixx"], i["izz"])
    assert i["ixx"] == pytest.approx(ixx, rel=0.1)
    assert i["izz"] == pytest.approx(izz, rel=0.1)
    assert i["ixz"] == pytest.approx(ixz, abs=0.05 * scale)
    _, box = _inertial(build_urdf.gripper_urdf_path("boxes"), link)
    assert abs(i["ixx"] - box["ixx"]) > 0.1 * box["ixx"]  # not the box's


@pytest.mark.parametrize("engine", backends.ENGINES)
@pytest.mark.parametrize("model", ["mesh", "boxes"])
def test_loads_and_steps_without_nan_or_limit_violation(engine, model):
    """Menagerie-style: 4 s of noisy driver commands over the soup can."""
    from sake_sim.orchestration.controller import GripperController
    from sake_sim.gripper.driver import Goal

    b = backends.create(engine, model=model)
    b.load(scene_for("soup_can"))
    c = GripperController(b)
    rng = random.Random(1)
    worst = 0.0
    for i in range(int(round(4.0 / c.period))):
        if i % 30 == 0:  # a new goal every 0.3 s
            goal = Goal.from_percent(rng.uniform(0, 100), rng.choice([0, 20, 50, 100]))
            c.command(goal)
        c.step()
        for q, v in zip(b.joint_positions(), b.joint_velocities()):
            assert math.isfinite(q) and math.isfinite(v)
            worst = max(worst, P.JOINT_LOWER - q, q - P.JOINT_UPPER)
    assert worst < 0.02, "joint limit violated by %.3f rad" % worst
    b.close()


def test_motor_model_and_gains_hold_on_the_fingers_smallest_inertia():
    """Checks the servo model's assumptions against every eigen-inertia of a finger's
    mass matrix (measured here with pybullet): the motor reaches its speed within a
    physics step (velocity source), the position loop is stable at the control
    period, and the spring torque held over a period (Bullet) stays well resolved.
    FINGER_MIN_INERTIA is the smallest over the models: the box model's (the mesh
    model's fingers are ~25 % heavier in their smallest mode, so they are safer)."""
    smallest = {}
    for model in ("boxes", "mesh"):
        b = backends.create("bullet", model=model)
        b.load(scene_for("empty"))
        p = b.client
        g = b._gripper
        movable = [j for j in range(p.getNumJoints(g)) if p.getJointInfo(g, j)[2] != p.JOINT_FIXED]
        idx = [movable.index(j) for j in b._joints[:2]]  # base 1, tip 1
        worst = 0.0
        for q in (0.0, 0.5, 1.0, 1.9):
            M = np.array(p.calculateMassMatrix(g, [0.0] + [q] * 4))[np.ix_(idx, idx)]
            worst = max(worst, max(np.linalg.eigvals(np.linalg.inv(M)).real))
        smallest[model] = 1.0 / worst
        b.close()
    assert smallest["boxes"] == pytest.approx(P.FINGER_MIN_INERTIA, rel=0.05)
    assert smallest["mesh"] > P.FINGER_MIN_INERTIA
    worst = 1.0 / smallest["boxes"]
    T, k = P.CONTROL_PERIOD, P.SERVO_TURN_PER_CLOSURE
    # The motor's back-EMF seen at a joint moving alone: least at the tip (smaller pulley).
    b_joint = P.SERVO_MOTOR_DAMPING * (k * tendon.TIP_WEIGHT) ** 2
    assert P.PHYSICS_TIMESTEP * b_joint * worst > 10.0  # motor time constant << one step
    b_closure = P.SERVO_MOTOR_DAMPING * k
    assert T * P.SERVO_KP / b_closure < 1.0  # discrete position loop, bound 2
    assert P.SERVO_KD < b_closure
    stiffest = max(P.BASE_SPRING_RATE, P.TIP_SPRING_RATE)
    assert math.sqrt(stiffest * worst) * T < 0.5  # spring torque held for a period


def test_the_descriptions_package_uris_resolve_as_rviz_resolves_them():
    """rviz (resource_retriever) maps package://<pkg>/ to rospack's path of <pkg>."""
    import rospkg
    from rosenv import ROOT, ros_env
    env = ros_env()
    pack = rospkg.RosPack(rospkg.get_ros_paths(env))
    base = pack.get_path(build_urdf.PACKAGE)
    assert os.path.samefile(base, ROOT)
    uris = _mesh_files(ET.parse(build_urdf.description_urdf("mesh")).getroot())
    pieces = len(decompose.pieces(decompose.PALM_MESH)) + 2 * (
        len(decompose.pieces(decompose.BASE_MESH)) + len(decompose.pieces(decompose.TIP_MESH)))
    assert len(uris) == 5 + pieces  # five visuals, every collision piece
    for uri in uris:
        assert uri.startswith("package://%s/" % build_urdf.PACKAGE)
        assert os.path.isfile(os.path.join(base, uri[len("package://%s/" % build_urdf.PACKAGE):]))


def test_first_hits_gives_the_nearest_face_of_a_mesh_along_each_ray():
    """The ray-triangle test DART's sensors use on meshes: a 10 cm cube's nearest face
    from either side, a ray along a face's middle, and a miss."""
    import trimesh
    cube = np.asarray(trimesh.creation.box(extents=(0.1, 0.1, 0.1)).triangles)
    starts = [(0, 0, 1), (0, 0, -1), (0.2, 0.01, 0.02), (1, 1, 1), (0, 0, 1)]
    ends = [(0, 0, -1), (0, 0, 1), (-0.2, 0.01, 0.02), (2, 2, 2), (0, 0, 0.06)]
    f = sensors.first_hits(starts, ends, cube)
    assert f[:3] == pytest.approx([0.475, 0.475, 0.375])
    assert math.isinf(f[3]) and math.isinf(f[4])  # beside it; short of its top
    assert math.isinf(sensors.first_hits(starts, ends, np.zeros((0, 3, 3)))[0])
