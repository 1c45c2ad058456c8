"""The tendon: one wire from the servo's spool through both fingers (HW: SAKE's MuJoCo routing).

A finger's tendon shortens by ``r_b q_b + r_t q_t`` as its base (the palm
pulley, r_b = 6 mm) and its tip (the L2 pulley, r_t = 4.63 mm) close. The
servo's spool takes in both fingers' tendons and one tension acts in both
(the tension is shared), so the servo's encoder reads their mean. By virtual
work a servo torque ``tau`` (N m at the shaft) is a tension ``tau / (2 r_s)``
(r_s the spool's radius) and a joint torque ``tension * r`` at each joint, less
the share friction takes over the route (TENDON_EFFICIENCY).

The pull is counted in radians of *closure*: a finger's closure is
``w_b q_b + w_t q_t`` with ``w = r / r_mean`` (``w_b + w_t = 2``), so that it spans
0..CLOSURE_MAX like "base + tip", the paper's "all possible radians of the
finger" (PAPER II-D), and Algorithm 1's newPos is this closure. The servo's
shaft turns SERVO_TURN_PER_CLOSURE radians per radian of closure.
"""
from sake_sim.gripper import params as P

MEAN_PULLEY_RADIUS = 0.5 * (P.BASE_PULLEY_RADIUS + P.TIP_PULLEY_RADIUS)
#: A finger's closure per radian of its base (tip) joint: the pulley over the mean (~1.13, ~0.87).
BASE_WEIGHT = P.BASE_PULLEY_RADIUS / MEAN_PULLEY_RADIUS
TIP_WEIGHT = P.TIP_PULLEY_RADIUS / MEAN_PULLEY_RADIUS
#: Per joint in names.FINGER_JOINTS order (base 1, tip 1, base 2, tip 2).
WEIGHTS = (BASE_WEIGHT, TIP_WEIGHT, BASE_WEIGHT, TIP_WEIGHT)
#: Joint torque per N m of servo torque: tension per servo torque (1 / 2 r_s) times the
#: pulley radius, = w k / 2 with k = SERVO_TURN_PER_CLOSURE (virtual work), less what
#: the route's friction takes (TENDON_EFFICIENCY).
_TORQUE_SHARE = tuple(0.5 * w * P.SERVO_TURN_PER_CLOSURE * P.TENDON_EFFICIENCY
                      for w in WEIGHTS)
SPOOL_RADIUS = MEAN_PULLEY_RADIUS / P.SERVO_TURN_PER_CLOSURE  # m (~3.9 mm)


def finger_closure(base, tip):
    """One finger's closure, rad."""
    return BASE_WEIGHT * base + TIP_WEIGHT * tip


def closure(positions):
    """What the servo's encoder reads: the mean closure of the two fingers, rad, at most
    CLOSURE_MAX. ``positions`` is (base 1, tip 1, base 2, tip 2)."""
    b1, t1, b2, t2 = positions
    c = 0.5 * (BASE_WEIGHT * (b1 + b2) + TIP_WEIGHT * (t1 + t2))
    return c if c < P.CLOSURE_MAX else P.CLOSURE_MAX


def closure_rate(velocities):
    """The rate of the servo's closure for joint velocities (base 1, tip 1, base 2, tip 2), rad/s."""
    v1, w1, v2, w2 = velocities
    return 0.5 * (BASE_WEIGHT * (v1 + v2) + TIP_WEIGHT * (w1 + w2))


def given_back(routes, velocities):
    """The extra speed (rad/s, per joint) the tendon's length gives the joints it moves
    while a held joint, the other of its finger, is pushed open: that joint pays wire
    back at ``w_held * speed``, and the wire is one length through both fingers (one
    tension: the servo's spool does not tell the fingers apart), so the wire both
    fingers give back is shared out equally among the joints taking it up, each at its
    route's share (closure speed per joint speed, ``routes`` as the controller's).
    Algorithm 1 says the same of the targets: line 18 aims the tip at newPos minus the
    *measured* base. (Each finger's own wire to its own tip was a loop that fed on
    itself: the finger pushed open faster curled its tip faster, which pushed its own
    base open faster still; in a free close on Bullet one finger's tip rode over the
    other's.) Only wire given back counts: a held joint that closes is closed by its
    own hold, and taking wire for it would turn a gripping joint's motor round with
    another joint's jitter. A finger whose two joints the tendon moves (pressing) or
    neither takes none and gives none. Joint order as ``closure``."""
    out = [0.0, 0.0, 0.0, 0.0]
    wire, takers = 0.0, []
    for base in (0, 2):
        tip = base + 1
        if (routes[base] > 0.0) == (routes[tip] > 0.0):
            continue
        moving, held = (base, tip) if routes[base] > 0.0 else (tip, base)
        takers.append(moving)
        paid = -WEIGHTS[held] * velocities[held]
        if paid > 0.0:
            wire += paid
    if wire > 0.0:
        share = wire / len(takers)
        for moving in takers:
            out[moving] = routes[moving] * share
    return out


def joint_torques(servo_torque):
    """The torque a servo torque (N m at the shaft) puts on each finger joint, N m."""
    return tuple(servo_torque * s for s in _TORQUE_SHARE)


def load(efforts, moving):
    """The servo torque the tendon carries, N m at the shaft, from the joint efforts (N m,
    closing positive): the tension it takes to move the joints whose motion the tendon
    makes (``moving``, flags per joint), the least over them (the tendon moves while any
    of them gives way); with none, the most any joint's motor pulls. A tendon only pulls."""
    pulls = [max(e, 0.0) / s for e, s in zip(efforts, _TORQUE_SHARE)]
    routed = [p for p, m in zip(pulls, moving) if m]
    return min(routed) if routed else max(pulls)


def tension(servo_torque):
    """The tendon's tension for a servo torque, N."""
    return servo_torque / (2.0 * SPOOL_RADIUS)
