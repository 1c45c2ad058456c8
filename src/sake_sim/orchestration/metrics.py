"""Grasp metrics as pure functions of measured poses and velocities (SI in, mm out).

Kept apart from the trial loop so that each can be checked on constructed cases.
"""
import math
import statistics

#: A grasp succeeded when the object rose at least this fraction of the lift and
#: stayed between the fingers (within HELD_RADIUS of the palm axis).
HELD_FRACTION = 0.8
HELD_RADIUS = 0.05  # m


def distance(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def rotate(q, v, inverse=False):
    """Rotates vector v by unit quaternion q = (x, y, z, w) (or by its inverse)."""
    x, y, z, w = q
    if inverse:
        x, y, z = -x, -y, -z
    # v' = v + 2 w (u x v) + 2 u x (u x v), u = (x, y, z)
    ux = y * v[2] - z * v[1]
    uy = z * v[0] - x * v[2]
    uz = x * v[1] - y * v[0]
    return (v[0] + 2 * (w * ux + y * uz - z * uy),
            v[1] + 2 * (w * uy + z * ux - x * uz),
            v[2] + 2 * (w * uz + x * uy - y * ux))


def in_frame(frame_pose, point):
    """A world point expressed in the frame ((x, y, z), quaternion)."""
    (px, py, pz), q = frame_pose
    return rotate(q, (point[0] - px, point[1] - py, point[2] - pz), inverse=True)


def held(start, end, lift_height, palm_xy=(0.0, 0.0)):
    """The object rose with the lift and is still under the palm."""
    return (end[2] - start[2] >= HELD_FRACTION * lift_height
            and math.hypot(end[0] - palm_xy[0], end[1] - palm_xy[1]) < HELD_RADIUS)


def slip_mm(relative_before, relative_after):
    """How far the object moved relative to the palm, mm."""
    return 1000.0 * distance(relative_before, relative_after)


def quat_multiply(a, b):
    """Hamilton product a * b of quaternions (x, y, z, w): b's rotation, then a's."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz)


def in_frame_rotation(frame_q, q):
    """An orientation q expressed in a frame of world orientation frame_q (x, y, z, w)."""
    x, y, z, w = frame_q
    return quat_multiply((-x, -y, -z, w), q)


def rotation_deg(q0, q1):
    """Angle of the rotation taking orientation q0 to q1 (quaternions x, y, z, w), degrees."""
    dot = abs(sum(a * b for a, b in zip(q0, q1)))
    return math.degrees(2.0 * math.acos(min(1.0, dot)))


def pushed_mm(start, at_grasp):
    """How far the object slid on the floor between two positions, mm (x-y)."""
    return 1000.0 * distance(start[:2], at_grasp[:2])


def grasp_holds(touching_fingers, fingers=("1", "2")):
    """The grasp holds once every finger presses the object (a contact on any of its links)."""
    return set(fingers) <= set(touching_fingers)


def push_until_grasp(track):
    """Push-away: the object's x-y travel from the start of the close until the grasp
    holds (the first sample where both fingers press it), mm, and that sample's index.

    ``track``: samples from the start of the close, each (object position, the
    fingers touching it). A grasp that never holds counts the travel to the last
    sample, index None. Pushing before the first contact and after it (one finger
    shoving the object into the other) both count: what stops it is the grasp.
    """
    if not track:
        return 0.0, None
    start = track[0][0]
    for i, (position, touching) in enumerate(track):
        if grasp_holds(touching):
            return pushed_mm(start, position), i
    return pushed_mm(start, track[-1][0]), None


def rms(values):
    values = list(values)
    return math.sqrt(sum(v * v for v in values) / len(values)) if values else 0.0


def aggregate(trials, keys):
    """Mean and standard deviation of each key over trials (non-numbers skipped)."""
    out = {}
    for k in keys:
        vals = [float(t[k]) for t in trials if isinstance(t.get(k), (int, float))
                and not isinstance(t.get(k), bool) and math.isfinite(float(t[k]))]
        out[k] = (statistics.fmean(vals) if vals else math.nan,
                  statistics.pstdev(vals) if len(vals) > 1 else 0.0)
    flags = [bool(t["held"]) for t in trials if "held" in t]
    out["success_rate"] = sum(flags) / len(flags) if flags else math.nan
    return out
