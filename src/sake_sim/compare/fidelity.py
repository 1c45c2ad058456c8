"""The real gripper's published figures, measured on the simulation: pure trial functions.

Each function builds its own world on one engine, runs the driver's own
semantics (a goal through ``GripperController.command``: close at the given
effort, then the driver's holding torque min(13 %, effort)) and returns what
it measured, in SI units. ``bench/fidelity.py`` prints them beside SAKE's
figures (HW: 35 N grip force; 5 kg enveloping and 2.5 kg pinch payload on a
90 mm pipe; a full no-load stroke in about 0.58 s) and
``test/engine/test_fidelity.py`` asserts their targets on short runs.
"""
import math

from sake_sim import backends
from sake_sim.orchestration import metrics as M
from sake_sim.gripper import params as P
from sake_sim.orchestration.controller import GripperController
from sake_sim.gripper.driver import Goal
from sake_sim.model import names
from sake_sim.scenes.objects import PALM_DEPTH, ObjectSpec, Scene
from sake_sim.scenes.named import scene_for

#: A joint slower than this is still, rad/s. CHOSEN: well under the servo's jitter target.
STILL_SPEED = 0.02
#: The fixed box of the grip-force figure: 60 mm across the fingers (world y). CHOSEN:
#: mid-range of the 145 mm grasp width (HW).
GRIP_BOX = ObjectSpec("grip_box", "box", (0.06, 0.06, 0.06), 1.0, fixed=True)
#: SAKE's payload figures are for a 90 mm pipe (HW); 200 mm long, lying across the fingers.
PIPE_DIAMETER = 0.09
PIPE_LENGTH = 0.2
#: Pinch: the palm this much higher than for the wrap, so that only the tips reach the
#: pipe. CHOSEN.
PINCH_RAISE = 0.04
PAYLOAD_LIFT = 0.10  # m
PAYLOAD_HOLD = 3.0  # s
#: A payload is held when it slipped less than this relative to the palm. CHOSEN.
PAYLOAD_SLIP = 0.01  # m
#: The pipe lies along world x: a quarter turn about y takes its axis (z) there.
_ALONG_X = (0.0, math.sin(math.pi / 4), 0.0, math.cos(math.pi / 4))


def _finger_of(link):
    for finger in names.FINGERS:
        if link in (names.link_of(finger, "base"), names.link_of(finger, "tip")):
            return finger
    return None


def finger_forces(backend):
    """Sum of the contact normal forces on each finger's links, N: (finger 1, finger 2)."""
    out = {f: 0.0 for f in names.FINGERS}
    for c in backend.contacts():
        f = _finger_of(c.link)
        if f is not None and c.normal_force is not None:
            out[f] += c.normal_force
    return tuple(out[f] for f in names.FINGERS)


def _controller(engine, scene, **options):
    b = backends.create(engine, **options)
    b.load(scene)
    b.reset(0)
    return b, GripperController(b)


def _close(c, effort=100.0, timeout=P.DRIVER_MOTION_TIMEOUT + 0.5):
    """A torque-mode close at ``effort`` %; runs until the driver reports. Returns the report."""
    return _goal(c, Goal.from_percent(0.0, effort), timeout)


def _goal(c, goal, timeout=P.DRIVER_MOTION_TIMEOUT + 0.5):
    """Runs ``goal`` until the driver reports it; returns the report (None on a timeout)."""
    c.reports.clear()
    c.command(goal)
    t0 = c.backend.time
    while not c.reports and c.backend.time - t0 < timeout:
        c.step()
    return c.reports[-1] if c.reports else None


def free_close(engine, seconds=1.5, **options):
    """A torque-mode close at 100 % from open with nothing to grasp.

    Returns dict: ``still_after`` (s from the goal until all four joints stay below
    STILL_SPEED), ``q`` (final joints), ``asymmetry`` (largest |finger 1 - finger 2|
    joint by joint, rad), ``closure`` (tendon closure over its range)."""
    b, c = _controller(engine, scene_for("empty"), **options)
    c.command(Goal.from_percent(0.0, 100.0))
    t0 = b.time
    last_moving = 0.0
    while b.time - t0 < seconds:
        c.step()
        if max(abs(v) for v in b.joint_velocities()) >= STILL_SPEED:
            last_moving = b.time - t0
    q = b.joint_positions()
    out = {"still_after": last_moving + c.period, "q": q,
           "asymmetry": max(abs(q[0] - q[2]), abs(q[1] - q[3])),
           "closure": c.closure_fraction()}
    b.close()
    return out


