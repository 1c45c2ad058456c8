"""The mount seam: what carries the palm, behind one interface (sake_sim.mounts).

Lift and gantry on both engines: the backend drives whatever mount joints the
model declares, the mount moves the palm on min-jerk paths within its travel,
stops where it is blocked, and the trial measures tilt in the palm's frame.
"""
import math
import re
import os
import xml.etree.ElementTree as ET

import pytest

from sake_sim import backends
from sake_sim.orchestration import metrics as M
from sake_sim.orchestration.trial import run_trial
from sake_sim.gripper import params as P
from sake_sim.orchestration.controller import GripperController
from sake_sim.gripper.driver import Goal
from sake_sim.model import build_urdf, names
from sake_sim.model import iiwa as arm
from sake_sim.model import mounts as described
from sake_sim.mounts import iiwa
from sake_sim.scenes.named import scene_for


@pytest.fixture(params=backends.ENGINES)
def engine(request):
    return request.param


def make(engine, mount, obj="empty"):
    b = backends.create(engine, mount=mount)
    b.load(scene_for(obj))
    return b, GripperController(b)


def palm(b):
    return b.link_pose(names.PALM_LINK)[0]


def test_the_backend_drives_the_mount_joints_its_model_declares(engine):
    for mount, joints in (("lift", (described.LIFT_JOINT,)),
                          ("gantry", (described.GANTRY_X_JOINT, described.GANTRY_Y_JOINT,
                                      described.LIFT_JOINT))):
        b = backends.create(engine, mount=mount)
        b.load(scene_for("empty"))
        assert b.mount_joints == joints
        assert b.mount_positions() == (0.0,) * len(joints)
        b.close()


@pytest.mark.parametrize("mount, root", (("lift", "left_ezgripper_mount"),
                                         ("iiwa", arm.LINKS[0])))
def test_the_backend_says_where_its_models_root_stands_in_the_world(engine, mount, root):
    """(The node's world -> root transform on /tf_static.) It is the engine's own pose
    of that link: where the mount placed the model, upright."""
    b, _ = make(engine, mount, "soup_can")
    try:
        assert b.root_link == root
        expected = (0.0, 0.0, scene_for("soup_can").mount_height) if mount == "lift" \
            else arm.BASE_POSITION
        assert b.root_position == pytest.approx(expected, abs=1e-12)
        position, orientation = b.link_pose(root)
        assert position == pytest.approx(b.root_position, abs=1e-9)
        assert orientation == pytest.approx((0.0, 0.0, 0.0, 1.0), abs=1e-9)
    finally:
        b.close()


def test_the_mount_joints_are_read_from_the_urdf_not_from_a_list():
    root = ET.parse(build_urdf.sim_urdf("boxes", "gantry")).getroot()
    movable = [j.get("name") for j in root.findall("joint") if j.get("type") != "fixed"]
    declared = build_urdf.mount_joints(build_urdf.sim_urdf("boxes", "gantry"))
    assert set(declared) == set(movable) - set(names.FINGER_JOINTS)
    assert len(declared) == 3


def test_unknown_mount_is_a_clear_error():
    with pytest.raises(ValueError, match="unknown mount 'crane'; choose one of: lift, gantry, iiwa"):
        backends.create("bullet", mount="crane")


def test_the_gantry_moves_the_palm_to_an_offset_in_x_y_and_z(engine):
    b, c = make(engine, "gantry")
    x0, y0, z0 = palm(b)
    target = c.move_palm(0.10, -0.05, 0.04)
    assert target == (0.10, -0.05, 0.04)
    assert c.mount.moving
    c.run(1.5)  # min-jerk: 1.875 * 0.10 / 0.2 = 0.94 s
    assert not c.mount.moving
    x, y, z = palm(b)
    assert (x - x0, y - y0, z - z0) == pytest.approx(target, abs=0.002)
    assert c.mount.palm_offset() == pytest.approx(target, abs=0.002)
    assert c.mount.stalled is None


