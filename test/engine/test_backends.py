"""One contract suite, run on every engine: what the core may rely on."""
import math
import os

import pytest

from sake_sim import backends
from sake_sim.backends.base import PhysicsError
from sake_sim.compare.fidelity import finger_forces
from sake_sim.orchestration.trial import run_trial, tip_gap
from sake_sim.gripper import params as P
from sake_sim.orchestration.controller import GripperController
from sake_sim.gripper.driver import Goal
from sake_sim.model import names
from sake_sim.model.mounts import LIFT_JOINT
from sake_sim.scenes.objects import YCB
from sake_sim.scenes.named import scene_for

ENGINES = backends.ENGINES


def make(engine, obj="empty"):
    b = backends.create(engine)
    b.load(scene_for(obj))
    return b, GripperController(b)


def command(c, position, effort, seconds):
    c.reports.clear()
    c.command(Goal.from_percent(position, effort))
    c.run(seconds)
    return c.reports[-1] if c.reports else None


@pytest.fixture(params=ENGINES)
def engine(request):
    return request.param


@pytest.fixture(scope="module")
def grasps():
    """The paper's sequence on the soup can, recorded once per engine."""
    return {e: run_trial("soup_can", e, seed=0, record=True) for e in ENGINES}


def test_position_goal_reaches_its_target_within_limits(engine):
    b, c = make(engine)
    r = command(c, 60.0, 100.0, 2.0)
    assert r is not None and r.reached_goal and not r.stalled
    assert c.tendon == pytest.approx(c.driver.stroke.closure(0.6), abs=P.REACHED_TOLERANCE)
    for q in b.joint_positions():
        assert P.JOINT_LOWER - 0.01 <= q <= P.JOINT_UPPER + 0.01


def test_the_mesh_model_reaches_a_50_percent_goal_in_free_air(engine):
    """The box fingers' straight tips met early, and goals below ~55 % stalled in
    free air on Bullet; SAKE's curved fingers reach 50 % within the driver's
    tolerance on both engines, and come to rest there (the motor's speed
    under the springs: no limit cycle)."""
    b = backends.create(engine, model="mesh")
    b.load(scene_for("empty"))
    c = GripperController(b)
    r = command(c, 50.0, 100.0, 3.0)
    assert r is not None and r.reached_goal
    assert c.tendon == pytest.approx(c.driver.stroke.closure(0.5), abs=P.REACHED_TOLERANCE)
    fastest, seen = 0.0, []
    for _ in range(100):  # 1 s held
        c.step()
        fastest = max(fastest, max(abs(v) for v in b.joint_velocities()))
        seen.append(b.joint_positions()[0])
    # No saw tooth (Bullet's base crept at the gears' stuck speed until they let go, at
    # up to 0.26 rad/s); left: on DART the base motor gives way at its limit every other
    # period, a dither of +-0.04 rad/s and 0.2 mrad (README).
    assert fastest < 0.05
    assert max(seen) - min(seen) < 0.001
    b.close()


def test_the_mesh_fingers_close_on_the_wide_coffee_can_from_above(engine):
    """The palm 5 mm above the 102 mm can: a base sensor fires on the can's top at
    ~0.1 rad and its tip curls past the rim to its closed stop without touching the
    can. Algorithm 1's second addition then closes the base on (the press), and both
    fingers grip the can (without it the comparison held 4/20 on Bullet). Fails
    on both engines without it."""
    b = backends.create(engine, model="mesh")
    b.load(scene_for("coffee_can", position_noise=0.01))
    b.reset(1)
    c = GripperController(b)
    command(c, 0.0, 100.0, 1.5)
    forces = finger_forces(b)
    assert min(forces) > 5.0, forces  # both fingers press the can
    b.close()


