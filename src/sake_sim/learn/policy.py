"""A grasp policy of four parameters, as the paper suggests for a gripper with one command
dimension: approach the object, close, wait, lift. Open loop on the episode's clock.

Parameters (PARAMETERS: name, low, high), searched over their box by the optimiser:

* ``approach_depth``: how far the palm goes down from where it starts (the scene's
  START_CLEARANCE above the object's top) before the close, m;
* ``effort``: the close's effort, percent (a torque-mode close, as the comparison's);
* ``x_offset``: the palm's sideways offset along x (across the closing direction), m;
* ``lift_delay``: time from the close command to the lift, s.
"""
import numpy as np

from sake_sim.orchestration.trial import LIFT_HEIGHT
from sake_sim.learn import env as E

PARAMETERS = (("approach_depth", 0.0, 0.055), ("effort", 10.0, 100.0),
              ("x_offset", -0.02, 0.02), ("lift_delay", 0.1, 1.5))
#: s from the episode's start to the close: the approach's time. CHOSEN: a 5.5 cm move
#: on the mount's minimum-jerk path at LIFT_SPEED takes 0.52 s.
APPROACH_TIME = 0.55


def from_unit(u):
    """Parameters from the optimiser's unit box [0, 1]^4 (clipped)."""
    u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
    return tuple(float(lo + x * (hi - lo)) for x, (_, lo, hi) in zip(u, PARAMETERS))


class GraspPolicy:
    """The action at each step of an episode for one parameter vector."""

    def __init__(self, approach_depth, effort, x_offset, lift_delay):
        self.depth, self.effort, self.x, self.delay = approach_depth, effort, x_offset, lift_delay

    def action(self, step):
        """The action of step ``step`` (0 = the first after reset)."""
        t = step * E.ACTION_PERIOD
        if t < APPROACH_TIME:
            return np.array([100.0, 100.0, self.x, 0.0, -self.depth])
        z = LIFT_HEIGHT if t >= APPROACH_TIME + self.delay else -self.depth
        return np.array([0.0, self.effort, self.x, 0.0, z])


def run_episode(env, params, seed):
    """One episode of the policy with ``params`` placed by ``seed``: (return, held, info)."""
    policy = GraspPolicy(*params)
    env.reset(seed=seed)
    total, step, info = 0.0, 0, {}
    terminated = truncated = False
    while not (terminated or truncated):
        _, r, terminated, truncated, info = env.step(policy.action(step))
        total += r
        step += 1
    return total, bool(info.get("held", False)), info