def test_the_gantry_moves_its_axes_together_on_one_straight_line(engine):
    """One duration for every axis: half way in time the palm is half way along each."""
    b, c = make(engine, "gantry")
    c.move_palm(0.10, 0.05, 0.0)
    duration = 1.875 * 0.10 / P.LIFT_SPEED
    c.run(0.5 * duration)
    x, y, _ = c.mount.palm_offset()
    assert x == pytest.approx(0.05, abs=0.003) and y == pytest.approx(0.025, abs=0.003)


def test_a_palm_target_outside_the_travel_is_clipped(engine):
    b, c = make(engine, "gantry")
    x, y, z = c.move_palm(2.0, -2.0, -5.0)
    assert (x, y) == (described.GANTRY_TRAVEL, -described.GANTRY_TRAVEL)
    assert z == pytest.approx(c.lowest_lift())  # the palm's face on the floor


def test_the_lift_moves_only_along_z(engine):
    b, c = make(engine, "lift")
    with pytest.raises(ValueError, match="the lift mount moves the palm only along z; "
                                         "the offset along x must be 0"):
        c.move_palm(0.1, 0.0, 0.0)
    with pytest.raises(ValueError, match="finite"):
        c.move_palm(0.0, 0.0, math.nan)
    assert not c.mount.moving  # a refused target starts nothing
    assert c.move_palm(0.0, 0.0, 0.05) == (0.0, 0.0, 0.05)


@pytest.mark.parametrize("mount", described.MOUNTS)
def test_lift_to_is_move_palm_along_z(engine, mount):
    b, c = make(engine, mount)
    z0 = palm(b)[2]
    assert c.lift_to(0.06) == 0.06
    assert c.mount.references[-1].goal == 0.06  # the lift is the last axis on both
    c.run(1.0)
    assert palm(b)[2] - z0 == pytest.approx(0.06, abs=0.002)
    assert c.mount.palm_offset()[:2] == pytest.approx((0.0, 0.0), abs=1e-4)


def test_a_streamed_set_point_is_tracked_and_ends_a_move(engine):
    b, c = make(engine, "gantry")
    c.move_palm(0.0, 0.0, 0.2)
    c.run(0.1)
    c.mount.servo_to((0.02, 0.0, 0.03))
    assert not c.mount.moving
    c.run(0.5)
    assert c.mount.palm_offset() == pytest.approx((0.02, 0.0, 0.03), abs=0.001)


def test_a_gantry_move_down_onto_the_object_stops_on_it(engine):
    """The lift's stall check on the gantry: closed in the air, sent sideways and down
    onto the can, it stops where it is blocked instead of crushing the fingers."""
    b, c = make(engine, "gantry", "soup_can")
    c.lift_to(0.3)
    c.run(3.0)
    c.command(Goal.from_percent(0.0, 100.0))
    c.run(2.0)
    c.move_palm(0.01, 0.0, -0.1)
    c.run(3.0)
    assert c.mount.stalled is not None and c.mount.stalled[2] > -0.1
    assert c.lift_stalled == c.mount.stalled[2]
    assert c.mount.palm_offset() == pytest.approx(c.mount.stalled, abs=0.003)
    assert b.object_pose("soup_can")[0][2] > 0.5 * 0.101 - 0.003  # not pushed into the floor


def test_the_papers_sequence_holds_the_can_on_the_gantry(engine):
    """The trial (its shake through the mount) grasps the same on the gantry as on the lift."""
    m, _ = run_trial("soup_can", engine, seed=0, mount="gantry")
    assert m["mount"] == "gantry"
    assert m["held"] and m["lifted_mm"] > 80.0 and m["slip_mm"] < 10.0 and m["released"]