def test_dart_meshes_grip_a_box_object_with_few_shallow_contacts():
    """On DART's mesh model (ODE's detector) a box object collides as its 12 triangles:
    ODE's box-trimesh collider gave 76-80 contacts between the two fingertips' pieces
    and the cracker box, ~2.4 ms a step and up to 11.7 mm deep; trimesh-trimesh gives
    a few. The proximity rays still see the box (the foam brick of
    test_a_sensor_fires_in_range_before_contact_and_not_beyond)."""
    b = backends.create("dart", model="mesh")
    b.load(scene_for("cracker_box"))
    c = GripperController(b)
    command(c, 0.0, 100.0, 1.5)
    contacts = b.contacts()
    assert min(finger_forces(b)) > 5.0  # both fingers press the box
    assert len(contacts) <= 16, len(contacts)
    assert max(ct.penetration for ct in contacts) < 0.002
    b.close()


@pytest.mark.parametrize("model", ["boxes", "mesh"])
def test_a_hard_close_in_free_air_opens_again(engine, model):
    """Half open, a hard close, a full open: the fingers close and open again. On
    DART's meshes ODE's trimesh contact had sunk the tips 28 mm into each other and
    locked them there (the open left them at 63 %), or the solve diverged; the
    fingers' pieces no longer collide with each other there, their boxes do
    (backends/dart.py)."""
    b = backends.create(engine, model=model)
    b.load(scene_for("empty"))
    c = GripperController(b)
    for position in (50.0, 0.0):
        command(c, position, 100.0, 3.0)
    assert c.tendon > c.driver.stroke.closure(0.7)  # it closed
    r = command(c, 100.0, 100.0, 3.0)
    assert r is not None and r.reached_goal
    assert max(b.joint_positions()) < 0.05  # open again
    b.close()


def test_springs_open_a_released_gripper(engine):
    """Torque off, the springs open the fingers against the gears' back-drive friction
    and the fingers' weight, slowed by the joints' damping, all the way."""
    b, c = make(engine)
    command(c, 0.0, 100.0, 2.0)
    assert min(b.joint_positions()) > 0.5  # closed
    command(c, 0.0, 0.0, 1.0)  # release: torque off
    assert c.torques == (0.0,) * 4
    assert max(b.joint_positions()) < 1.7  # opening
    c.run(8.0)
    assert max(b.joint_positions()) < 0.05  # open


@pytest.mark.parametrize("model", ["boxes", "mesh"])
def test_hard_close_without_object_closes_until_the_tips_meet(engine, model):
    """The close runs until the fingers stop on each other, tips curled together.
    With four force-limited motors the final pose is not unique: DART ends
    symmetric (tip ends ~5 mm apart), Bullet with one finger pushed back by the
    other (~5 cm apart); both from 28 cm open. The fingers stop *on each other*:
    a base is pushed back (on DART's meshes, before the finger boxes, they closed
    through each other, every joint at ~1.92-1.94 rad)."""
    b = backends.create(engine, model=model)
    b.load(scene_for("empty"))
    c = GripperController(b)
    gap_open = tip_gap(b)
    r = command(c, 0.0, 100.0, 2.5)
    assert r is not None and r.stalled  # stopped on the fingers, not on a timeout
    assert c.tendon > 0.7 * P.CLOSURE_MAX
    assert min(b.joint_positions()[1::2]) > 1.5  # both tips curled
    assert min(b.joint_positions()[0::2]) < 1.5  # a base pushed back by the other finger
    assert tip_gap(b) < 0.06 < 0.25 < gap_open  # the fingertips come together


def test_sensors_stay_quiet_in_free_space_and_on_the_gripper_itself(engine):
    b, c = make(engine)
    c.command(Goal.from_percent(0.0, 100.0))
    for _ in range(int(round(2.5 / c.period))):  # the whole close, fingers touching at the end
        c.step()
        assert all(math.isinf(d) for d in b.proximity_distances())


def _face_point(b, sensor, depth):
    """World point ``depth`` out of a sensor's face, on its ray."""
    from sake_sim.orchestration.metrics import rotate
    (x, y, z), q = b.link_pose(sensor)
    d = rotate(q, (depth, 0.0, 0.0))
    return (x + d[0], y + d[1], z + d[2])


