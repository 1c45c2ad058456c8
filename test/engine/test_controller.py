"""The control loop's own rules, on a real engine (Bullet, the faster to load)."""
import math

import pytest

from sake_sim import backends
from sake_sim.gripper import command as C
from sake_sim.gripper import params as P
from sake_sim.gripper import tendon
from sake_sim.gripper.servo import GearTrain
from sake_sim.orchestration.controller import GripperController, reference_speed
from sake_sim.gripper.driver import Goal
from sake_sim.scenes.named import scene_for


def test_reference_speed_follows_what_the_motor_can_do_at_the_effort():
    """A DC motor's no-load speed scales with its PWM: at 100 % effort (800/1023 of
    full PWM) the servo turns at 800/1023 of its 63 rpm."""
    full = reference_speed(P.SERVO_TORQUE_AT_FULL_EFFORT)
    shaft = full * P.SERVO_TURN_PER_CLOSURE
    assert shaft == pytest.approx(P.SERVO_NO_LOAD_SPEED * P.DRIVER_TORQUE_LIMIT_FULL
                                  / P.DRIVER_TORQUE_LIMIT_MAX)
    assert reference_speed(C.effort_to_torque(20.0)) == pytest.approx(0.2 * full)
    assert reference_speed(0.0) > 0.0  # a goal at no effort still ends


def test_the_holding_torque_keeps_the_grip_it_only_lowers_the_torque():
    """After a close stalls on the can the driver drops to its holding torque; that
    is not a new move, so the reference runs on, and the servo's gear train, stalled
    under the grip's load, keeps holding the tendon with the torque the close
    reached (the stuck band of servo.GearTrain): all four joints keep pressing at
    the tendon's full-effort torques."""
    b = backends.create("bullet")
    b.load(scene_for("soup_can"))
    c = GripperController(b)
    c.command(Goal.from_percent(0.0, 100.0))
    while not c.reports and b.time < 4.0:
        c.step()
    assert c.reports and c.reports[-1].stalled
    hold = P.HOLDING_EFFORT_FRACTION * P.SERVO_TORQUE_AT_FULL_EFFORT
    full = tendon.joint_torques(P.SERVO_TORQUE_AT_FULL_EFFORT)
    for _ in range(20):  # the first 0.2 s of holding, when a restart would show
        c.step()
        assert c.driver.setpoint.torque == pytest.approx(hold)
        assert c.torques == pytest.approx(full, rel=0.01)
        assert c.servo_torque > 5 * hold
    b.close()


def test_a_full_effort_open_after_a_weak_one_opens_at_its_own_speed():
    """A 1 % open, then a 100 % open to the same place (the same closure): the second
    is a new move at its own speed. It had been taken for a torque change only, kept
    the 1 % reference's crawl from the closed grip, and Algorithm 1 at full torque then
    closed the tips back onto that reference: the open 'stalled' and left the fingers
    at 0.78 / 0.83 rad (found by the reopen property test)."""
    b = backends.create("bullet")
    b.load(scene_for("soup_can"))
    c = GripperController(b)
    c.command(Goal.from_percent(0.0, 100.0))
    c.run(2.0)
    assert min(b.joint_positions()) > 0.5  # closed on the can
    c.command(Goal.from_percent(100.0, 1.0))
    c.run(0.05)
    c.reports.clear()
    c.command(Goal.from_percent(100.0, 100.0))
    c.run(1.5)
    assert c.reports and c.reports[-1].reached_goal and not c.reports[-1].stalled
    assert max(b.joint_positions()) < 0.05
    b.close()


def test_with_no_band_the_holding_torque_is_all_that_holds():
    """The same close with a gear train that back-drives freely (efficiency 1): after
    the drop the tendon carries only the driver's 13 %: what a grasp keeps comes from
    the gear train, not from anything else in the loop."""
    b = backends.create("bullet")
    b.load(scene_for("soup_can"))
    c = GripperController(b)
    c.actuation.gear_train = GearTrain(efficiency=1.0)
    c.command(Goal.from_percent(0.0, 100.0))
    while not c.reports and b.time < 4.0:
        c.step()
    c.run(0.2)
    hold = P.HOLDING_EFFORT_FRACTION * P.SERVO_TORQUE_AT_FULL_EFFORT
    assert c.servo_torque == pytest.approx(hold)
    assert c.torques == pytest.approx(tendon.joint_torques(hold))
    b.close()


def test_a_control_step_is_a_whole_number_of_physics_steps():
    b = backends.create("bullet")
    b.load(scene_for("empty"))
    c = GripperController(b, period=0.0104)
    assert c.substeps == 10 and c.period == pytest.approx(10 * b.timestep)
    t0 = b.time
    c.step()
    assert b.time - t0 == pytest.approx(c.period)
    with pytest.raises(ValueError):
        GripperController(b, period=float("nan"))
    b.close()


def test_the_sensors_sampled_are_those_algorithm1_reads():
    """Per finger the base's sensor until the base stops, then (from the very next
    period) the tip's; the others are not sampled (NaN) unless sense_all asks."""
    b = backends.create("bullet")
    b.load(scene_for("soup_can"))
    c = GripperController(b)
    c.step()
    assert c.sensors_read() == (0, 2)
    d = c.sensor_distances
    assert math.isinf(d[0]) and math.isinf(d[2]) and math.isnan(d[1]) and math.isnan(d[3])
    c.command(Goal.from_percent(0.0, 100.0))
    while not c.actuation.fingers[0].base_stopped and b.time < 3.0:
        c.step()
    assert c.actuation.fingers[0].base_stopped
    c.step()  # the next period samples the tip's sensor, whatever the sensing rate
    assert 1 in c.sensors_read() and not math.isnan(c.sensor_distances[1])
    assert math.isnan(c.sensor_distances[0])
    c.sense_all = True
    c.run(P.PROXIMITY_PERIOD)
    assert not any(math.isnan(x) for x in c.sensor_distances)
    assert 1 in c.sensors_read() and 0 not in c.sensors_read()  # what Algorithm 1 reads
    b.close()


