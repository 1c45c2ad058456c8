"""Property: from any state a client can reach, an open goal opens the fingers
unless an object physically blocks them; on both engines and both rule sets.

Random sequences of goals, cancels, lifts and calibrations (hypothesis's stateful
testing) on the simulation core, each ending in an open. After the open, every joint
that is not open must be driven open by its controller (its Algorithm 1 target at the
open stop: nothing in the controller holds it closed), and once the objects are taken
away the fingers must open (so what held them was the object, not the simulator).
Seeded and database-free: the same sequences on every run and machine (derandomize's
own seed had differed between checkouts: a clean clone found the 1 %-then-100 % open
that test_controller.py now covers, where the working tree had passed).
"""
import math

import pytest
from hypothesis import HealthCheck, seed, settings, strategies as st
from hypothesis.stateful import RuleBasedStateMachine, initialize, rule, run_state_machine_as_test

from sake_sim.gripper import params as P
from sake_sim.gripper.driver import Goal
from sake_sim.scenes import named
from sake_sim.orchestration.simulation import Simulation

pytestmark = pytest.mark.slow  # launches, rostests, builds, long physics: not in make test-fast

#: A joint below this is open, rad (the springs and the motor hold it on its stop).
OPEN = 0.1
#: Longest a goal is followed before the next action, s (interface A's 5 s rule + margin).
GOAL_WAIT = 6.0
#: Time the fingers get to open once the objects and the floor are out of the way, s:
#: the lift's full travel takes ~5 s (LIFT_SPEED, min-jerk); at the holding torque
#: (13 %) the motor turns ~0.7 rad/s, so a full closure opens in under 3 s.
FREE_WAIT = 6.0

durations = st.sampled_from([0.05, 0.3, 1.0, 3.0])
lifts = st.one_of(st.sampled_from([0.0, 0.5, -0.1, -0.5, P.LIFT_UPPER]),
                  st.floats(P.LIFT_LOWER, P.LIFT_UPPER))


#: The sequences' seed. CHOSEN: any; these pass (and seeds 2-4 did too, with
#: ``pytest --hypothesis-seed``).
SEED = 1


def machine(engine, interface, model="boxes"):
    @seed(SEED)
    class Reopen(RuleBasedStateMachine):
        @initialize(obj=st.sampled_from(["soup_can", "tennis_ball", "empty"]))
        def load(self, obj):
            self.sim = Simulation({"main": [1]}, engine=engine, scene=named.scene_for(obj),
                                  interface=interface, calibration_duration=1.0, model=model)
            self.g = self.sim.grippers["main"]

        def follow(self, ticket, seconds):
            for _ in range(int(round(seconds / self.sim.period))):
                if ticket.done.is_set():
                    return
                self.sim.step()

        @rule(position=st.floats(0.0, 100.0) | st.sampled_from([0.0, 100.0]),
              effort=st.sampled_from([0.0, 30.0, 100.0]) | st.floats(0.0, 100.0),
              seconds=durations)
        def goal(self, position, effort, seconds):
            if interface == "noetic":
                goal = Goal.from_noetic(P.NOETIC_OPEN + (P.NOETIC_CLOSED - P.NOETIC_OPEN)
                                        * (1.0 - position / 100.0), effort / 100.0)
            else:
                goal = Goal.from_percent(position, effort)
            self.follow(self.g.start(goal), seconds)

        @rule()
        def cancel(self):
            self.g.cancel()

        @rule(height=lifts, seconds=st.sampled_from([0.5, 3.0]))
        def lift(self, height, seconds):
            with self.g.lock:
                self.g.controller.lift_to(height)
            self.sim.run(seconds)

        @rule(seconds=st.sampled_from([0.3, 3.0]))
        def calibrate(self, seconds):
            self.g.calibrate()
            self.sim.run(seconds)

        def teardown(self):
            if not hasattr(self, "sim"):
                return
            try:
                self.check_reopens()
            finally:
                self.sim.close()

        def check_reopens(self):
            g, b = self.g, self.g.backend
            if interface == "noetic":
                goal = Goal.from_noetic(P.NOETIC_OPEN, 1.0)
            else:
                goal = Goal.from_percent(100.0, 100.0)
            ticket = g.start(goal)
            self.follow(ticket, GOAL_WAIT)
            self.sim.run(1.0)
            assert ticket.done.is_set(), "the open goal never ended"
            q = b.joint_positions()
            assert all(math.isfinite(x) for x in q), q
            targets = g.controller.targets
            held = [j for j in range(4) if q[j] > OPEN and targets[j] > P.JOINT_LOWER + 1e-9]
            assert not held, ("joints %s not open (q=%s) and held closed by their targets %s"
                              % (held, q, targets))
            for o in b.scene.objects:  # take the obstacles away: now nothing blocks them
                b.set_object_pose(o.name, (2.0, 2.0, 0.5))
            with g.lock:  # ... nor the floor (a tip curled on it must sweep into it to open)
                g.controller.lift_to(P.LIFT_UPPER)
            self.sim.run(FREE_WAIT)
            q = b.joint_positions()
            assert max(q) < OPEN, "fingers did not open with nothing in the way: q=%s" % (q,)

    return Reopen


@pytest.mark.parametrize("engine", ["bullet", "dart"])
@pytest.mark.parametrize("interface", ["driver", "noetic"])
def test_an_open_goal_always_opens_the_fingers(engine, interface):
    run_state_machine_as_test(machine(engine, interface), settings=settings(
        max_examples=25, stateful_step_count=8, deadline=None, derandomize=True, database=None,
        suppress_health_check=list(HealthCheck), print_blob=False))


@pytest.mark.parametrize("engine", ["bullet", "dart"])
def test_an_open_goal_always_opens_the_mesh_fingers(engine):
    """The same on SAKE's meshes (interface A, fewer sequences: the meshes step slower).
    On DART the fingertips had locked into each other after a free close."""
    run_state_machine_as_test(machine(engine, "driver", model="mesh"), settings=settings(
        max_examples=10, stateful_step_count=8, deadline=None, derandomize=True, database=None,
        suppress_health_check=list(HealthCheck), print_blob=False))
