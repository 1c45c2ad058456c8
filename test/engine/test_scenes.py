"""Objects placed by their own extent, scene files, yaw: engine-free and on each engine."""
import math
import os

import pytest

from sake_sim import backends
from sake_sim.gripper import params as P
from sake_sim.model import names
from sake_sim.scenes.extent import mesh_triangles, urdf_extent
from sake_sim.scenes.objects import PALM_DEPTH
from sake_sim.scenes.named import scene_for
from sake_sim.scenes.scene_file import load_scene

ASSETS = os.path.join(os.path.dirname(os.path.dirname(__file__)), "assets")
PIPE = os.path.join(ASSETS, "pipe_90mm.urdf")
CUBE = os.path.join(ASSETS, "cube_20mm.urdf")
SCENE = os.path.join(ASSETS, "scene_two.yaml")
MARGIN = 0.0012  # m: the largest collision margin of the engines (pybullet's 1 mm on meshes)


def test_urdf_extent_comes_from_the_collision_geometry():
    (x0, x1), (y0, y1), (z0, z1) = urdf_extent(PIPE)  # a cylinder 45 mm above its origin
    assert (z0, z1) == pytest.approx((0.0, 0.09), abs=1e-9)
    assert (x0, x1) == pytest.approx((-0.03, 0.03), abs=1e-6)
    assert (y0, y1) == pytest.approx((-0.03, 0.03), abs=1e-6)
    (_, _), (_, _), (z0, z1) = urdf_extent(CUBE)  # a mesh, 5 mm above its origin
    assert (z0, z1) == pytest.approx((-0.005, 0.015), abs=1e-9)


@pytest.mark.parametrize("path, height", [(PIPE, 0.09), (CUBE, 0.02)])
def test_a_urdf_object_stands_on_the_floor_and_the_palm_clears_its_top(path, height):
    scene = scene_for(path)
    assert scene.objects[0].height == pytest.approx(height, abs=1e-9)
    (xyz, quat), = scene.placements(0)
    assert xyz[2] == pytest.approx(-urdf_extent(path)[2][0])  # bottom on the floor
    palm_face = scene.mount_height - PALM_DEPTH
    assert palm_face - height == pytest.approx(P.PALM_CLEARANCE)


def _lowest_point(engine_backend, name, path):
    """World z of the object's lowest collision point, from its pose and extent."""
    from sake_sim.orchestration.metrics import rotate
    (x, y, z), q = engine_backend.object_pose(name)
    (x0, x1), (y0, y1), (z0, z1) = urdf_extent(path)
    return min(z + rotate(q, (cx, cy, cz))[2] for cx in (x0, x1) for cy in (y0, y1)
               for cz in (z0, z1))


@pytest.mark.parametrize("engine", backends.ENGINES)
@pytest.mark.parametrize("path", [PIPE, CUBE])
def test_a_urdf_object_rests_where_it_was_placed_in_each_engine(engine, path):
    """Neither sunk into the floor nor dropped onto it: after 1 s it has moved by less
    than a collision margin (pybullet gives a URDF's mesh a 1 mm margin, so the
    cube settles 1 mm up there; before the extent was used, a 90 mm object started
    30 mm deep in the floor), and the palm hangs the clearance above its top."""
    b = backends.create(engine)
    scene = scene_for(path)
    b.load(scene)
    name = scene.objects[0].name
    start = b.object_pose(name)[0]
    assert _lowest_point(b, name, path) == pytest.approx(0.0, abs=1e-6)
    b.step(1000)
    end = b.object_pose(name)[0]
    assert math.dist(start, end) < MARGIN, (start, end)
    assert abs(_lowest_point(b, name, path)) < MARGIN
    palm_z = b.link_pose(names.PALM_LINK)[0][2]
    top = _lowest_point(b, name, path) + scene.objects[0].height
    assert palm_z - PALM_DEPTH - top == pytest.approx(P.PALM_CLEARANCE, abs=MARGIN)
    b.close()


