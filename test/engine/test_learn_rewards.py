"""Ferrari-Canny's epsilon on constructed grasps and the reward functions on constructed
episodes (pure logic), plus the contact-normal convention the metric relies on, read
from a real grasp on both engines."""
import math

import numpy as np
import pytest

from sake_sim import backends
from sake_sim.orchestration.controller import GripperController
from sake_sim.gripper.driver import Goal
from sake_sim.learn import grasp_quality as G
from sake_sim.learn import rewards as R
from sake_sim.scenes.objects import YCB
from sake_sim.scenes.named import scene_for

HALF_WIDTH = 0.03  # m, half the width of a constructed box pinched along y
SIZE = 0.05  # m, its torque scale


def pad(side, half=0.01, x=0.0, z=0.0):
    """A finger pad's four contact points on the box's +y (side 1) or -y (side -1)
    face, each pushing into the box (-side along y)."""
    points = [(x + dx, side * HALF_WIDTH, z + dz) for dx in (-half, half) for dz in (-half, half)]
    return points, [(0.0, -side, 0.0)] * len(points)


def pinch(**kw):
    p1, n1 = pad(1, **kw)
    p2, n2 = pad(-1, **kw)
    return p1 + p2, n1 + n2


# --- epsilon -------------------------------------------------------------------------
def test_epsilon_of_the_unit_cross_polytope_is_its_inradius():
    # hull of +-e_i in 6D: facets x . (+-1, ..., +-1) = 1, at distance 1 / sqrt(6)
    w = np.vstack([np.eye(6), -np.eye(6)])
    assert G.epsilon(w) == pytest.approx(1.0 / math.sqrt(6.0))


def test_epsilon_is_zero_when_the_origin_is_outside_or_on_the_hull():
    w = np.vstack([np.eye(6), -np.eye(6)]) + np.array([2.0, 0, 0, 0, 0, 0])
    assert G.epsilon(w) == 0.0
    assert G.epsilon(np.vstack([np.eye(6), np.zeros(6)])) == 0.0  # origin on a vertex


def test_a_flat_wrench_set_scores_zero():
    w = np.vstack([np.eye(6), -np.eye(6)])
    w[:, 5] = 0.0  # no torque about z anywhere: a 5-dimensional set
    assert G.epsilon(w) == 0.0


def test_an_antipodal_pad_pinch_scores_above_a_one_sided_contact_which_scores_zero():
    points, normals = pinch()
    both = G.grasp_epsilon(points, normals, (0, 0, 0), SIZE)
    one_side = G.grasp_epsilon(points[:4], normals[:4], (0, 0, 0), SIZE)
    assert both > 0.05
    assert one_side == 0.0


def test_two_antipodal_point_contacts_cannot_resist_a_turn_about_their_line():
    # point contacts with friction carry no torsion: the object spins about the y axis
    points = [(0.0, HALF_WIDTH, 0.0), (0.0, -HALF_WIDTH, 0.0)]
    assert G.grasp_epsilon(points, [(0, -1, 0), (0, 1, 0)], (0, 0, 0), SIZE) == 0.0


def test_without_friction_a_pinch_cannot_resist_sideways_forces():
    points, normals = pinch()
    assert G.grasp_epsilon(points, normals, (0, 0, 0), SIZE, friction=0.0) == 0.0


def test_more_friction_and_wider_pads_give_a_better_grasp():
    points, normals = pinch()
    eps = [G.grasp_epsilon(points, normals, (0, 0, 0), SIZE, friction=mu)
           for mu in (0.2, 0.5, 0.8)]
    assert eps[0] < eps[1] < eps[2]
    wide = G.grasp_epsilon(*pinch(half=0.02), centre=(0, 0, 0), torque_scale=SIZE)
    assert wide > eps[2]


def test_a_grasp_far_from_the_centre_of_mass_is_worse():
    centred = G.grasp_epsilon(*pinch(), centre=(0, 0, 0), torque_scale=SIZE)
    off = G.grasp_epsilon(*pinch(z=0.04), centre=(0, 0, 0), torque_scale=SIZE)
    assert 0.0 < off < centred


def test_epsilon_does_not_depend_on_where_the_grasp_is_in_the_world():
    points, normals = pinch()
    shift = np.array([0.4, -0.2, 0.7])
    moved = [tuple(np.array(p) + shift) for p in points]
    assert G.grasp_epsilon(moved, normals, shift, SIZE) == pytest.approx(
        G.grasp_epsilon(points, normals, (0, 0, 0), SIZE))


