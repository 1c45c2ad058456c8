"""Reliability of the simulation core (real engines): overlapping calibrations, divergence
recovery, reset_world, the lift's floor and stall."""

import pytest

from sake_sim.backends.base import PhysicsError
from sake_sim.gripper import params as P
from sake_sim.gripper.driver import Goal, Mode, Outcome
from sake_sim.scenes import named, objects
from sake_sim.orchestration.simulation import Simulation


@pytest.fixture(params=["bullet", "dart"])
def sim(request):
    s = Simulation({"main": [1]}, engine=request.param, scene=named.scene_for("soup_can"),
                   calibration_duration=0.5)
    yield s
    s.close()


def test_a_second_calibration_joins_the_running_one(sim):
    g = sim.grippers["main"]
    first = g.calibrate()
    sim.run(0.2)
    second = g.calibrate()
    for _ in range(int(3.0 / sim.period)):
        if first.is_set() and second.is_set():
            break
        sim.step()
    assert first.is_set() and second.is_set()  # both callers return


def test_a_calibration_a_goal_ended_returns_when_another_starts_before_the_next_period(sim):
    """A goal preempts the calibration; a second calibrate call comes before the next
    period has marked the first one ended: both callers return (the first used to wait
    on an Event nothing would set)."""
    g = sim.grippers["main"]
    first = g.calibrate()
    sim.run(0.2)
    g.start(Goal.from_percent(50.0, 100.0))
    second = g.calibrate()
    for _ in range(int(3.0 / sim.period)):
        if first.is_set() and second.is_set():
            break
        sim.step()
    assert first.is_set() and second.is_set()


def test_fingers_curled_on_the_cans_top_and_released_open_at_a_bounded_speed(sim):
    """The palm lowered onto the can, a 50 % close (the bases stop on its top, the tips
    curl to their stops), then a release: the springs open the fingers only as fast as
    they spin the servo's rotor up (a fuzzed sequence that flung DART's tips at its
    100 rad/s limit, a divergence, when nothing but the gears' friction resisted)."""
    g = sim.grippers["main"]
    g.controller.lift_to(-0.1)
    sim.run(3.0)
    g.start(Goal.from_percent(0.0, 50.0))
    sim.run(1.0)
    assert min(g.backend.joint_positions()[1::2]) > 1.8  # the tips curled
    g.start(Goal.from_percent(0.0, 0.0))
    fastest = 0.0
    for _ in range(100):
        sim.step()
        fastest = max(fastest, max(abs(v) for v in g.backend.joint_velocities()))
    assert not g.faults
    assert fastest < 15.0  # rad/s (50-100 without the rotor)
    assert max(g.backend.joint_positions()) < 0.05  # and open within the second


def test_a_divergence_aborts_the_goal_resets_the_world_and_keeps_stepping(sim, monkeypatch):
    g = sim.grippers["main"]
    ticket = g.start(Goal.from_percent(0.0, 100.0))
    sim.run(0.3)
    t_before = sim.time
    b = g.backend
    real_step = type(b).step

    def diverge(self, n=1):
        real_step(self, n)
        raise PhysicsError("%s diverged (test)" % self.name)

    monkeypatch.setattr(type(b), "step", diverge)
    sim.step()
    monkeypatch.setattr(type(b), "step", real_step)
    assert ticket.done.is_set()
    assert ticket.report.outcome == Outcome.ABORTED
    assert "diverged" in ticket.report.text and "reset" in ticket.report.text
    assert g.faults and "diverged" in g.faults[-1][1]
    assert sim.time >= t_before  # the clock runs on: ROS time never goes back
    assert max(b.joint_positions()) < 0.01  # the scene's initial state: open, can standing
    assert b.object_pose("soup_can")[0][2] == pytest.approx(0.5 * 0.101, abs=1e-3)
    t2 = g.start(Goal.from_percent(0.0, 100.0))  # and it keeps serving
    for _ in range(int(6.0 / sim.period)):
        if t2.done.is_set():
            break
        sim.step()
    assert t2.done.is_set() and t2.report.outcome == Outcome.SUCCEEDED