def test_rotation_in_a_frame_is_the_turn_relative_to_that_frame():
    """Palm-frame tilt: an object turning with a tilted palm has not turned in the grasp."""
    def about(axis, angle):
        s = math.sin(0.5 * angle)
        return tuple(a * s for a in axis) + (math.cos(0.5 * angle),)
    palm0, palm1 = about((0, 0, 1), 0.0), about((1, 0, 0), 0.5)  # the palm tilts 0.5 rad
    obj0 = about((0, 1, 0), 0.2)
    obj1 = M.quat_multiply(palm1, obj0)  # carried rigidly by the palm
    assert M.rotation_deg(obj0, obj1) == pytest.approx(math.degrees(0.5), abs=1e-6)  # world
    assert M.rotation_deg(M.in_frame_rotation(palm0, obj0),
                          M.in_frame_rotation(palm1, obj1)) == pytest.approx(0.0, abs=1e-4)
    turned = M.quat_multiply(palm1, M.quat_multiply(about((0, 0, 1), 0.3), obj0))
    assert M.rotation_deg(M.in_frame_rotation(palm0, obj0),
                          M.in_frame_rotation(palm1, turned)) == pytest.approx(
                              math.degrees(0.3), abs=1e-4)


# --- the arm: a KUKA LBR iiwa 14 R820 ------------------------------------------
def test_the_iiwa_model_has_kukas_published_speed_and_torque_limits():
    """KUKA's LBR iiwa 14 R820 axis data (mounts.iiwa): the file's 10 rad/s and
    300 N m placeholders are gone, and the position limits are the spec's."""
    root = ET.parse(build_urdf.sim_urdf("boxes", "iiwa")).getroot()
    joints = {j.get("name"): j for j in root.findall("joint")}
    speeds_deg = (85, 85, 100, 75, 130, 135, 135)
    torques = (320, 320, 176, 176, 110, 40, 40)
    ranges_deg = (170, 120, 170, 120, 170, 120, 175)
    for k, name in enumerate(arm.JOINTS):
        limit = joints[name].find("limit")
        assert float(limit.get("velocity")) == pytest.approx(math.radians(speeds_deg[k]), rel=1e-5)
        assert float(limit.get("effort")) == torques[k]
        assert float(limit.get("upper")) == pytest.approx(math.radians(ranges_deg[k]), rel=1e-5)
        assert float(limit.get("lower")) == -float(limit.get("upper"))
        assert joints[name].find("dynamics") is None  # no damping: the motors are the control
    assert build_urdf.mount_joints(build_urdf.sim_urdf("boxes", "iiwa")) == arm.JOINTS


def test_the_iiwa_meshes_are_in_the_package_with_convex_collision():
    root = ET.parse(build_urdf.description_urdf("boxes", "iiwa")).getroot()
    links = {l.get("name"): l for l in root.findall("link")}
    for name in arm.LINKS:
        visual = links[name].find("visual/geometry/mesh").get("filename")
        collision = links[name].find("collision/geometry/mesh").get("filename")
        assert visual.startswith(build_urdf.PACKAGE_URI + "meshes/kuka_iiwa/")
        path = os.path.join(build_urdf.URDF_DIR, collision[len(build_urdf.PACKAGE_URI):])
        import trimesh
        hull = trimesh.load(path)
        assert hull.is_convex and hull.is_watertight
    licence = os.path.join(build_urdf.URDF_DIR, "meshes", "kuka_iiwa", "LICENSE-lbr_iiwa.txt")
    assert "Redistribution and use in source and binary forms" in open(licence).read()


@pytest.fixture(scope="module")
def iiwa_trials():
    """The paper's trial (close, lift, 10 s hold, shake, open) with the arm as mount."""
    return {e: run_trial("soup_can", e, seed=0, mount="iiwa")[0] for e in backends.ENGINES}


def test_the_iiwa_holds_its_home_with_the_palm_over_the_scene(engine):
    b, c = make(engine, "iiwa", "soup_can")
    (x, y, z), quat = b.link_pose(names.PALM_LINK)
    assert (x, y, z) == pytest.approx((0.0, 0.0, b.scene.mount_height), abs=1e-3)
    assert M.rotation_deg(quat, (0.0, math.sqrt(0.5), 0.0, math.sqrt(0.5))) < 0.2  # as the lift's
    home = b.mount_positions()
    c.run(2.0)  # gravity on the arm and the gripper, the joints' servos holding
    assert b.mount_positions() == pytest.approx(home, abs=1e-3)
    assert max(abs(v) for v in b.mount_velocities()) < 1e-2