@pytest.mark.parametrize("model", ["boxes", "mesh"])
def test_a_sensor_fires_in_range_before_contact_and_not_beyond(engine, model):
    """On either model the sensor frame sits on the link's face (the mesh model's
    on SAKE's real inner face), so the reading is the distance from that face."""
    b = backends.create(engine, model=model)
    b.load(scene_for("foam_brick"))
    sensor = names.SENSORS[0]  # base link of finger 1; the open finger's face looks down
    half = 0.5 * YCB["foam_brick"].size[2]  # the brick's half height, m
    for gap, fires in ((0.003, True), (0.02, False)):
        px, py, pz = _face_point(b, sensor, gap)
        b.set_object_pose("foam_brick", (px, py, pz - half))
        b.set_joint_torques((0.0,) * 4)
        b.step()
        d = b.proximity_distances()
        if fires:
            assert d[0] == pytest.approx(gap, abs=0.0015)
            # fired before its face touched (the brick may graze the palm beside it)
            assert not [ct for ct in b.contacts() if ct.link == names.link_of("1", "base")]
        else:
            assert math.isinf(d[0])
        # A selection samples only the sensors asked for; the rest read NaN (not measured).
        only = b.proximity_distances((0,))
        assert only[0] == d[0] and all(math.isnan(x) for x in only[1:])
        assert all(math.isnan(x) for x in b.proximity_distances(()))


@pytest.mark.parametrize("model", ["boxes", "mesh"])
def test_a_sensor_sees_a_mesh_object(engine, model):
    """A URDF object made of a mesh (test/assets/cube_20mm: its top 15 mm above its
    origin) 3 mm under a face reads 3 mm, 2 cm under it nothing. On DART the rays go
    through Bullet's ray cast, which misses a MeshShape (a ray through a 10 cm box
    mesh "hit" 14 cm below it), so they meet the URDF's triangles there: before,
    DART's sensors never saw such an object."""
    cube = os.path.join(os.path.dirname(os.path.dirname(__file__)), "assets", "cube_20mm.urdf")
    b = backends.create(engine, model=model)
    b.load(scene_for(cube))
    name = b.scene.objects[0].name
    sensor = names.SENSORS[0]
    for gap, fires in ((0.003, True), (0.02, False)):
        px, py, pz = _face_point(b, sensor, gap)
        b.set_object_pose(name, (px, py, pz - 0.015))
        b.set_joint_torques((0.0,) * 4)
        b.step()
        d = b.proximity_distances()[0]
        if fires:
            assert d == pytest.approx(gap, abs=0.0015)
        else:
            assert math.isinf(d)
    b.close()


def test_contacts_are_reported_on_the_finger_links(grasps, engine):
    b, c = make(engine, "soup_can")
    command(c, 0.0, 100.0, 2.0)
    contacts = b.contacts()
    assert contacts
    assert {ct.object for ct in contacts} == {"soup_can"}
    links = {ct.link for ct in contacts}
    assert links <= set(names.GRIPPER_LINKS)
    for finger in names.FINGERS:
        assert {names.link_of(finger, "base"), names.link_of(finger, "tip")} & links
    for ct in contacts:
        assert len(ct.point) == 3 and abs(sum(n * n for n in ct.normal) - 1) < 1e-3
        if engine == "bullet":
            assert ct.normal_force is not None and ct.normal_force >= 0.0


def test_sampling_every_sensor_changes_nothing_algorithm1_sees(grasps, engine):
    """A recorded trial samples all four sensors (sense_all), an unrecorded one only
    those Algorithm 1 reads: the grasp must be the same, to the last bit."""
    recorded, _ = grasps[engine]
    lean, _ = run_trial("soup_can", engine, seed=0)
    wall = {"real_time_factor", "steps_per_s"}
    assert {k: v for k, v in lean.items() if k not in wall} == \
        {k: v for k, v in recorded.items() if k not in wall}