def test_a_scene_file_places_several_objects_with_their_yaws():
    scene = load_scene(SCENE)
    assert [o.name for o in scene.objects] == ["pipe_90mm", "can"]
    assert scene.palm_clearance == 0.01
    # the palm starts over the first object, the pipe; the taller can stands beside it,
    # not under the palm, so the pipe's top sets the height
    assert scene.target == "pipe_90mm" and scene.start == (0.0, 0.0)
    assert scene.mount_height == pytest.approx(scene.objects[0].height + 0.01 + PALM_DEPTH)
    assert scene.objects[0].height < 0.1
    (pipe_xyz, pipe_q), (can_xyz, can_q) = scene.placements(0)
    assert pipe_xyz == pytest.approx((0.0, 0.0, 0.0))
    assert can_xyz == pytest.approx((0.15, 0.05, 0.0505))
    assert 2 * math.atan2(pipe_q[2], pipe_q[3]) == pytest.approx(0.5)
    assert 2 * math.atan2(can_q[2], can_q[3]) == pytest.approx(1.0)


def test_a_seed_turns_and_shifts_the_objects_within_the_noise():
    scene = scene_for("cracker_box", position_noise=0.01, yaw_noise=0.2)
    (xyz0, q0), = scene.placements(0)
    (xyz1, q1), = scene.placements(1)
    assert q0 == (0.0, 0.0, 0.0, 1.0)
    yaw = 2 * math.atan2(q1[2], q1[3])
    assert 0.0 < abs(yaw) <= 0.2 and abs(xyz1[0]) <= 0.01 and xyz1 != xyz0
    assert scene.placements(1) == scene.placements(1)  # seeded


@pytest.mark.parametrize("engine", backends.ENGINES)
def test_reset_applies_the_scene_file_poses_in_each_engine(engine):
    scene = load_scene(SCENE)
    b = backends.create(engine)
    b.load(scene)
    for o, (xyz, quat) in zip(scene.objects, scene.placements(0)):
        got_xyz, got_q = b.object_pose(o.name)
        assert got_xyz == pytest.approx(xyz, abs=1e-6)
        assert abs(sum(a * c for a, c in zip(got_q, quat))) == pytest.approx(1.0, abs=1e-6)
    b.close()