def test_the_iiwa_moves_the_palm_on_a_line_within_kukas_joint_speeds(engine):
    b, c = make(engine, "iiwa")
    _, quat0 = b.link_pose(names.PALM_LINK)
    assert c.move_palm(0.1, 0.25, 0.05) == (0.1, 0.25, 0.05)
    fastest = [0.0] * 7
    for _ in range(300):  # 1.875 * 0.274 m / 0.2 m/s = 2.6 s
        c.step()
        fastest = [max(f, abs(v)) for f, v in zip(fastest, b.mount_velocities())]
    assert not c.mount.moving and c.mount.stalled is None
    assert c.mount.palm_offset() == pytest.approx((0.1, 0.25, 0.05), abs=0.002)
    assert M.rotation_deg(quat0, b.link_pose(names.PALM_LINK)[1]) < 0.5  # orientation held
    for f, limit in zip(fastest, arm.JOINT_SPEED_LIMITS):
        assert f <= 1.02 * limit
    assert max(fastest) > 0.05  # it did move


def test_an_unreachable_palm_target_is_refused(engine):
    b, c = make(engine, "iiwa")
    with pytest.raises(ValueError, match="the iiwa cannot reach"):
        c.move_palm(1.5, 0.0, 0.0)
    assert not c.mount.moving


def test_the_iiwa_grasps_lifts_holds_and_shakes_the_can(iiwa_trials, engine):
    """Stable while the gripper grasps: the same trial as on the lift, the same outcome."""
    m = iiwa_trials[engine]
    assert m["mount"] == "iiwa"
    assert m["held"] and m["lifted_mm"] > 80.0 and m["released"]
    assert m["slip_mm"] < 10.0 and m["creep_mm"] < 5.0 and m["tilt_deg"] < 20.0


def test_the_arm_moves_as_prescribed_and_the_gripper_rides_its_flange(engine):
    """The engines move the arm's joints exactly as commanded (backends.prescribed): the
    palm the engine simulates sits where the arm's kinematics put the flange."""
    b, c = make(engine, "iiwa")
    c.move_palm(0.05, -0.1, 0.08)
    for _ in range(150):
        c.step()
    kin = iiwa.kinematics_of(b.urdf_path)
    p, _ = kin.forward(b.mount_positions())
    expected = tuple(a + o for a, o in zip(p, arm.BASE_POSITION))
    assert b.link_pose(names.PALM_LINK)[0] == pytest.approx(expected, abs=1e-3)
    link7 = kin.link_poses(b.mount_positions())[6]
    assert link7[0] == "iiwa_link_7"
    assert b.link_pose("iiwa_link_7")[0] == pytest.approx(
        tuple(a + o for a, o in zip(link7[1], arm.BASE_POSITION)), abs=1e-6)


def test_the_flange_carries_the_gripper_and_the_lifted_can(engine):
    b, c = make(engine, "iiwa", "soup_can")
    c.run(0.2)
    force, _ = b.flange_load()
    gripper = P.PALM_MASS + 4 * P.FINGER_LINK_MASS
    assert force[2] == pytest.approx(gripper * P.GRAVITY, rel=0.02)
    c.command(Goal.from_percent(0.0, 100.0))
    c.run(2.0)
    c.lift_to(0.1)
    c.run(2.0)
    assert b.object_pose("soup_can")[0][2] > 0.09  # held
    can = b.scene.objects[0].mass
    force, _ = b.flange_load()
    assert force[2] == pytest.approx((gripper + can) * P.GRAVITY, rel=0.1)
    assert c.mount.overload is None


class _StubArm:
    """Pure logic: a backend with the arm's URDF at home and a chosen flange load."""
    name, mount, time = "stub", "iiwa", 0.0

    def __init__(self, load):
        self.urdf_path = build_urdf.sim_urdf("boxes", "iiwa")
        self.mount_joints = arm.JOINTS
        self.mount_home = iiwa.HOME_SEED
        self.load, self.sent = load, None

    def mount_positions(self):
        return self.mount_home

    def flange_load(self):
        return self.load

    def set_mount_velocities(self, v, forces):
        self.sent = tuple(v)


