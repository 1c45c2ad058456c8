"""Interface A's messages <-> the core's SI goals and reports (the one conversion place).

The real driver's result only echoes the goal; the simulator reports what it
measured: ``position`` (driver percent, 100 = open) and ``effort`` (percent
of the torque at 100 % effort) at the end of the move, ``stalled`` when a
close stopped short on something, ``reached_goal`` within REACHED_TOLERANCE.
"""
from control_msgs.msg import GripperCommandResult

from sake_sim.gripper import command as C
from sake_sim.gripper.driver import Goal


def goal_from_msg(cmd):
    """control_msgs/GripperCommand (percent) -> core Goal; raises BadCommand."""
    return Goal.from_percent(cmd.position, cmd.max_effort)


def result_from_report(report):
    return GripperCommandResult(position=C.closure_to_percent(report.closure),
                                effort=C.torque_to_effort(report.torque),
                                stalled=report.stalled, reached_goal=report.reached_goal)


def result_for_rejected(cmd):
    return GripperCommandResult(position=float("nan"), effort=0.0, stalled=False,
                                reached_goal=False)
