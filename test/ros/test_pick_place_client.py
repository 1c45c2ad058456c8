"""pick_place's action clients (sake_sim.ros.pick_place.TrackingClient) against the
send_goal race of actionlib's SimpleActionClient (ros/actionlib#206).

Pure logic: a stand-in for actionlib's ActionClient (under SimpleActionClient) makes
the race happen every time: its send_goal hands the goal's acceptance to another
thread, as the status subscriber would, and gives that thread time to run before it
returns the goal's handle. The pick-and-place rostests drive the real clients.
"""
import threading

import pytest
from actionlib import simple_action_client
from actionlib.action_client import CommState
from actionlib.simple_action_client import SimpleActionClient, SimpleGoalState

from sake_sim.ros.pick_place import TrackingClient


class Handle:
    def __init__(self, state):
        self.state = state

    def get_comm_state(self):
        return self.state


class RacingActionClient:
    """Accepts each goal from another thread while send_goal has not yet returned."""

    def __init__(self, ns, action_spec):
        self.ns = ns
        self.threads = []

    def send_goal(self, goal, transition_cb=None, feedback_cb=None):
        gh = Handle(CommState.ACTIVE)
        accept = threading.Thread(target=transition_cb, args=(gh,))
        accept.start()
        accept.join(0.2)  # the server's acceptance arrives before the handle is recorded
        self.threads.append(accept)
        return gh


@pytest.fixture
def racing(monkeypatch):
    monkeypatch.setattr(simple_action_client, "ActionClient", RacingActionClient)


@pytest.mark.parametrize("cls, sees_the_acceptance", [(TrackingClient, True),
                                                      (SimpleActionClient, False)])
def test_the_acceptance_of_a_goal_is_not_lost(racing, cls, sees_the_acceptance):
    client = cls("arm", None)
    became_active = []
    client.send_goal(object(), active_cb=lambda: became_active.append(True))
    for t in client.action_client.threads:
        t.join(5.0)
        assert not t.is_alive()
    # actionlib's own client drops it (the race this class exists for); ours keeps it
    assert (client.simple_state == SimpleGoalState.ACTIVE) == sees_the_acceptance
    assert bool(became_active) == sees_the_acceptance


def test_a_goal_that_ends_after_send_goal_returned_ends_as_before(racing):
    client = TrackingClient("gripper", None)
    for _ in range(2):  # the second goal replaces the first, which had ended
        client.send_goal(object())
        gh = client.gh
        gh.state = CommState.DONE
        gh.get_goal_status, gh.get_result = (lambda: 3), (lambda: None)
        client._handle_transition(gh)  # (the result's thread; no lock held now)
        assert client.simple_state == SimpleGoalState.DONE