def test_the_coupled_baseline_samples_no_sensor():
    b = backends.create("bullet")
    b.load(scene_for("soup_can"))
    c = GripperController(b, actuation="coupled")
    c.run(0.1)
    assert c.sensors_read() == ()
    assert all(math.isnan(x) for x in c.sensor_distances)
    b.close()


@pytest.mark.parametrize("engine", backends.ENGINES)
def test_the_coupled_baseline_servos_each_joint_to_half_the_closure(engine):
    """The baseline's position servo runs in the core (actuation.CoupledActuation) on the
    engines' velocity motors: a 50 % goal in free air brings all four joints to half its
    closure each."""
    b = backends.create(engine)
    b.load(scene_for("empty"))
    c = GripperController(b, actuation="coupled")
    c.command(Goal.from_percent(50.0, 100.0))
    c.run(1.5)
    half = 0.5 * c.driver.stroke.closure(0.5)
    assert b.joint_positions() == pytest.approx((half,) * 4, abs=0.05)
    assert c.targets == (half,) * 4
    b.close()


def test_an_unknown_actuation_is_a_clear_error():
    b = backends.create("bullet")
    b.load(scene_for("empty"))
    with pytest.raises(ValueError, match="algorithm1"):
        GripperController(b, actuation="tendon-magic")
    b.close()


def test_a_held_joint_pushed_open_gives_its_wire_to_the_joints_the_tendon_moves():
    """One wire: while finger 1's tip closes alone (its base held) and the base is pushed
    open at 2 rad/s, the base pays out w_b * 2 rad/s of closure, which the tip takes up
    over its weight; finger 2 presses (both joints moving): it neither gives nor takes."""
    tip_only = (0.0, 1.0 / tendon.TIP_WEIGHT)
    press = (0.5, 0.5)
    extra = tendon.given_back(tip_only + press, (-2.0, 5.0, -2.0, 5.0))
    assert extra[1] == pytest.approx(2.0 * tendon.BASE_WEIGHT / tendon.TIP_WEIGHT)
    assert extra[0] == extra[2] == extra[3] == 0.0
    # A held joint that closes takes no wire (its own hold closes it), and the bases alone
    # closing share the wire of a tip pushed open: half of it each.
    assert tendon.given_back(tip_only * 2, (2.0, 5.0, 0.0, 5.0)) == [0.0] * 4
    base_only = (1.0 / tendon.BASE_WEIGHT, 0.0)
    extra = tendon.given_back(base_only * 2, (4.0, -1.0, 4.0, 0.0))
    half = 0.5 * tendon.TIP_WEIGHT / tendon.BASE_WEIGHT
    assert extra == pytest.approx([half, 0.0, half, 0.0])


def test_the_wire_both_bases_give_back_goes_to_both_tips_alike():
    """The tension is one: bases pushed open at different speeds (a free close's
    fingertips pressing askew) speed both tips alike, so the finger pushed open faster
    does not also curl faster (a loop that fed on itself: on Bullet one tip rode over
    the other's)."""
    tip_only = (0.0, 1.0 / tendon.TIP_WEIGHT)
    extra = tendon.given_back(tip_only * 2, (-3.0, 6.0, -1.0, 6.0))
    wire = tendon.BASE_WEIGHT * (3.0 + 1.0)
    assert extra[1] == extra[3] == pytest.approx(0.5 * wire / tendon.TIP_WEIGHT)
    assert extra[0] == extra[2] == 0.0


def test_a_tip_closing_while_its_base_is_pushed_open_turns_faster_than_alone():
    """In a free close the fingertips meet and the closing tips push the bases back open;
    the wire the bases give goes to the tips, which then turn faster than the servo's
    speed alone turns a tip (the URDF's velocity limit), as fast as that wire allows
    and no faster. (On DART: Bullet's box fingertips meet askew, and their impacts
    throw the joints.)"""
    b = backends.create("dart")
    b.load(scene_for("empty"))
    c = GripperController(b)
    c.command(Goal.from_percent(0.0, 100.0))
    alone = reference_speed(P.SERVO_TORQUE_AT_FULL_EFFORT) / tendon.TIP_WEIGHT
    fastest, beyond_wire = 0.0, 0.0
    for _ in range(80):
        before = b.joint_velocities()
        c.step()
        qd = b.joint_velocities()
        both = all(p == "close_tip" for p in c.actuation.phases)
        paid = sum(max(-before[base], 0.0) for base in (0, 2)) * tendon.BASE_WEIGHT
        for f, (base, tip) in enumerate(((0, 1), (2, 3))):
            if c.actuation.phases[f] == "close_tip" and qd[base] < -0.5:
                fastest = max(fastest, qd[tip])
                if both:  # the servo's speed and half the wire both bases paid last period
                    beyond_wire = max(beyond_wire, qd[tip] - alone - 0.5 * paid / tendon.TIP_WEIGHT)
    b.close()
    assert fastest > P.JOINT_VELOCITY_LIMIT
    assert beyond_wire < 0.05 * P.JOINT_VELOCITY_LIMIT
