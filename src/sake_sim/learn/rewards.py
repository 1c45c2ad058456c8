"""Reward functions of a grasp episode, selectable by name (the paper's future work: "a
reward function of how well a grasp has been performed").

Each is a pure function ``reward(previous, now, terminated)`` of two consecutive
:class:`GraspProgress` snapshots the environment measures, so each can be checked on
constructed cases and the episode's return is the same whatever the step size:

* ``sparse``: 1 at the end if the object is held after the lift, hold and shake (the
  comparison's success test), else 0.
* ``shaped``: the change of a potential (Ng et al. 1999: potential-based shaping keeps
  the optimal policies): the object's rise as a share of the lift, less penalties for
  its slip in the palm after the lift began and for its push along the floor before.
  Plus the sparse success at the end, so holding is still what pays most.
* ``grasp_quality``: Ferrari and Canny's epsilon of the contacts at the moment the lift
  begins (grasp_quality.py), paid once then.
"""
from sake_sim.orchestration.trial import LIFT_HEIGHT

#: Slip and push are charged per this length. CHOSEN: 1 cm of slip or push costs
#: SLIP_PENALTY / PUSH_PENALTY of the potential, a full lift is worth 1.
PENALTY_LENGTH = 0.01  # m
SLIP_PENALTY = 0.1  # CHOSEN: a 1 cm slip in the palm costs a tenth of the lift
PUSH_PENALTY = 0.1  # CHOSEN: as a slip: 1 cm of push before the grasp holds
SUCCESS_BONUS = 1.0  # CHOSEN: the shaped reward's end bonus, the sparse reward's unit


class GraspProgress:
    """What the rewards see of an episode at one moment, SI.

    ``rise``: the object's height above where it stood, m. ``slip``: its displacement
    in the palm's frame since the lift began (0 before), m. ``push``: its travel along
    the floor from its start until the lift began, m. ``quality``: the grasp's epsilon
    at the moment the lift began, None before (and after that moment's step).
    ``held``: the success test, None until the episode's end.
    """

    __slots__ = ("rise", "slip", "push", "quality", "held")

    def __init__(self, rise=0.0, slip=0.0, push=0.0, quality=None, held=None):
        self.rise, self.slip, self.push = rise, slip, push
        self.quality, self.held = quality, held

    def __repr__(self):
        return "GraspProgress(rise=%.4f, slip=%.4f, push=%.4f, quality=%s, held=%s)" % (
            self.rise, self.slip, self.push, self.quality, self.held)


def sparse(previous, now, terminated):
    return SUCCESS_BONUS if terminated and now.held else 0.0


def shaping_potential(p):
    """The shaped reward's potential: the rise as a share of the lift (at most 1), less
    the slip and push penalties."""
    lift = min(max(p.rise, 0.0) / LIFT_HEIGHT, 1.0)
    return lift - (SLIP_PENALTY * p.slip + PUSH_PENALTY * p.push) / PENALTY_LENGTH


def shaped(previous, now, terminated):
    return shaping_potential(now) - shaping_potential(previous) + sparse(previous, now,
                                                                         terminated)


def grasp_quality(previous, now, terminated):
    return now.quality if now.quality is not None else 0.0


REWARDS = {"sparse": sparse, "shaped": shaped, "grasp_quality": grasp_quality}


def reward_function(name):
    try:
        return REWARDS[name]
    except KeyError:
        raise ValueError("unknown reward %r; choose one of: %s" % (name, ", ".join(REWARDS)))