#: The position goals of the percent figure, driver percent.
PERCENT_GOALS = (10.0, 30.0, 50.0, 70.0, 90.0)


def percent_map(engine, goals=PERCENT_GOALS, **options):
    """Percent as a user compares it with the hardware, after the driver's calibration.

    Returns dict: ``zero`` (the calibration's zero, rad of closure), ``closed_percent``
    (the reading after a free torque close at 100 %), ``open_joint`` (the joint farthest
    from open after a 100 % goal, rad) and ``goal_errors`` (per goal of ``goals``, the
    reading's distance from it, percent) with ``goals_reached`` (every one reached)."""
    b, c = _controller(engine, scene_for("empty"), **options)
    c.driver.calibrate(b.time, c.tendon)
    while c.driver.calibrating:
        c.step()
    stroke = c.driver.stroke
    closed = _close(c)
    _goal(c, Goal.from_percent(100.0, 100.0))
    open_joint = max(abs(q) for q in b.joint_positions())
    errors, reached = [], True
    for goal in goals:
        r = _goal(c, Goal.from_percent(goal, 100.0))
        reached = reached and r is not None and r.reached_goal
        errors.append(abs(stroke.percent(c.tendon) - goal))
    b.close()
    return {"zero": stroke.zero, "closed_percent": stroke.percent(closed.closure),
            "open_joint": open_joint, "goal_errors": errors, "goals_reached": reached}


