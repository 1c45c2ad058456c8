"""The scene's markers for RViz (sake_sim.ros.visuals): pure message building."""
import os

import pytest
from visualization_msgs.msg import Marker

from rosenv import ROOT
from sake_sim.ros import visuals
from sake_sim.scenes.named import scene_for
from sake_sim.scenes.scene_file import load_scene


def by_frame(array):
    return {m.header.frame_id: m for m in array.markers}


def test_each_primitive_is_drawn_as_itself_in_its_own_frame():
    scene = scene_for("soup_can")  # a cylinder
    m = by_frame(visuals.object_markers(scene, "world", None))["soup_can"]
    spec = scene.objects[0]
    assert m.type == Marker.CYLINDER and m.frame_locked and m.action == Marker.ADD
    assert (m.scale.x, m.scale.y, m.scale.z) == (spec.size[0], spec.size[0], spec.size[1])
    assert (m.pose.position.x, m.pose.position.y, m.pose.position.z) == (0.0, 0.0, 0.0)
    assert (m.color.r, m.color.g, m.color.b, m.color.a) == pytest.approx(spec.rgba)
    box = by_frame(visuals.object_markers(scene_for("cracker_box"), "world", None))
    assert box["cracker_box"].type == Marker.CUBE
    ball = by_frame(visuals.object_markers(scene_for("tennis_ball"), "world", None))
    assert ball["tennis_ball"].type == Marker.SPHERE


def test_a_urdf_object_is_the_box_of_its_extent_and_the_table_is_in_the_world():
    scene = load_scene(os.path.join(ROOT, "launch", "pick_place.yaml"))
    scene_two = load_scene(os.path.join(ROOT, "test", "assets", "scene_two.yaml"))
    markers = by_frame(visuals.object_markers(scene_two, "world", None))
    urdf = [o for o in scene_two.objects if o.shape == "urdf"][0]
    m = markers[urdf.name]
    (x0, x1), (y0, y1), (z0, z1) = urdf.extent
    assert m.type == Marker.CUBE and m.color.a == visuals.EXTENT_ALPHA
    assert (m.scale.x, m.scale.y, m.scale.z) == pytest.approx((x1 - x0, y1 - y0, z1 - z0))
    assert m.pose.position.z == pytest.approx(0.5 * (z0 + z1))
    table = by_frame(visuals.object_markers(scene, "world", None))["world"]
    assert (table.scale.x, table.scale.y, table.scale.z) == scene.table.size
    assert table.pose.position.z == pytest.approx(0.5 * scene.table.size[2])
    ids = [m.id for m in visuals.object_markers(scene, "world", None).markers]
    assert len(set(ids)) == len(ids)  # RViz keeps one marker per (ns, id)


def test_no_object_can_take_the_world_frame_or_the_markers_topic():
    from sake_sim.ros import node
    from sake_sim.scenes import scene_file
    assert {node.WORLD_FRAME, node.MARKERS} <= scene_file.RESERVED_NAMES