def _write(tmp_path, text, name="scene.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


@pytest.mark.parametrize("text, message", [
    ("objects: []\ncamera: 1\n", "unknown key(s) camera"),
    ("objects:\n  - object: soup_can\n    colour: red\n", "objects[0]: unknown key(s) colour"),
    ("objects:\n  - object: missing.urdf\n", "missing.urdf does not exist"),
    ("objects:\n  - object: banana\n", "unknown object 'banana'"),
    ("objects:\n  - object: soup_can\n    position: [0, 0, 1, 2]\n", "position must be [x, y]"),
    ("objects:\n  - object: soup_can\n    yaw: north\n", "yaw must be a number"),
    ("objects: {soup_can: 1}\n", "'objects' must be a list"),
    ("objects: [\n", "not valid YAML"),
    ("table: [1, 2]\nobjects: []\n", "table must be a mapping with a 'size'"),
    ("table: {size: [0.4, 0.6]}\nobjects: []\n", "size must be [x, y, z], positive"),
    ("table: {size: [0.4, 0.6, -0.2]}\nobjects: []\n", "size must be [x, y, z], positive"),
    ("table: {size: [0.4, 0.6, 0.2], position: [0, .nan]}\nobjects: []\n",
     "table: position must be [x, y]"),
    ("table: {size: [0.4, 0.6, 0.2], legs: 4}\nobjects: []\n", "table: unknown key(s) legs"),
    ("objects:\n  - object: soup_can\n    name: markers\n", "objects[0]: name 'markers' is taken"),
    ("objects:\n  - object: soup_can\n    name: world\n", "name 'world' is taken"),
])
def test_a_bad_scene_file_is_a_clear_error(tmp_path, text, message):
    with pytest.raises(ValueError) as e:
        load_scene(_write(tmp_path, text))
    assert message in str(e.value)
    assert "scene.yaml" in str(e.value)  # the error names the file


def test_a_scene_file_that_does_not_exist_is_a_clear_error(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        scene_for(str(tmp_path / "nowhere.yaml"))


def test_the_comparison_rejects_a_bad_scene_before_running(tmp_path, capsys):
    from sake_sim.compare.cli import main
    bad = _write(tmp_path, "objects:\n  - object: soup_can\n    mass: 2\n")
    with pytest.raises(SystemExit):
        main(["--scene", bad, "--out", str(tmp_path / "out"), "--quiet"])
    assert "unknown key(s) mass" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()  # stopped before anything started


TABLE_SCENE = """table: {size: [0.4, 0.6, 0.2], position: [0.05, 0.0]}
objects:
  - object: soup_can
    position: [0.05, -0.15]
  - object: tennis_ball
    position: [0.5, 0.0]
"""


def test_objects_over_the_table_stand_on_it_and_the_palm_clears_their_top(tmp_path):
    scene = load_scene(_write(tmp_path, TABLE_SCENE))
    (can, _), (ball, _) = scene.placements(0)
    assert can[2] == pytest.approx(0.2 + 0.5 * 0.101)  # on the table's top
    assert ball[2] == pytest.approx(0.5 * 0.067, abs=0.005)  # off it: on the floor
    assert scene.mount_height == pytest.approx(0.2 + 0.101 + P.PALM_CLEARANCE + PALM_DEPTH)
    from sake_sim.scenes.objects import lowest_lift
    assert lowest_lift(scene) == pytest.approx(PALM_DEPTH - scene.mount_height + 0.2)


@pytest.mark.parametrize("engine", backends.ENGINES)
def test_the_table_is_static_and_objects_rest_on_it_in_each_engine(engine, tmp_path):
    b = backends.create(engine)
    b.load(load_scene(_write(tmp_path, TABLE_SCENE)))
    start = b.object_pose("soup_can")[0]
    for _ in range(100):
        b.step(10)  # 1 s
    assert b.object_pose("soup_can")[0] == pytest.approx(start, abs=1e-3)
    b.close()


def test_mesh_triangles_are_the_urdfs_collision_mesh_in_its_link_frame():
    """What DART's proximity rays meet in place of a mesh (backends/dart.py): the
    20 mm cube's 12 triangles, 5 mm above the link origin; none for primitives."""
    tri = mesh_triangles(os.path.join(ASSETS, "cube_20mm.urdf"))
    assert tri.shape == (12, 3, 3)
    points = tri.reshape(-1, 3)
    assert points.min(0) == pytest.approx((-0.01, -0.01, -0.005))
    assert points.max(0) == pytest.approx((0.01, 0.01, 0.015))
    assert mesh_triangles(os.path.join(ASSETS, "pipe_90mm.urdf")).shape == (0, 3, 3)


def _scene_file(tmp_path, text):
    path = tmp_path / "scene.yaml"
    path.write_text(text)
    return str(path)


@pytest.mark.parametrize("text, words", [
    ("objects:\n  - object: soup_can\n    position: [0.0, 0.0]\n"
     "  - object: coffee_can\n    position: [0.07, 0.0]\n", "'soup_can' and 'coffee_can' overlap"),
    ("objects:\n  - object: soup_can\n    position: [1000, 0]\n", "outside the world"),
    ("table:\n  size: [0.4, 0.6, 0.2]\n  position: [0.0, 0.0]\n"
     "objects:\n  - object: soup_can\n    position: [0.2, 0.0]\n", "on the table's edge"),
    ("objects:\n  - object: cracker_box\n    position: [0.0, 0.0]\n    yaw: 1.57\n"
     "  - object: soup_can\n    position: [0.0, 0.1]\n", "'cracker_box' and 'soup_can' overlap"),
])
def test_a_scene_whose_objects_stand_wrong_is_refused_naming_object_and_rule(tmp_path, text,
                                                                              words):
    with pytest.raises(ValueError, match=words):
        load_scene(_scene_file(tmp_path, text))


def test_objects_that_touch_or_stand_apart_on_and_beside_the_table_are_accepted(tmp_path):
    scene = load_scene(_scene_file(tmp_path, (
        "table:\n  size: [0.4, 0.6, 0.2]\n  position: [0.0, 0.0]\n"
        "objects:\n  - object: soup_can\n    position: [0.0, 0.0]\n"
        "  - object: soup_can\n    position: [0.066, 0.0]\n"        # touching
        "  - object: cracker_box\n    position: [0.0, 0.2]\n"       # on the table
        "  - object: tennis_ball\n    position: [0.4, 0.0]\n")))    # beside it, on the floor
    assert len(scene.objects) == 4


def test_a_urdf_link_with_collision_but_no_inertial_is_refused(tmp_path):
    from sake_sim.scenes.validate import ObjectFileError, check_urdf
    path = tmp_path / "no_inertial.urdf"
    path.write_text('<robot name="x"><link name="body"><collision><geometry>'
                    '<box size="0.05 0.05 0.05"/></geometry></collision></link></robot>')
    with pytest.raises(ObjectFileError, match="'body'.*no <inertial>"):
        check_urdf(str(path))


# --- the grasp's own object: where the palm starts ------------------------------------
CAN_AND_TALL_BOX = """
objects:
  - {object: soup_can, position: [0.0, 0.0]}
  - {object: cracker_box, position: [0.3, 0.0]}
"""


def test_a_taller_object_elsewhere_leaves_the_palm_just_above_its_target(tmp_path):
    scene = load_scene(_scene_file(tmp_path, CAN_AND_TALL_BOX))
    can, box = scene.objects
    assert box.height > can.height + 0.1
    assert scene.target == "soup_can" and scene.start == (0.0, 0.0)
    assert scene.mount_height == pytest.approx(can.height + P.PALM_CLEARANCE + PALM_DEPTH)


def test_the_can_is_grasped_with_a_taller_box_30_cm_away(tmp_path):
    """Before the palm started over its own object, it started 5 mm above the box's top,
    11 cm above the can, and lifted nothing without a word."""
    from sake_sim.orchestration.trial import run_trial
    m, _ = run_trial(_scene_file(tmp_path, CAN_AND_TALL_BOX), "bullet", seed=0)
    assert m["held"] and m["lifted_mm"] > 80.0


def test_a_taller_neighbour_under_the_palms_footprint_raises_the_start(tmp_path):
    """A wood block whose footprint reaches under the palm (not touching the can): the
    palm comes down no lower than the clearance above the block's top."""
    scene = load_scene(_scene_file(tmp_path, """
objects:
  - {object: soup_can, position: [0.0, 0.0]}
  - {object: wood_block, position: [-0.09, 0.0]}
"""))
    block = scene.objects[1]
    assert scene.mount_height == pytest.approx(block.height + P.PALM_CLEARANCE + PALM_DEPTH)


def test_a_target_by_name_puts_the_palm_over_it(tmp_path):
    text = CAN_AND_TALL_BOX + "target: cracker_box\n"
    scene = load_scene(_scene_file(tmp_path, text))
    assert scene.target == "cracker_box" and scene.start == (0.3, 0.0)
    assert scene.mount_height == pytest.approx(
        scene.objects[1].height + P.PALM_CLEARANCE + PALM_DEPTH)
    b = backends.create("bullet")
    b.load(scene)
    x, y, _ = b.link_pose(names.PALM_LINK)[0]
    assert (x, y) == pytest.approx((0.3, 0.0), abs=1e-6)
    b.close()
    # the caller's target wins over the file's; an unknown one is named with the choices
    assert scene_for(_scene_file(tmp_path, text), target="soup_can").start == (0.0, 0.0)
    with pytest.raises(ValueError, match="target 'mug' is not one of its objects"):
        load_scene(_scene_file(tmp_path, CAN_AND_TALL_BOX + "target: mug\n"))


def test_a_target_the_arm_cannot_reach_is_an_error_before_anything_runs(tmp_path):
    scene = load_scene(_scene_file(tmp_path, """
target: far
objects:
  - {object: soup_can, position: [0.0, 0.0]}
  - {object: soup_can, name: far, position: [1.5, 0.0]}
"""))
    b = backends.create("bullet", mount="iiwa")
    with pytest.raises(ValueError, match="the iiwa cannot reach the palm's start over far"):
        b.load(scene)
    b.close()
