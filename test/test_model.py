"""The URDF: derived from params, loads and steps in every engine."""
import math
import random
import xml.etree.ElementTree as ET

import pytest

from sake_sim import backends
from sake_sim.gripper import params as P
from sake_sim.gripper import tendon
from sake_sim.model import build_urdf, names
from sake_sim.scenes.objects import scene_for


def test_committed_urdfs_are_up_to_date():
    assert build_urdf.main(["--check"]) == 0, "run: python -m sake_sim.model.build_urdf"


def test_robot_description_is_the_simulated_model_with_an_inertia_free_root():
    """KDL (robot_state_publisher) warns about a root link with an inertia; the
    engines load the model whose root has one. Otherwise the two are the same."""
    sim = ET.parse(build_urdf.ON_LIFT_URDF).getroot()
    ros = ET.parse(build_urdf.DESCRIPTION_URDF).getroot()
    root = {l.get("name"): l for l in ros.findall("link")}[names.MOUNT_LINK]
    assert root.find("inertial") is None
    sim_root = {l.get("name"): l for l in sim.findall("link")}[names.MOUNT_LINK]
    assert sim_root.find("inertial") is not None
    sim_root.remove(sim_root.find("inertial"))

    def elements(tree):
        return [(e.tag, sorted(e.attrib.items())) for e in tree.iter()]
    assert elements(sim) == elements(ros)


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


def test_inertias_are_computed_from_the_boxes_not_placeholders():
    root = ET.parse(build_urdf.GRIPPER_URDF).getroot()
    link = [l for l in root.findall("link") if l.get("name") == names.link_of("1", "base")][0]
    ixx = float(link.find("inertial/inertia").get("ixx"))
    size, _ = build_urdf.box_of(P.BASE_LINK_EXTENT)
    assert ixx == pytest.approx(P.FINGER_LINK_MASS * (size[1] ** 2 + size[2] ** 2) / 12, rel=1e-4)
    assert ixx < 1e-4  # SAKE's placeholder is 0.01


@pytest.mark.parametrize("engine", backends.ENGINES)
def test_loads_and_steps_without_nan_or_limit_violation(engine):
    """Menagerie-style: 4 s of noisy driver commands over the soup can."""
    from sake_sim.gripper.controller import GripperController
    from sake_sim.gripper.driver import Goal

    b = backends.create(engine)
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
    period, and the spring torque held over a period (Bullet) stays well resolved."""
    import numpy as np
    b = backends.create("bullet")
    b.load(scene_for("empty"))
    p = b.client
    g = b._gripper
    movable = [j for j in range(p.getNumJoints(g)) if p.getJointInfo(g, j)[2] != p.JOINT_FIXED]
    idx = [movable.index(j) for j in b._joints[:2]]  # base 1, tip 1
    worst = 0.0
    for q in (0.0, 0.5, 1.0, 1.9):
        M = np.array(p.calculateMassMatrix(g, [0.0] + [q] * 4))[np.ix_(idx, idx)]
        worst = max(worst, max(np.linalg.eigvals(np.linalg.inv(M)).real))
    assert 1.0 / worst == pytest.approx(P.FINGER_MIN_INERTIA, rel=0.05)
    T, k = P.CONTROL_PERIOD, P.SERVO_TURN_PER_CLOSURE
    # The motor's back-EMF seen at a joint moving alone: least at the tip (smaller pulley).
    b_joint = P.SERVO_MOTOR_DAMPING * (k * tendon.TIP_WEIGHT) ** 2
    assert P.PHYSICS_TIMESTEP * b_joint * worst > 10.0  # motor time constant << one step
    b_closure = P.SERVO_MOTOR_DAMPING * k
    assert T * P.SERVO_KP / b_closure < 1.0  # discrete position loop, bound 2
    assert P.SERVO_KD < b_closure
    stiffest = max(P.BASE_SPRING_RATE, P.TIP_SPRING_RATE)
    assert math.sqrt(stiffest * worst) * T < 0.5  # spring torque held for a period
    b.close()