def test_same_seed_same_trajectory(engine):
    runs = []
    for _ in range(2):
        b = backends.create(engine)
        b.load(scene_for("tennis_ball", position_noise=0.01))
        b.reset(seed=7)
        c = GripperController(b)
        c.command(Goal.from_percent(0.0, 100.0))
        traj = []
        for i in range(150):  # 1.5 s
            c.step()
            if i % 10 == 0:
                traj.append(b.joint_positions() + b.object_pose("tennis_ball")[0])
        runs.append(traj)
        b.close()
    assert runs[0] == runs[1]


def test_different_seeds_place_the_object_differently(engine):
    b = backends.create(engine)
    b.load(scene_for("soup_can", position_noise=0.01))
    b.reset(seed=1)
    p1 = b.object_pose("soup_can")[0]
    b.reset(seed=2)
    p2 = b.object_pose("soup_can")[0]
    assert p1 != p2 and abs(p1[0]) <= 0.01 and abs(p2[1]) <= 0.01


def test_no_nan_after_a_long_grasp(engine):
    b, c = make(engine, "soup_can")
    command(c, 0.0, 100.0, 2.0)
    c.lift_to(0.1)
    c.run(20.0)  # 20 s holding
    assert all(math.isfinite(q) for q in b.joint_positions())
    assert b.object_pose("soup_can")[0][2] > 0.12


def test_the_papers_sequence_on_the_soup_can(grasps, engine):
    m, rec = grasps[engine]
    # the bases close first, stop on their sensors (or a resistance), then the tips close
    rows = [r for r in rec.rows if r["stage"] == "close"]
    first_tip = next(i for i, r in enumerate(rows) if "close_tip" in r["phase"])
    assert any(r["phase"] == ("close_base", "close_base") for r in rows[:first_tip])
    at_handover = rows[first_tip - 1]["q"]  # the last sample before the tips took over
    assert at_handover[1] < 0.1 and at_handover[3] < 0.1  # tips still open when bases stop
    assert at_handover[0] > 0.3 and at_handover[2] > 0.3  # the bases did close
    final = rows[-1]["q"]
    assert final[1] > 0.8 and final[3] > 0.8  # then the tips wrapped the can
    # not pushed away while approaching, lifted, held with little slip, released
    assert m["pushed_mm"] < 3.0
    assert m["held"] and m["lifted_mm"] > 80.0
    assert m["slip_mm"] < 10.0
    assert m["released"]


def test_divergence_raises_a_typed_error(engine):
    b = backends.create(engine)
    b.load(scene_for("empty"))
    with pytest.raises(PhysicsError):
        b.check_finite((0.0, math.nan, 0.0, 0.0), (0.0,) * 4)
    with pytest.raises(PhysicsError):
        b.check_finite((0.0,) * 4, (0.0, P.DIVERGENCE_VELOCITY * 2, 0.0, 0.0))
    with pytest.raises(PhysicsError):
        b.check_finite((0.0,) * 4, (0.0, 0.0, math.nan, 0.0))  # max() would miss it
    b.check_finite((0.0,) * 4, (0.0, -0.5 * P.DIVERGENCE_VELOCITY, 0.0, 0.0))  # fine
    folded = P.JOINT_UPPER + P.JOINT_STOP_VIOLATION + 0.01  # a tip folded past its stop
    with pytest.raises(PhysicsError):
        b.check_finite((0.0, 0.0, 0.0, folded), (0.0,) * 4)
    with pytest.raises(PhysicsError):
        b.check_finite((P.JOINT_LOWER - P.JOINT_STOP_VIOLATION - 0.01, 0.0, 0.0, 0.0), (0.0,) * 4)
    b.check_finite((P.JOINT_UPPER + 0.1, 0.0, P.JOINT_LOWER - 0.1, 0.0), (0.0,) * 4)  # slop


