"""ROS messages <-> the core's SI goals and reports: the one place where units convert.

The real driver's result only echoes the goal; the simulator reports what it
measured: ``position`` (driver percent, 100 = open, on the servo's calibrated
stroke: command.Stroke) and ``effort`` (percent
of the torque at 100 % effort) at the end of the move, ``stalled`` when a
close stopped short on something, ``reached_goal`` within REACHED_TOLERANCE.
"""
from control_msgs.msg import GripperCommandFeedback, GripperCommandResult

from sake_sim.gripper import command as C
from sake_sim.gripper.driver import Goal

#: The one joint interface B's driver publishes (DRV).
NOETIC_JOINT = "left_ezgripper_knuckle_palm_L1_1"


def goal_from_msg(cmd):
    """control_msgs/GripperCommand (percent) -> core Goal; raises BadCommand."""
    return Goal.from_percent(cmd.position, cmd.max_effort)


def result_from_report(report, stroke):
    return GripperCommandResult(position=stroke.percent(report.closure),
                                effort=C.torque_to_effort(report.torque),
                                stalled=report.stalled, reached_goal=report.reached_goal)


def result_for_rejected(closure, torque, stroke):
    """A rejected goal moved nothing: the result reports where the fingers are."""
    return GripperCommandResult(position=stroke.percent(closure),
                                effort=C.torque_to_effort(torque), stalled=False,
                                reached_goal=False)


# --- interface B (the noetic-era driver): radians, effort 0..1 ---------------------
def noetic_goal_from_msg(cmd):
    return Goal.from_noetic(cmd.position, cmd.max_effort)


def noetic_result_from_report(report, stroke):
    return GripperCommandResult(position=stroke.noetic(report.closure),
                                effort=C.noetic_effort(report.torque),
                                stalled=report.stalled, reached_goal=report.reached_goal)


def noetic_result_for_rejected(closure, torque, stroke):
    return GripperCommandResult(position=stroke.noetic(closure),
                                effort=C.noetic_effort(torque),
                                stalled=False, reached_goal=False)


def noetic_feedback(closure, torque, stroke):
    """Interface B feedback: knuckle angle (its radians) and effort 0..1 while moving."""
    return GripperCommandFeedback(position=stroke.noetic(closure),
                                  effort=C.noetic_effort(torque),
                                  stalled=False, reached_goal=False)


def noetic_joint_positions(closure, stroke):
    """Interface B's joint_states: one joint (NOETIC_JOINT), the knuckle angle in its
    own radians (the positions of its JointState, as the relay sends them)."""
    return (stroke.noetic(closure),)