def test_no_contacts_and_mismatched_inputs():
    assert G.grasp_epsilon([], [], (0, 0, 0), SIZE) == 0.0
    with pytest.raises(ValueError, match="one normal per contact"):
        G.contact_wrenches([(0, 0, 0)], [], (0, 0, 0))
    with pytest.raises(ValueError, match="torque scale"):
        G.contact_wrenches([(0, 0, 0)], [(0, 1, 0)], (0, 0, 0), torque_scale=0.0)


def test_object_size_is_the_half_diagonal():
    assert G.object_size(((-0.03, 0.03), (-0.04, 0.04), (0.0, 0.0))) == pytest.approx(0.05)


@pytest.mark.parametrize("engine", backends.ENGINES)
def test_backend_contact_normals_point_from_the_object_to_the_gripper(engine):
    """backend_epsilon pushes along -normal: on a held can every contact's -normal
    points towards the can's axis, and the grasp scores above zero."""
    b = backends.create(engine)
    try:
        b.load(scene_for("soup_can"))
        b.reset(0)
        c = GripperController(b)
        c.command(Goal.from_percent(0.0, 100.0))
        c.run(1.5)
        centre = np.array(b.object_pose("soup_can")[0])
        contacts = [ct for ct in b.contacts() if ct.object == "soup_can"]
        assert len(contacts) >= 2
        for ct in contacts:
            to_axis = centre - np.array(ct.point)
            to_axis[2] = 0.0
            # a base link on the can's rim pushes halfway between the side and the top
            # (0.68-0.71 of it towards the axis on the engines); a reversed normal: < 0
            assert np.dot(-np.array(ct.normal), to_axis / np.linalg.norm(to_axis)) > 0.6
        assert G.backend_epsilon(b, "soup_can", G.object_size(YCB["soup_can"].extent)) > 0.05
    finally:
        b.close()


# --- rewards -------------------------------------------------------------------------
def _episode(reward, progress):
    """The return of a sequence of GraspProgress snapshots, the last one terminal."""
    total = 0.0
    for i in range(1, len(progress)):
        total += reward(progress[i - 1], progress[i], i == len(progress) - 1)
    return total


HELD = [R.GraspProgress(), R.GraspProgress(0.0, 0.0, 0.001, quality=0.2),
        R.GraspProgress(0.05, 0.001, 0.001), R.GraspProgress(0.1, 0.002, 0.001, held=True)]
DROPPED = [R.GraspProgress(), R.GraspProgress(0.0, 0.0, 0.001, quality=0.0),
           R.GraspProgress(0.02, 0.03, 0.001), R.GraspProgress(0.0, 0.08, 0.001, held=False)]


def test_sparse_pays_only_a_held_end():
    assert _episode(R.sparse, HELD) == 1.0
    assert _episode(R.sparse, DROPPED) == 0.0
    assert R.sparse(HELD[0], HELD[-1], False) == 0.0  # held but not the end: nothing yet


def test_shaped_return_is_its_potential_difference_plus_success():
    expect = R.shaping_potential(HELD[-1]) - R.shaping_potential(HELD[0]) + 1.0
    assert _episode(R.shaped, HELD) == pytest.approx(expect)
    assert R.shaping_potential(HELD[-1]) == pytest.approx(1.0 - 0.1 * 0.2 - 0.1 * 0.1)


def test_shaped_rewards_rise_and_charges_slip_and_push():
    base = R.GraspProgress(0.05, 0.0, 0.0)
    assert R.shaped(R.GraspProgress(), base, False) == pytest.approx(0.5)
    assert R.shaped(base, R.GraspProgress(0.05, 0.01, 0.0), False) == pytest.approx(-0.1)
    assert R.shaped(base, R.GraspProgress(0.05, 0.0, 0.02), False) == pytest.approx(-0.2)
    # a lift beyond the 10 cm pays no more
    assert R.shaped(R.GraspProgress(0.1), R.GraspProgress(0.3), False) == 0.0
    assert _episode(R.shaped, HELD) > _episode(R.shaped, DROPPED)


def test_grasp_quality_pays_the_epsilon_at_the_lift_once():
    assert _episode(R.grasp_quality, HELD) == pytest.approx(0.2)
    assert _episode(R.grasp_quality, DROPPED) == 0.0


def test_unknown_reward_is_a_clear_error():
    with pytest.raises(ValueError, match="choose one of: sparse, shaped, grasp_quality"):
        R.reward_function("dense")