def test_a_speed_change_is_scaled_to_kukas_torques_and_an_unholdable_load_stops_the_arm():
    b = _StubArm(((0.0, 0.0, -10.0), (0.0, 0.0, 0.0)))
    m = iiwa.IiwaMount(b)
    # A2 from rest to -1.4 rad/s in a period, against gravity: ~385 N m at home.
    jump = [0.0, -1.4, 0.0, 0.0, 0.0, 0.0, 0.0]
    v = m._within_torque_limits(b.mount_home, jump)
    assert -1.4 < v[1] < -0.5  # it would need more than KUKA's 320 N m: accelerated less
    qdd = [x / P.CONTROL_PERIOD for x in v]
    tau = m.dynamics.torques(b.mount_home, [0.0] * 7, qdd, (0.0, 0.0, -10.0), (0.0, 0.0, 0.0))
    assert max(abs(t) / lim for t, lim in zip(tau, arm.JOINT_TORQUE_LIMITS)) \
        == pytest.approx(1.0, abs=0.01)
    assert m.overload is None
    b.load = ((0.0, 0.0, -2000.0), (0.0, 0.0, 0.0))  # 200 kg at the flange
    b.time = iiwa.LOAD_PERIOD  # read again
    assert m._within_torque_limits(b.mount_home, jump) == [0.0] * 7
    assert "iiwa_joint_4 needs" in m.overload and "over KUKA's 176 N m" in m.overload


def test_after_an_overload_stop_a_motion_that_gives_way_runs_and_one_that_pushes_stops():
    b = _StubArm(((0.0, 0.0, -2000.0), (0.0, 0.0, 0.0)))  # 200 kg at the flange
    m = iiwa.IiwaMount(b)
    jump = [0.0, -1.4, 0.0, 0.0, 0.0, 0.0, 0.0]
    assert m._within_torque_limits(b.mount_home, jump) == [0.0] * 7  # stopped
    bias = m.dynamics.torques(b.mount_home, [0.0] * 7, [0.0] * 7, *b.load)
    yielding = [-0.01 * (1 if t > 0 else -1) for t in bias]  # the load does work on it
    m.overload = None  # a new goal (follow) clears it
    assert m._within_torque_limits(b.mount_home, yielding) == yielding
    assert m.overload is None
    pushing = [-x for x in yielding]
    assert m._within_torque_limits(b.mount_home, pushing) == [0.0] * 7
    assert "needs" in m.overload


def test_the_arm_pressed_into_the_can_stops_and_moves_back_out_on_the_next_goal(engine, request):
    """A joint trajectory of +0.1 rad on every joint presses the palm into the can: its
    load is over KUKA's torques, the motion stops (a collision stop); the next one, back
    home, gives way to that load and runs; pressing in again stops again."""
    if engine == "mujoco":
        request.applymarker(pytest.mark.xfail(strict=True, reason=(
            "MuJoCo: the move back home stops too (iiwa_joint_3 needs 195 N m): the "
            "load rises as the welded palm starts back out")))
    from sake_sim.mounts import joint_trajectory as JT
    b, c = make(engine, "iiwa", "soup_can")
    c.run(0.2)
    home = b.mount_positions()

    def go(target):
        c.mount.follow(JT.JointTrajectory(b.time, b.mount_positions(), (0.0,) * 7,
                                          [JT.Point(1.0, tuple(target))]))
        for _ in range(150):
            c.step()
            if c.mount.overload:
                break
        return c.mount.overload

    # (the joint whose limit the load exceeds first depends on where the engine's
    # contacts put it: joint 2 on Bullet and DART, joint 4 on MuJoCo)
    assert re.match(r"iiwa_joint_\d needs \d+ N m to hold", go([q + 0.1 for q in home]))
    assert go(home) is None
    assert max(abs(a - h) for a, h in zip(b.mount_positions(), home)) < 1e-3
    assert go([q + 0.1 for q in home]) is not None
    b.close()
