"""The actuation strategies on their own, without an engine (pure logic)."""
import math

import pytest

from sake_sim.gripper import actuation as A
from sake_sim.gripper import params as P
from sake_sim.gripper import tendon
from sake_sim.gripper.driver import Mode, Setpoint

FULL = P.SERVO_TORQUE_AT_FULL_EFFORT
NO_READING = (math.inf,) * 4


def never_read():
    raise AssertionError("this actuation should not read the joints' efforts")


def test_the_coupled_baseline_servos_half_the_closure_within_the_travel():
    a = A.create("coupled")
    assert a.sensors_needed() == () and a.phases == ("idle", "idle")
    sp = Setpoint(Mode.POSITION, P.CLOSURE_MAX, FULL)
    q = (0.0, 0.1, 1.9, P.JOINT_UPPER)
    # a reference past both joints' closed stops: each joint aims at its stop
    cmd = a.command(sp, (2.0 * P.JOINT_UPPER + 1.0, 0.0, 0.0), q, (0.0,) * 4, 0.0,
                    NO_READING, never_read, P.CONTROL_PERIOD)
    tc, v_max = P.POSITION_SERVO_TIME_CONSTANT, P.JOINT_VELOCITY_LIMIT
    assert cmd.speeds == pytest.approx([v_max, v_max, (P.JOINT_UPPER - 1.9) / tc, 0.0])
    assert cmd.limits == pytest.approx(list(tendon.joint_torques(FULL)))
    assert cmd.servo_torque == FULL
    # the targets it reports are half the closure, as the servo was asked
    assert cmd.targets == (P.JOINT_UPPER + 0.5,) * 4


def test_algorithm1_closes_the_bases_first_then_reads_the_tips_sensors():
    a = A.create("algorithm1")
    q = (0.3, 0.0, 0.3, 0.0)
    a.reset(q)
    assert a.sensors_needed() == (0, 2)  # the bases' sensors while the bases close
    sp = Setpoint(Mode.TORQUE, P.CLOSURE_MAX, FULL)
    closure = tendon.closure(q)
    ref = (closure + 0.05, 3.0, 0.0)
    cmd = a.command(sp, ref, q, (0.0,) * 4, closure, NO_READING, lambda: (0.0,) * 4,
                    P.CONTROL_PERIOD)
    assert a.phases == ("close_base", "close_base")
    assert cmd.speeds[0] > 0.5 and cmd.speeds[2] > 0.5  # the tendon's speed to the bases
    assert cmd.speeds[1] == cmd.speeds[3] == 0.0  # the tips held where they are
    # every joint's limit is the tendon's tension at its pulley, at least the gears' friction
    for limit, share in zip(cmd.limits, tendon.joint_torques(cmd.servo_torque)):
        assert limit == pytest.approx(max(share, P.SERVO_BACKDRIVE_FRICTION))
    # finger 1's base sensor fires: from the next period it reads that finger's tip
    near = (0.5 * P.PROXIMITY_RANGE, math.inf, math.inf, math.inf)
    a.command(sp, (closure + 0.1, 3.0, 0.0), q, (0.0,) * 4, closure, near,
              lambda: (0.0,) * 4, P.CONTROL_PERIOD)
    assert a.sensors_needed() == (1, 2)
    assert a.phases == ("close_tip", "close_base")


def test_an_actuation_is_chosen_by_name_or_given():
    a = A.CoupledActuation()
    assert A.create(a) is a
    assert isinstance(A.create("algorithm1", servo_form="literal"), A.Algorithm1Actuation)
    assert set(A.ACTUATIONS) == {"algorithm1", "coupled"}
    with pytest.raises(ValueError):
        A.create("none")