def test_a_stop_holds_a_joint_pushed_into_it_while_its_motor_drives_it_off(engine):
    """A tip on its closed stop whose motor drives it open, weakly, while a stronger torque
    pushes it closed: the stop holds it. (DART skips a joint's servo on its limit, so the
    backend lifts the stop while the motor drives the joint off it; a fuzzed DART run
    then let pushes carry tips 0.5 rad through their stops, 20 times in 600 goals.)"""
    b, _ = make(engine)
    b.set_joint_motors((0.0, 3.0, 0.0, 3.0), (0.01, 2.0, 0.01, 2.0))
    for _ in range(100):
        b.step(10)
    q = b.joint_positions()
    assert q[1] == pytest.approx(P.JOINT_UPPER, abs=0.02) and q[3] == pytest.approx(
        P.JOINT_UPPER, abs=0.02)
    b.set_joint_motors((0.0, -1.0, 0.0, -1.0), (0.01, 0.05, 0.01, 0.05))
    b.set_joint_torques((0.0, 0.5, 0.0, 0.5))
    deepest = 0.0
    for _ in range(100):
        b.step(10)
        q = b.joint_positions()
        deepest = max(deepest, q[1] - P.JOINT_UPPER, q[3] - P.JOINT_UPPER)
    assert deepest < 0.05


@pytest.mark.parametrize("speed", (1.0, 3.0))
def test_fingertips_pressed_together_past_the_vertical_stay_level(engine, speed, request):
    """Both bases close at ``speed`` until the straight fingertips meet (about 1.74 rad,
    past the vertical), then press each other at equal torque: the friction between the
    fingertips holds them level, as on DART (from mu 0.3 up; with mu 0 one finger pushes
    the other open to its stop). On Bullet the fingers touching each other are solved by
    sequential impulses (bullet.py, _SELF_CONTACT_GAP; its MLCP let them slide apart
    whatever their friction), whose friction still creeps here after a 3 rad/s approach
    (0.06 rad/s, 0.24 rad in 3 s: more iterations and a smaller residual only slow it),
    a known limit this test records. On MuJoCo the fingertips chatter on each other after
    a 3 rad/s approach (contacts made and lost) and one finger pushes the other open to
    its stop (0.38 rad apart), whatever the contacts' stiffness, impratio (1-100),
    noslip iterations or torsional friction; at 1 rad/s they stay level (0.0006 rad)."""
    if engine in ("bullet", "mujoco") and speed > 2.0:
        request.applymarker(pytest.mark.xfail(strict=True, reason={
            "bullet": "Bullet: sequential impulses' friction creeps (README)",
            "mujoco": "MuJoCo: fingertips chatter on each other after a fast approach"}[engine]))
    b, _ = make(engine)
    for _ in range(300):
        b.set_joint_motors((speed, 0.0, speed, 0.0), (2.0, 0.5, 2.0, 0.5))
        b.step(10)
    q = b.joint_positions()
    b.close()
    assert min(q[0], q[2]) > 1.6  # they met past the vertical (pi / 2)
    assert abs(q[0] - q[2]) < 0.02


