"""control_msgs is generated from control_msgs_defs/ with the distribution's md5 sums."""
import pytest

import control_msgs.msg as m

# ../shared/reference/ros-on-debian.md: the sums the ROS distribution's classes carry.
STANDARD = {
    "GripperCommand": "680acaff79486f017132a7f198d40f08",
    "GripperCommandGoal": "86fd82f4ddc48a4cb6856cfa69217e43",
    "GripperCommandResult": "e4cbff56d3562bcf113da5a5adeef91f",
    "GripperCommandFeedback": "e4cbff56d3562bcf113da5a5adeef91f",
    "GripperCommandAction": "950b2a6ebe831f5d4f4ceaba3d8be01e",
    "GripperCommandActionGoal": "aa581f648a35ed681db2ec0bf7a82bea",
    "GripperCommandActionResult": "143702cb2df0f163c5283cedc5efc6b6",
    "GripperCommandActionFeedback": "653dff30c045f5e6ff3feb3409f4558d",
    # control_msgs 1.5 (noetic): the arm's trajectory action and the controller state
    "FollowJointTrajectoryAction": "bc4f9b743838566551c0390c65f1a248",
    "FollowJointTrajectoryGoal": "69636787b6ecbde4d61d711979bc7ecb",
    "FollowJointTrajectoryResult": "493383b18409bfb604b4e26c676401d2",
    "FollowJointTrajectoryFeedback": "10817c60c2486ef6b33e97dcd87f4474",
    "FollowJointTrajectoryActionGoal": "cff5c1d533bf2f82dd0138d57f4304bb",
    "FollowJointTrajectoryActionResult": "c4fb3b000dc9da4fd99699380efcc5d9",
    "FollowJointTrajectoryActionFeedback": "d8920dc4eae9fc107e00999cce4be641",
    "JointTolerance": "f544fe9c16cf04547e135dd6063ff5be",
    "JointTrajectoryControllerState": "10817c60c2486ef6b33e97dcd87f4474",
}


@pytest.mark.parametrize("name", sorted(STANDARD))
def test_md5_sums_match_the_distribution(name):
    cls = getattr(m, name)
    assert cls._type == "control_msgs/" + name
    assert cls._md5sum == STANDARD[name]


def test_goal_round_trips_through_serialisation():
    import io
    goal = m.GripperCommandGoal(command=m.GripperCommand(position=0.01, max_effort=20.0))
    buf = io.BytesIO()
    goal.serialize(buf)
    back = m.GripperCommandGoal()
    back.deserialize(buf.getvalue())
    assert back.command.position == 0.01 and back.command.max_effort == 20.0


def test_trajectory_msgs_come_from_debian():
    import trajectory_msgs.msg as t
    assert t.__file__.startswith("/usr/lib/python3/dist-packages/")
    assert t.JointTrajectory._md5sum == "65b4f94a94d1ed67169da35a02f33d3f"
