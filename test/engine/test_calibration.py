"""Percent as the real driver means it, on every engine and both interfaces.

The driver's calibration closes in torque mode (goal torque 100 of 1023 under a
limit of 500, 4 s) and records where it stopped as zero; percent is measured from
there to the open stops (DRV). These run the Simulation the node runs, with the
driver's own rules of each interface.
"""
import contextlib

import pytest

from sake_sim import backends
from sake_sim.gripper import command as C
from sake_sim.gripper import params as P
from sake_sim.gripper.driver import Goal, Outcome
from sake_sim.scenes.named import scene_for
from sake_sim.orchestration.simulation import Simulation

ENGINES = backends.ENGINES
INTERFACES = ("driver", "noetic")
#: Every joint within this of its open stop after a 100 % goal, rad (the issue's figure).
OPEN_TOLERANCE = 0.05
#: Interface B succeeds within 0.1 rad of its goal while the servo goes on to it: what
#: the fingers reach is read this much later, s.
SETTLE = 1.0


def simulation(engine, interface="driver", model="boxes"):
    """The node's Simulation in free air, closed when the ``with`` block ends."""
    return contextlib.closing(Simulation({"main": [1]}, engine=engine, interface=interface, model=model,
                      scene=scene_for("empty")))


def run_goal(sim, goal, seconds=6.0):
    g = sim.grippers["main"]
    ticket = g.start(goal)
    for _ in range(int(seconds / sim.period)):
        sim.step()
        if ticket.done.is_set():
            return ticket.report
    raise AssertionError("the goal did not end within %.1f s" % seconds)


def calibrate(sim):
    g = sim.grippers["main"]
    done = g.calibrate()
    for _ in range(int(10.0 / sim.period)):
        sim.step()
        if done.is_set():
            return g.stroke.zero
    raise AssertionError("the calibration did not end")


@pytest.mark.parametrize("interface", INTERFACES)
@pytest.mark.parametrize("engine", ENGINES)
def test_calibration_records_where_its_close_stopped_as_zero_then_opens(engine, interface):
    with simulation(engine, interface) as sim:
        g = sim.grippers["main"]
        g.driver.stroke = C.Stroke(1.0)  # a wrong zero, so the test sees it replaced
        zero = calibrate(sim)
        assert zero == pytest.approx(P.CALIBRATED_ZERO[(engine, "boxes")],
                                     abs=P.CALIBRATED_ZERO_TOLERANCE)
        sim.run(SETTLE)  # interface B's open succeeds within 0.1 rad, still moving
        assert max(g.backend.joint_positions()) < OPEN_TOLERANCE  # opened after it


@pytest.mark.parametrize("model", ["mesh", "raw-mesh"])
@pytest.mark.parametrize("engine", ENGINES)
def test_the_mesh_models_calibrate_to_their_table_zero(engine, model):
    with simulation(engine, model=model) as sim:
        assert calibrate(sim) == pytest.approx(P.CALIBRATED_ZERO[(engine, model)],
                                               abs=P.CALIBRATED_ZERO_TOLERANCE)


@pytest.mark.parametrize("engine", ENGINES)
def test_an_uncalibrated_servo_starts_with_its_models_zero(engine):
    with simulation(engine, model="mesh") as sim:
        assert sim.grippers["main"].stroke.zero == P.CALIBRATED_ZERO[(engine, "mesh")]


@pytest.mark.parametrize("engine", ENGINES)
def test_after_calibration_a_free_torque_close_reads_0_to_3_percent_and_100_opens(engine):
    with simulation(engine) as sim:
        calibrate(sim)
        g = sim.grippers["main"]
        closed = run_goal(sim, Goal.from_percent(0.0, 100.0))
        assert closed.outcome is Outcome.SUCCEEDED
        assert 0.0 <= g.stroke.percent(closed.closure) <= 3.0
        opened = run_goal(sim, Goal.from_percent(100.0, 100.0))
        assert opened.reached_goal and g.stroke.percent(opened.closure) > 97.0
        assert max(abs(q) for q in g.backend.joint_positions()) < OPEN_TOLERANCE


@pytest.mark.parametrize("engine", ENGINES)
def test_position_goals_in_free_air_end_within_the_drivers_tolerance(engine):
    with simulation(engine) as sim:
        g = sim.grippers["main"]
        for percent in (10.0, 30.0, 50.0, 70.0, 90.0):
            r = run_goal(sim, Goal.from_percent(percent, 100.0))
            assert r.reached_goal, percent
            assert g.stroke.percent(r.closure) == pytest.approx(
                percent, abs=100.0 * P.REACHED_TOLERANCE / g.stroke.zero), percent


@pytest.mark.parametrize("engine", ENGINES)
def test_interface_b_reads_its_closed_angle_at_the_zero(engine):
    with simulation(engine, "noetic") as sim:
        g = sim.grippers["main"]
        r = run_goal(sim, Goal.from_noetic(P.NOETIC_CLOSED, 1.0))
        assert r.outcome is Outcome.SUCCEEDED  # within 0.1 rad of 0.27: the zero is reachable
        assert g.stroke.noetic(r.closure) == pytest.approx(P.NOETIC_CLOSED,
                                                           abs=P.NOETIC_GOAL_TOLERANCE)
        r = run_goal(sim, Goal.from_noetic(P.NOETIC_OPEN, 1.0))
        assert r.outcome is Outcome.SUCCEEDED
        sim.run(SETTLE)
        assert max(abs(q) for q in g.backend.joint_positions()) < OPEN_TOLERANCE
