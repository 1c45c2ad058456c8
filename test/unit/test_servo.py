"""The servo law (paper eq. 1-4), both forms."""
import math

import pytest

from sake_sim.gripper.servo import ServoLaw


def law(form, **gains):
    g = dict(kp=2.0, ki=0.0, kd=0.0, kff1=0.0, kff2=0.0)
    g.update(gains)
    return ServoLaw(1, form, **g)


def test_standard_proportional_term():
    s = law("standard")
    assert s.torques([0.5], [0], [0], [0.25], [0], 10.0, 0.001)[0] == pytest.approx(0.5)


def test_standard_saturates_at_kappa():  # eq. 1
    s = law("standard")
    assert s.torques([5.0], [0], [0], [0.0], [0], 0.3, 0.001)[0] == pytest.approx(0.3)
    assert s.torques([-5.0], [0], [0], [0.0], [0], 0.3, 0.001)[0] == pytest.approx(-0.3)


def test_standard_feed_forward_uses_reference_derivatives():  # eq. 2
    s = law("standard", kp=0.0, kff1=0.1, kff2=0.01)
    assert s.torques([0], [2.0], [3.0], [0], [0], 10.0, 0.001)[0] == pytest.approx(0.23)


def test_standard_derivative_on_error_rate():
    s = law("standard", kp=0.0, kd=0.5)
    assert s.torques([0], [1.0], [0], [0], [0.2], 10.0, 0.001)[0] == pytest.approx(0.4)


def test_standard_integral_removes_steady_error_and_does_not_wind_up():
    s = law("standard", kp=0.0, ki=1.0)
    for _ in range(1000):
        s.torques([0.1], [0], [0], [0.0], [0], 10.0, 0.001)
    assert s.integral[0] == pytest.approx(0.1, rel=1e-6)
    # saturated: the integral term is bounded by min(kappa, integral_limit)
    s = law("standard", kp=5.0, ki=1.0, integral_limit=10.0)
    for _ in range(100000):
        s.torques([1.0], [0], [0], [0.0], [0], 0.2, 0.001)
    assert abs(s.integral[0]) <= 0.2 / 1.0 + 1e-12
    s = law("standard", kp=0.0, ki=2.0, integral_limit=0.05)
    for _ in range(100000):
        s.torques([1.0], [0], [0], [0.0], [0], 5.0, 0.001)
    assert 2.0 * s.integral[0] == pytest.approx(0.05)


def test_literal_form_is_equation_3_as_printed():
    s = ServoLaw(1, "literal", kp=2.0, ki=0.5, kd=0.1, kff1=0.0, kff2=0.0, velocity_guard=0.05)
    e, v = 0.3, 2.0
    expected = 2.0 * e + 0.5 * e * v + 0.1 * e / v
    assert s.torques([e], [0], [0], [0.0], [v], 100.0, 0.001)[0] == pytest.approx(expected)


def test_literal_guard_keeps_the_law_finite_at_rest():
    s = ServoLaw(1, "literal", kp=0.0, ki=0.0, kd=0.1, kff1=0.0, kff2=0.0, velocity_guard=0.05)
    tau = s.torques([0.3], [0], [0], [0.0], [0.0], 100.0, 0.001)[0]
    assert math.isfinite(tau)
    assert tau == pytest.approx(0.1 * 0.3 / 0.05)
    # sign kept for negative velocities
    tau = s.torques([0.3], [0], [0], [0.0], [-0.01], 100.0, 0.001)[0]
    assert tau == pytest.approx(-0.1 * 0.3 / 0.05)


def test_literal_saturates_too():
    s = ServoLaw(1, "literal", kp=100.0, ki=0.0, kd=0.0, kff1=0.0, kff2=0.0)
    assert s.torques([1.0], [0], [0], [0.0], [0.0], 0.5, 0.001)[0] == 0.5


def test_unknown_form_is_rejected():
    with pytest.raises(ValueError):
        ServoLaw(1, "fancy")