def test_commands_hold_over_a_multi_step_call(engine):
    """step(n) is n physics steps on held commands: the same motion as n step(1) calls."""
    finals = []
    for n in (1, 10):
        b, _ = make(engine)
        b.set_joint_motors((1.0, 0.5, 1.0, 0.5), (0.2,) * 4)
        b.set_joint_torques((0.01, 0.0, 0.01, 0.0))
        for _ in range(300 // n):
            b.step(n)
        finals.append(b.joint_positions())
        b.close()
    assert finals[0][0] > 0.2  # it moved
    for a, c in zip(*finals):
        assert a == pytest.approx(c, abs=0.01)


@pytest.mark.parametrize("n", (1, 10))
def test_a_motor_yields_only_above_its_torque_limit(engine, n):
    """A motor holding still gives at most its limit, however many steps a call makes."""
    b, _ = make(engine)
    b.set_joint_motors((0.0,) * 4, (0.2,) * 4)
    b.set_joint_torques((0.3, 0.0, 0.15, 0.0))  # base 1 pushed past the limit, base 2 not
    for _ in range(100 // n):
        b.step(n)
    q = b.joint_positions()
    assert q[0] > 0.1  # 0.3 N m - spring preload 0.04 > 0.2: it closes
    assert q[2] < 0.005  # 0.15 N m < 0.2 N m: held
    b.close()


def test_bullet_damps_a_turning_finger_with_the_joints_damping():
    """The fingers' damping (params.JOINT_DAMPING at the palm-L1 joint) reaches the
    joint: pushed by a constant torque with no motor and no gravity, a base turns at
    the net torque over that damping (within the quadratic share pybullet adds,
    ~10 % here); without damping it would run away."""
    b = backends.create("bullet")
    b.load(scene_for("empty"))
    b.client.setGravity(0, 0, 0)
    b.set_joint_motors((0.0,) * 4, (0.0,) * 4)
    push = 0.06  # N m, closing, against the spring and its preload
    b.set_joint_torques((push, 0.0, push, 0.0))
    for _ in range(30):
        b.step(10)
    q, v = b.joint_positions()[0], b.joint_velocities()[0]
    net = push - (P.SPRING_PRELOAD + P.BASE_SPRING_RATE * q)
    assert 0.2 < q < 1.5  # still turning, off both stops
    assert v == pytest.approx(net / P.JOINT_DAMPING, rel=0.15)
    b.close()


def test_moving_the_palm_does_not_swing_the_open_fingers(engine):
    """The damping acts on the fingers' motion relative to the palm, as a joint's does:
    Bullet's damps each link's world velocity, and the share of the palm's motion is
    given back (bullet.py, _palm_drag). Without that, the lift's 0.2 m/s swung the open
    fingers 0.35 rad against their springs' preload."""
    b, c = make(engine)
    c.run(0.3)
    worst = 0.0
    for height in (0.2, 0.0, 0.2, 0.0):
        c.lift_to(height)
        for _ in range(250):  # 2.5 s: 20 cm at the lift's speed, minimum jerk
            c.step()
            worst = max(worst, max(abs(q) for q in b.joint_positions()))
    assert b.mount_positions()[0] == pytest.approx(0.0, abs=0.002)  # it moved and came back
    assert worst < 0.01
    b.close()


def test_the_lifts_velocity_motor_moves_the_palm_up(engine):
    b = backends.create(engine)
    b.load(scene_for("empty"))
    assert b.mount_joints == (LIFT_JOINT,)
    z0 = b.link_pose(names.PALM_LINK)[0][2]
    b.set_mount_velocities((0.05,), (P.LIFT_FORCE,))
    for _ in range(100):
        b.step(10)  # 1 s at 5 cm/s
    assert b.mount_positions()[0] == pytest.approx(0.05, abs=0.002)
    assert b.mount_velocities()[0] == pytest.approx(0.05, abs=0.002)
    assert b.link_pose(names.PALM_LINK)[0][2] - z0 == pytest.approx(0.05, abs=0.002)
    b.set_mount_velocities((0.0,), (P.LIFT_FORCE,))
    b.step(100)
    assert b.mount_positions()[0] == pytest.approx(0.05, abs=0.002)  # held there


def test_an_object_at_rest_sleeps_and_wakes_when_the_fingers_touch_it(engine):
    """Left at rest 3 s (Bullet deactivates after 2 s still; MuJoCo says so: asleep),
    the soup can is still grasped and lifted: a touch wakes it. DART has no sleep."""
    b, c = make(engine, "soup_can")
    c.run(3.0)
    if engine == "mujoco":  # (pybullet has no call that tells)
        assert b.asleep("soup_can")
    command(c, 0.0, 100.0, 2.0)
    c.lift_to(0.1)
    c.run(2.0)
    assert not b.asleep("soup_can")
    assert b.object_pose("soup_can")[0][2] > 0.12  # lifted with the palm
    b.close()


def test_resting_objects_do_not_change_the_grasp(engine, tmp_path):
    """The same trial with 16 objects resting 30-90 cm away: the same outcome."""
    import sys
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "bench"))
    from bench_scene_size import scene_file
    alone = run_trial(scene_file(0, str(tmp_path)), engine, seed=0)[0]
    crowd = run_trial(scene_file(16, str(tmp_path)), engine, seed=0)[0]
    assert alone["held"] and crowd["held"]
    assert abs(crowd["slip_mm"] - alone["slip_mm"]) < 1.0