def test_reset_world_puts_the_scene_back_and_ends_the_goal_in_flight(sim):
    """Gazebo's reset_world: the can lifted in a grasp goes back to where the scene put
    it, the lift home, the fingers open (the servo released); the goal that was running
    ends ABORTED saying why, the clock runs on, and the next goal is served."""
    g = sim.grippers["main"]
    b = g.backend
    start = b.object_pose("soup_can")[0]
    g.start(Goal.from_percent(0.0, 100.0))
    sim.run(1.5)
    with g.lock:
        g.controller.lift_to(0.1)
    sim.run(1.5)
    assert b.object_pose("soup_can")[0][2] > start[2] + 0.08  # held up
    ticket = g.start(Goal.from_percent(0.0, 100.0))  # in flight when the world resets
    t_before = sim.time
    g.reset_world()
    assert ticket.done.is_set() and ticket.report.outcome == Outcome.ABORTED
    assert "reset_world" in ticket.report.text and g.reset_reason == ticket.report.text
    assert not g.faults  # a reset is not a divergence
    assert sim.time >= t_before
    assert g.driver.setpoint.mode == Mode.RELEASED
    assert b.object_pose("soup_can")[0] == pytest.approx(start, abs=1e-6)
    assert b.mount_positions() == pytest.approx(b.mount_home, abs=1e-9)
    assert max(b.joint_positions()) < 0.01
    t2 = g.start(Goal.from_percent(0.0, 100.0))
    for _ in range(int(6.0 / sim.period)):
        if t2.done.is_set():
            break
        sim.step()
    assert t2.done.is_set() and t2.report.outcome == Outcome.SUCCEEDED


def test_a_lift_into_the_floor_stops_at_the_floor(sim):
    g = sim.grippers["main"]
    scene = g.backend.scene
    floor = objects.PALM_DEPTH - scene.mount_height
    assert g.controller.lift_to(P.LIFT_LOWER) == pytest.approx(max(P.LIFT_LOWER, floor))
    assert g.controller.lift_to(-0.1) == -0.1  # inside: unchanged


def test_an_open_gripper_lowered_onto_the_object_stops_with_its_palm_on_it(sim):
    """The fingers open (released), the palm goes down onto the can's top: the lift stops
    there, the can stays on the floor and nothing diverges. (DART's lift is prescribed:
    it pressed the palm 2 mm into the can with ~1 MN, never the 3 mm of the penetration
    check, until the squeezed can flung a finger at 180 rad/s: a fuzzed divergence.)"""
    g = sim.grippers["main"]
    c, b = g.controller, g.backend
    g.start(Goal.from_percent(100.0, 0.0))  # released: the springs hold the fingers open
    sim.run(0.5)
    c.lift_to(-0.1)
    sim.run(2.0)
    assert not g.faults
    assert c.lift_stalled is not None and c.lift_stalled > -0.02  # on the can's top
    assert b.object_pose("soup_can")[0][2] > 0.5 * 0.101 - 0.002  # not pushed into the floor


def test_a_lift_down_onto_the_object_stops_on_it(sim):
    """Close in the air, go down onto the can: the lift stops on it instead of pushing
    the fingers through their stops (Bullet) or the can through the floor (DART)."""
    g = sim.grippers["main"]
    c, b = g.controller, g.backend
    c.lift_to(0.3)
    sim.run(3.5)
    g.start(Goal.from_percent(0.0, 100.0))
    sim.run(2.0)
    c.lift_to(-0.1)
    sim.run(3.0)
    assert c.lift_stalled is not None and c.lift_stalled > -0.1
    assert b.mount_positions()[0] == pytest.approx(c.lift_stalled, abs=0.003)
    can = b.object_pose("soup_can")[0]
    assert can[2] > 0.5 * 0.101 - 0.003  # not pushed into the floor
