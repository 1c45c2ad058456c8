"""One grasp trial: a pure function of (object, engine, settings, seed) -> metrics.

The paper's sequence: open, close in torque mode on the object, lift 10 cm,
hold, shake a little, open. Everything the comparison reports is measured
here, in SI units (lengths in the metrics dict are in mm where named so).
"""
import math
import time

from sake_sim import backends
from sake_sim.gripper import params as P
from sake_sim.orchestration.controller import GripperController, ticks
from sake_sim.gripper.driver import Goal
from sake_sim.orchestration import metrics as M
from sake_sim.model import names
from sake_sim.model.geometry import DEFAULT_MODEL
from sake_sim.model.mounts import DEFAULT_MOUNT
from sake_sim.scenes.named import scene_for

LIFT_HEIGHT = 0.10  # m, the lift of the paper's sequence. CHOSEN: clear of the floor
#: s, the lifted hold; the object's creep relative to the palm is measured over it.
#: CHOSEN: 10 s shows slow slip (up to 22 mm on the box model) that 2 s hid.
HOLD_TIME = 10.0
#: Seeded random turn of the object about z, rad (uniform within +-). CHOSEN: an object
#: set down by eye under the gripper, as the +-1 cm position offset.
YAW_NOISE = math.radians(15.0)
SHAKE_AMPLITUDE = 0.01  # m, vertical (the palm's z, through the mount)
SHAKE_FREQUENCY = 2.0  # Hz
SHAKE_TIME = 1.0  # s
SHAKE_SETTLE = 0.3  # s at rest after the shake, before the held test. CHOSEN.
OPEN_TIME = 0.3  # s of the opening before the close (the fingers start open). CHOSEN.
CLOSE_TIMEOUT = 4.0  # s
RECORD_PERIOD = 0.01  # s between samples of the recorded trajectory
CONTACT_PERIOD = 0.01  # s between contact reads (penetration, when the grasp holds)
#: Which finger each gripper link belongs to (the palm to none).
FINGER_OF_LINK = {names.link_of(f, s): f for f in names.FINGERS for s in names.SEGMENTS}


def in_palm_frame(backend, point):
    return M.in_frame(backend.link_pose(names.PALM_LINK), point)


def in_palm_orientation(backend, q):
    """An object's world orientation q relative to the palm's (the palm's full pose)."""
    return M.in_frame_rotation(backend.link_pose(names.PALM_LINK)[1], q)


class Recorder:
    """Samples of time, joints, phases, sensors, object and palm, every RECORD_PERIOD."""

    def __init__(self, palm_clearance=P.PALM_CLEARANCE, model=DEFAULT_MODEL,
                 mount=DEFAULT_MOUNT):
        self.rows = []
        self.palm_clearance = palm_clearance  # the scene's, so a renderer can rebuild it
        self.model = model  # the gripper model, drawn the same
        self.mount = mount  # and its mount

    def sample(self, c, obj, stage):
        b = c.backend
        row = {"t": b.time, "stage": stage, "q": b.joint_positions(),
               "qd": b.joint_velocities(), "phase": c.actuation.phases,
               "sensors": c.sensors_firing(), "mount": b.mount_positions()}
        if obj:
            row["object"], row["object_orientation"] = b.object_pose(obj)
        self.rows.append(row)