def test_motor_command_is_a_velocity_source_with_the_stall_torque_as_limit():
    from sake_sim.gripper import params as P
    from sake_sim.gripper.servo import motor_command
    b_closure = P.SERVO_MOTOR_DAMPING * P.SERVO_TURN_PER_CLOSURE
    speed, limit = motor_command(1.0)  # 1 N m of stall torque worth of PWM
    assert speed == pytest.approx(1.0 / b_closure)
    assert limit == pytest.approx(1.0)
    speed, limit = motor_command(-0.5)
    assert speed < 0 and limit == pytest.approx(0.5)
    assert motor_command(0.0) == (0.0, 0.0)
    # at full PWM the shaft turns at the data sheet's 63 rpm: the 2500-tick stroke, the
    # calibrated zero to open, in 0.58 s; at the driver's 100 % (800 of 1023) in 0.74 s
    full = motor_command(P.SERVO_STALL_TORQUE)[0]
    assert full * P.SERVO_TURN_PER_CLOSURE == pytest.approx(P.SERVO_NO_LOAD_SPEED)
    assert P.STROKE_CLOSURE / full == pytest.approx(0.58, abs=0.01)
    assert P.STROKE_CLOSURE / motor_command(P.SERVO_TORQUE_AT_FULL_EFFORT)[0] == pytest.approx(
        0.745, abs=0.01)


def test_the_gear_train_keeps_the_tension_a_stalled_close_reached():
    """Driving, the gear train passes the motor's torque; when the motor's torque drops
    under the load it sticks and keeps what it held, up to the motor's torque over the
    back-drive efficiency, until a stronger command or a load that stays below the
    motor's torque (the object gone)."""
    from sake_sim.gripper import params as P
    from sake_sim.gripper.servo import GearTrain
    g = GearTrain(efficiency=0.2)
    assert g.torque(1.0, load=0.2) == 1.0 and not g.stuck  # closing freely: the motor's
    assert g.torque(1.0, load=1.0) == 1.0 and not g.stuck  # stalled at full torque: the same
    assert g.torque(1.0, load=1.01) == 1.0 and not g.stuck  # within the solver's slop
    assert g.torque(0.13, load=1.0) == pytest.approx(0.65) and g.stuck  # band 0.13 / 0.2
    assert g.torque(0.13, load=0.65) == pytest.approx(0.65)  # stuck, still held
    for _ in range(P.GEAR_RELEASE_PERIODS - 1):
        assert g.torque(0.13, load=0.05) == pytest.approx(0.65)  # a dip does not release
    assert g.torque(0.13, load=0.05) == pytest.approx(0.13) and not g.stuck  # object gone
    g.torque(1.0, load=1.0)
    g.torque(0.13, load=1.0)
    assert g.torque(1.0, load=0.65) == 1.0 and not g.stuck  # a stronger command drives
    assert g.torque(-0.3, load=1.0) == pytest.approx(0.3)  # paying out (opening)
    free = GearTrain(efficiency=1.0)  # no band: back-drives at the motor's torque
    free.torque(1.0, load=1.0)
    assert free.torque(0.13, load=1.0) == pytest.approx(0.13)
    with pytest.raises(ValueError):
        GearTrain(efficiency=0.0)


def test_a_released_servo_pays_the_tendon_out_as_its_rotor_spins_up():
    from sake_sim.gripper import params as P
    from sake_sim.gripper.servo import BackDrivenServo
    s = BackDrivenServo()
    curled = (1.0, 1.94, 1.0, 1.94)
    speeds, limits = s.command(curled, P.CONTROL_PERIOD)
    first = s.payout
    assert 0.0 < first < 0.5  # from rest: one period's acceleration of the reflected rotor
    assert all(v < 0.0 for v in speeds)  # every joint opens
    assert speeds[1] / speeds[0] == pytest.approx(1.94)  # in proportion: all reach open together
    assert all(lim > P.SERVO_BACKDRIVE_FRICTION for lim in limits)  # the spring's pull, restrained
    s.command(curled, P.CONTROL_PERIOD)
    assert s.payout == pytest.approx(2 * first)  # it accelerates, it does not jump
    assert s.command((0.0,) * 4, P.CONTROL_PERIOD)[0] == (0.0,) * 4 and s.payout == 0.0
    light = BackDrivenServo(inertia=s.inertia / 100.0)
    light.command(curled, P.CONTROL_PERIOD)
    assert light.payout == pytest.approx(100.0 * first)  # the rotor's inertia is what bounds it