def grip_force(engine, effort=100.0, hold_seconds=1.0, **options):
    """Per-finger normal force on a fixed 60 mm box: at the close's torque (mean over
    the last 50 ms before the driver finishes) and under the holding torque after it.

    Returns dict: ``full`` and ``hold`` (finger 1, finger 2) in N."""
    scene = Scene([GRIP_BOX])
    b, c = _controller(engine, scene, **options)
    window = []
    c.reports.clear()
    c.command(Goal.from_percent(0.0, effort))
    t0 = b.time
    while b.time - t0 < P.DRIVER_MOTION_TIMEOUT + 0.5:
        c.step()
        if c.reports:  # the driver finished within this period: it holds already
            break
        window = (window + [finger_forces(b)])[-5:]
    full = tuple(sum(w[k] for w in window) / len(window) for k in range(2))
    held = []
    for _ in range(int(round(hold_seconds / c.period))):
        c.step()
        held.append(finger_forces(b))
    tail = held[len(held) // 2:]
    hold = tuple(sum(w[k] for w in tail) / len(tail) for k in range(2))
    b.close()
    return {"full": full, "hold": hold}


def pipe_scene(mass, raise_palm=0.0, clearance=P.PALM_CLEARANCE):
    """The 90 mm pipe lying across the fingers, the palm ``clearance`` + ``raise_palm``
    above its top."""
    pipe = ObjectSpec("pipe", "cylinder", (PIPE_DIAMETER, PIPE_LENGTH), mass)
    return Scene([pipe], mount_height=PIPE_DIAMETER + clearance + raise_palm + PALM_DEPTH)


def hold_payload(engine, mass, pinch=False, **options):
    """Closes on the pipe at 100 %, lifts it PAYLOAD_LIFT and holds PAYLOAD_HOLD s.

    Returns dict: ``held`` (rose with the palm and slipped less than PAYLOAD_SLIP),
    ``slip`` (m, relative to the palm from the end of the lift), ``lifted`` (m)."""
    scene = pipe_scene(mass, PINCH_RAISE if pinch else 0.0)
    b, c = _controller(engine, scene, **options)
    b.set_object_pose("pipe", (0.0, 0.0, 0.5 * PIPE_DIAMETER), _ALONG_X)
    start = b.object_pose("pipe")[0]
    _close(c)
    c.lift_to(PAYLOAD_LIFT)
    c.run(1.875 * PAYLOAD_LIFT / P.LIFT_SPEED + 0.2)
    palm = lambda: b.link_pose(names.PALM_LINK)  # noqa: E731
    rel0 = M.in_frame(palm(), b.object_pose("pipe")[0])
    c.run(PAYLOAD_HOLD)
    end = b.object_pose("pipe")[0]
    slip = M.distance(rel0, M.in_frame(palm(), end))
    lifted = end[2] - start[2]
    b.close()
    return {"held": slip < PAYLOAD_SLIP and lifted > 0.8 * PAYLOAD_LIFT, "slip": slip,
            "lifted": lifted}


def hold_jitter(engine, obj="mustard_bottle", seconds=5.0, **options):
    """Closes on a YCB object at 100 %, lifts it and holds ``seconds``: RMS joint speed
    over the hold (rad/s) and whether it was still held."""
    b, c = _controller(engine, scene_for(obj), **options)
    start = b.object_pose(obj)[0]
    _close(c)
    c.lift_to(PAYLOAD_LIFT)
    c.run(1.875 * PAYLOAD_LIFT / P.LIFT_SPEED + 0.2)
    speeds = []
    for _ in range(int(round(seconds / c.period))):
        c.step()
        speeds.extend(b.joint_velocities())
    end = b.object_pose(obj)[0]
    b.close()
    return {"jitter_rms": M.rms(speeds), "held": end[2] - start[2] > 0.8 * PAYLOAD_LIFT}


def efforts_at(engine, substeps, **options):
    """Joint efforts (N m) and finger forces (N) of the grip on the fixed box, read after
    a control period made of ``substeps`` engine steps (the same world state)."""
    scene = Scene([GRIP_BOX])
    b, c = _controller(engine, scene, **options)
    _close(c)
    c.run(0.3)
    b.step(substeps)
    out = {"efforts": b.joint_efforts(), "forces": finger_forces(b)}
    b.close()
    return out


#: SAKE's MuJoCo model on a free soup can (HW): pushed 1.45 mm by 1.5 s, creep 3.0 mm in 10 s.
MUJOCO_PUSH_TIME = 1.5  # s
MUJOCO_CREEP_TIME = 10.0  # s


def push_and_creep(engine, push_time=MUJOCO_PUSH_TIME, creep_time=MUJOCO_CREEP_TIME, **options):
    """The free soup can, centred: how far a full close pushes it on the floor by
    ``push_time`` after the goal (m, x-y), and how far it then creeps relative to the
    palm over ``creep_time`` of holding (m), as HW measured SAKE's MuJoCo model."""
    b, c = _controller(engine, scene_for("soup_can"), **options)
    start = b.object_pose("soup_can")[0]
    c.command(Goal.from_percent(0.0, 100.0))
    c.run(push_time)
    here = b.object_pose("soup_can")[0]
    palm = b.link_pose(names.PALM_LINK)
    rel0 = M.in_frame(palm, here)
    c.run(creep_time)
    rel1 = M.in_frame(b.link_pose(names.PALM_LINK), b.object_pose("soup_can")[0])
    b.close()
    return {"push": M.distance(start[:2], here[:2]), "creep": M.distance(rel0, rel1)}


#: The masses a payload sweep tries, kg: wrapped 0.5..10, pinched 0.25..5 (HW rates 5 and 2.5).
WRAP_MASSES = tuple(0.5 * k for k in range(1, 21))
PINCH_MASSES = tuple(0.25 * k for k in range(1, 21))


def payload_sweep(engine, pinch=False, masses=None, **options):
    """Holds the pipe at every mass of ``masses`` (kg, ascending; default WRAP_MASSES or
    PINCH_MASSES). Returns dict: ``held`` (mass -> held), ``up_to`` (the heaviest mass
    with every lighter one held, 0 if the lightest falls), ``heaviest`` (held at all)."""
    masses = masses or (PINCH_MASSES if pinch else WRAP_MASSES)
    held = {m: hold_payload(engine, m, pinch, **options)["held"] for m in masses}
    up_to = 0.0
    for m in masses:
        if not held[m]:
            break
        up_to = m
    return {"held": held, "up_to": up_to, "heaviest": max([m for m in masses if held[m]] or [0.0])}