def run_trial(obj="soup_can", engine="bullet", seed=0, actuation="algorithm1",
              servo_form="standard", timestep=None, position_noise=0.01, effort=100.0,
              palm_clearance=P.PALM_CLEARANCE, record=False, yaw_noise=YAW_NOISE,
              mount=DEFAULT_MOUNT, target=None, **engine_options):
    """Runs one trial; returns (metrics dict, Recorder or None).

    ``obj``: a YCB name, a URDF path or a scene file; the trial grasps ``target`` (an
    object's name: the scene file's target, else its first object) and the palm starts
    over it (Scene.start). ``palm_clearance`` is the grasp height: the gap between the palm and the
    object's top when the fingers close, m. ``mount`` carries the gripper
    (sake_sim.model.mounts.MOUNTS). ``engine_options`` go to backends.create (e.g.
    ``model``, the gripper model).
    """
    b = backends.create(engine, timestep=timestep, mount=mount, **engine_options)
    b.load(scene_for(obj, position_noise=position_noise, palm_clearance=palm_clearance,
                     yaw_noise=yaw_noise, target=target))
    b.reset(seed)
    c = GripperController(b, servo_form=servo_form, actuation=actuation)
    rec = Recorder(palm_clearance, b.model, b.mount) if record else None
    c.sense_all = record  # a record shows all four sensors, not only those Algorithm 1 reads
    m = {"object": obj, "engine": engine, "seed": seed, "actuation": actuation,
         "timestep": b.timestep, "control_period": c.period, "palm_clearance": palm_clearance,
         "mount": mount}
    m.update({k: v for k, v in engine_options.items()})
    name = b.scene.target
    steps = [0]  # control periods
    record_every = ticks(RECORD_PERIOD, c.period)
    contact_every = ticks(CONTACT_PERIOD, c.period)
    max_pen = [0.0]
    track = None  # from the start of the close until the grasp holds: (position, fingers)

    def advance(seconds, stage, each=None):
        n = ticks(seconds, c.period)
        for i in range(n):
            if each:
                each(i)
            c.step()
            steps[0] += 1
            if name is not None and steps[0] % contact_every == 0:
                contacts = b.contacts()
                for ct in contacts:
                    max_pen[0] = max(max_pen[0], ct.penetration)
                if track is not None and not (track and M.grasp_holds(track[-1][1])):
                    fingers = {FINGER_OF_LINK[ct.link] for ct in contacts
                               if ct.object == name and ct.link in FINGER_OF_LINK}
                    track.append((b.object_pose(name)[0], fingers))
            if rec and steps[0] % record_every == 0:
                rec.sample(c, name, stage)

    wall0 = time.perf_counter()
    start, start_q = b.object_pose(name) if name else (None, None)
    start_in_palm = in_palm_orientation(b, start_q) if name else None
    c.command(Goal.from_percent(100.0, 100.0))
    advance(OPEN_TIME, "open")
    c.reports.clear()
    t_close = b.time
    if name:
        track = [(b.object_pose(name)[0], set())]
    c.command(Goal.from_percent(0.0, effort))
    while not c.reports and b.time - t_close < CLOSE_TIMEOUT:
        advance(0.01, "close")
    m["closing_time"] = b.time - t_close
    report = c.reports[-1] if c.reports else None
    m["close_stalled"] = bool(report and report.stalled)
    m["final_closure"] = c.tendon
    if name:
        m["pushed_mm"], at = M.push_until_grasp(track)
        m["grasp_time"] = at * CONTACT_PERIOD if at is not None else math.nan
        track = None
    c.lift_to(LIFT_HEIGHT)
    advance(1.875 * LIFT_HEIGHT / P.LIFT_SPEED + 0.3, "lift")  # min-jerk at LIFT_SPEED, settle
    rel0 = in_palm_frame(b, b.object_pose(name)[0]) if name else None
    velocities = []
    advance(HOLD_TIME, "hold", lambda _: velocities.extend(b.joint_velocities()))
    m["joints_after_hold"] = b.joint_positions()
    m["jitter_rms"] = M.rms(velocities)
    if name:  # creep: slip relative to the palm over the lifted hold
        m["creep_mm"] = M.slip_mm(rel0, in_palm_frame(b, b.object_pose(name)[0]))

    lifted = (0.0, 0.0, LIFT_HEIGHT)
    advance(SHAKE_TIME, "shake", lambda i: shake(c, lifted, i))
    c.mount.servo_to(lifted)
    advance(SHAKE_SETTLE, "shake")
    if name:
        pos, quat = b.object_pose(name)
        m["slip_mm"] = M.slip_mm(rel0, in_palm_frame(b, pos))
        # the object's turn relative to the palm (the palm's full pose)
        m["tilt_deg"] = M.rotation_deg(start_in_palm, in_palm_orientation(b, quat))
        m["lifted_mm"] = 1000.0 * (pos[2] - start[2])
        m["held"] = held(b, name, start)
        m["max_penetration_mm"] = 1000.0 * max_pen[0]
    c.command(Goal.from_percent(100.0, 100.0))
    advance(1.0, "release")
    if name:
        m["released"] = b.object_pose(name)[0][2] < start[2] + 0.5 * LIFT_HEIGHT
    wall = time.perf_counter() - wall0
    m["steps"] = steps[0] * c.substeps  # physics steps
    m["steps_per_s"] = m["steps"] / wall
    m["real_time_factor"] = m["steps"] * b.timestep / wall
    m["open_closure"] = c.tendon
    b.close()
    return m, rec


def shake(controller, centre, i):
    """The shake's ``i``-th control period about the palm offset ``centre`` (x, y, z, m):
    the mount's set point SHAKE_AMPLITUDE * sin(2 pi f t) above it, with its speed."""
    w = 2 * math.pi * SHAKE_FREQUENCY
    t = i * controller.period
    x, y, z = centre
    controller.mount.servo_to((x, y, z + SHAKE_AMPLITUDE * math.sin(w * t)),
                              (0.0, 0.0, SHAKE_AMPLITUDE * w * math.cos(w * t)))


def held(backend, name, start):
    """The comparison's success test now: object ``name``, which stood at ``start``,
    rose with the lift and is under the palm (metrics.held)."""
    palm = backend.link_pose(names.PALM_LINK)[0]
    return M.held(start, backend.object_pose(name)[0], LIFT_HEIGHT, palm[:2])


def tip_gap(backend):
    """Distance between the two fingertip ends (the tip link's far end on its x axis,
    the same point on either model), m."""
    ends = []
    for finger in names.FINGERS:
        (x, y, z), q = backend.link_pose(names.link_of(finger, "tip"))
        d = M.rotate(q, (P.TIP_LINK_EXTENT[0][1], 0.0, 0.0))
        ends.append((x + d[0], y + d[1], z + d[2]))
    return M.distance(*ends)
