"""The fidelity targets, from short runs of bench/fidelity.py's own trials (physics outcomes only).

The real gripper's figures (HW): 35 N grip force; 5 kg wrapped and 2.5 kg pinched on a
90 mm pipe, under the driver's 13 % holding torque (DRV).
"""
import pytest

from sake_sim import backends
from sake_sim.compare import fidelity as F
from sake_sim.gripper import params as P
from sake_sim.gripper import tendon
from sake_sim.orchestration.controller import reference_speed

pytestmark = pytest.mark.slow
ENGINES = backends.ENGINES
SAKE_GRIP = 35.0  # N, HW


@pytest.fixture(scope="module")
def grips():
    return {e: F.grip_force(e) for e in ENGINES}


@pytest.mark.parametrize("engine", ENGINES)
def test_the_grip_at_full_torque_is_sakes_35_newtons_and_survives_the_holding_torque(
        grips, engine):
    g = grips[engine]
    for force in g["full"]:
        assert 0.85 * SAKE_GRIP <= force <= 1.15 * SAKE_GRIP
    for full, hold in zip(g["full"], g["hold"]):
        assert hold > 0.9 * full  # the gear train keeps it after the drop to 13 %


def test_the_engines_agree_on_the_grip(grips):
    grip = [min(grips[e]["full"]) for e in ENGINES]
    assert max(grip) - min(grip) <= 0.15 * max(grip), dict(zip(ENGINES, grip))


@pytest.mark.parametrize("engine", ENGINES)
def test_a_wrapped_90mm_pipe_of_4_5_kg_is_lifted_and_held(engine):
    r = F.hold_payload(engine, 4.5, pinch=False)
    assert r["held"] and r["slip"] < F.PAYLOAD_SLIP


@pytest.mark.parametrize("engine", [pytest.param(e, marks=pytest.mark.xfail(
    strict=True, reason="MuJoCo: the fingertips close over the pipe's top half (contact "
    "normals 35-48 degrees up) and slide off it as it lifts")) if e == "mujoco" else e
    for e in ENGINES])
def test_a_pinched_90mm_pipe_is_held_at_every_mass_up_to_2_2_kg(engine):
    """SAKE rates the pinch 2.5 kg; the target is 2.2 kg, at every lighter mass of the sweep
    too (before the gear train stuck under a load still sliding, 35 % of them fell)."""
    masses = tuple(m for m in F.PINCH_MASSES if m <= 2.25)
    r = F.payload_sweep(engine, pinch=True, masses=masses)
    assert r["up_to"] >= 2.2, r["held"]


@pytest.mark.parametrize("engine", ENGINES)
def test_a_pinched_20_kg_pipe_is_not_held(engine):
    """Nothing welds: friction at the fingertips cannot carry 196 N."""
    assert not F.hold_payload(engine, 20.0, pinch=True)["held"]


@pytest.mark.parametrize("engine", ENGINES)
def test_the_mustard_bottle_is_held(engine):
    """Held through the lift at the driver's holding torque (0/3 before the gear train),
    and still (jitter <= 0.01 rad/s). On Bullet the bottle rocked between the
    four motors at their torque limits (0.076 rad/s) until the fingers got their joints'
    damping (params.JOINT_DAMPING)."""
    r = F.hold_jitter(engine, "mustard_bottle", seconds=2.0)
    assert r["held"]
    assert r["jitter_rms"] <= 0.01


@pytest.mark.parametrize("engine", ENGINES)
def test_efforts_and_contact_forces_do_not_depend_on_the_substeps(engine):
    one, ten = F.efforts_at(engine, 1), F.efforts_at(engine, 10)
    assert ten["efforts"] == pytest.approx(one["efforts"], rel=0.02, abs=0.01)
    assert ten["forces"] == pytest.approx(one["forces"], rel=0.02)
    # and they are joint torques in N m: the base presses with the tendon's full torque
    assert one["efforts"][0] == pytest.approx(
        tendon.joint_torques(P.SERVO_TORQUE_AT_FULL_EFFORT)[0], rel=0.02)


def test_every_engine_reads_the_same_efforts_and_forces_on_the_same_grip():
    a, *others = (F.efforts_at(e, 10) for e in ENGINES)
    for b in others:
        assert a["efforts"][0::2] == pytest.approx(b["efforts"][0::2], rel=0.05)  # the bases
        assert a["forces"] == pytest.approx(b["forces"], rel=0.05)


@pytest.mark.parametrize("engine", ENGINES)
def test_a_free_close_runs_at_the_servos_speed(engine):
    """The bases close at the servo's no-load speed at 100 % effort's PWM (through the
    base's pulley); the tips then curl, taking up the wire the bases give back. The
    close covers the servo's 2500-tick stroke (the calibrated zero to open) and ends
    within 25 % of the stroke's time at that PWM (0.745 s, HW derived), the two fingers
    level on Bullet (its sequential impulses while the fingers touch, backends/bullet.py
    _SELF_CONTACT_GAP). On DART one finger's base pushes the other's back by ~0.06 rad
    as the pressed tips creep (README, fidelity): bounded here at what it reaches."""
    from sake_sim.orchestration.controller import GripperController
    from sake_sim.gripper.driver import Goal
    from sake_sim.scenes.named import scene_for
    b = backends.create(engine)
    b.load(scene_for("empty"))
    c = GripperController(b)
    c.command(Goal.from_percent(0.0, 100.0))
    c.run(0.2)
    expected = reference_speed(P.SERVO_TORQUE_AT_FULL_EFFORT) / tendon.BASE_WEIGHT
    assert b.joint_velocities()[0::2] == pytest.approx((expected, expected), rel=0.02)
    b.close()
    r = F.free_close(engine)  # bench/fidelity.py's 1.5 s (DART's bases creep on: README)
    assert r["closure"] > 0.7
    stroke_time = P.STROKE_CLOSURE / reference_speed(P.SERVO_TORQUE_AT_FULL_EFFORT)
    assert stroke_time == pytest.approx(0.745, abs=0.01)
    assert 0.75 * stroke_time <= r["still_after"] <= 1.25 * stroke_time
    assert r["asymmetry"] <= (0.05 if engine == "bullet" else 0.08)