"""ROS messages <-> the core's SI goals and reports: the one place where units convert.

Each driver era is one units object: interface A (ezgripper_driver) speaks percent
(100 = open) and effort in percent of the torque at 100 % effort; interface B (the
noetic-era driver) speaks the knuckle's radians (-1.5707 open, 0.27 closed) and effort
0..1, sends feedback while a goal moves and publishes one joint of its own. Both map
onto the servo's calibrated stroke (command.Stroke), so a goal means on the simulator
what it means on the hardware.

The real driver's result only echoes the goal; the simulator reports what it
measured: ``position`` and ``effort`` at the end of the move, ``stalled`` when a
close stopped short on something, ``reached_goal`` within REACHED_TOLERANCE. A
rejected goal moved nothing: its result reports where the fingers are.
"""
from control_msgs.msg import GripperCommandFeedback, GripperCommandResult

from sake_sim.gripper import command as C
from sake_sim.gripper.driver import Goal


class Units:
    """One driver era's units; subclasses say how a position and an effort read."""

    #: The value of ``~interface`` that selects it.
    name = None
    #: Hz of its joint_states (DRV).
    joint_state_rate = None
    #: Whether its driver sends feedback while a goal moves.
    sends_feedback = False

    def goal(self, cmd):
        """control_msgs/GripperCommand -> core Goal; raises command.BadCommand."""
        raise NotImplementedError

    def position(self, closure, stroke):
        raise NotImplementedError

    def effort(self, torque):
        raise NotImplementedError

    def result(self, report, stroke):
        return GripperCommandResult(position=self.position(report.closure, stroke),
                                    effort=self.effort(report.torque),
                                    stalled=report.stalled, reached_goal=report.reached_goal)

    def rejected_result(self, closure, torque, stroke):
        return GripperCommandResult(position=self.position(closure, stroke),
                                    effort=self.effort(torque), stalled=False,
                                    reached_goal=False)

    def feedback(self, closure, torque, stroke):
        """Feedback while moving, or None where the driver sends none."""
        if not self.sends_feedback:
            return None
        return GripperCommandFeedback(position=self.position(closure, stroke),
                                      effort=self.effort(torque), stalled=False,
                                      reached_goal=False)


class Percent(Units):
    """Interface A: percent of the stroke (100 = open), effort in percent."""

    name = "driver"
    joint_state_rate = 100.0  # Hz, as Gazebo's joint state plugin (DRV notes)

    def goal(self, cmd):
        return Goal.from_percent(cmd.position, cmd.max_effort)

    def position(self, closure, stroke):
        return stroke.percent(closure)

    def effort(self, torque):
        return C.torque_to_effort(torque)


class Radians(Units):
    """Interface B: the knuckle's radians, effort 0..1, feedback while moving."""

    name = "noetic"
    joint_state_rate = 50.0  # Hz, interface B's driver (DRV)
    sends_feedback = True
    #: The one joint its driver publishes (DRV).
    joint = "left_ezgripper_knuckle_palm_L1_1"

    def goal(self, cmd):
        return Goal.from_noetic(cmd.position, cmd.max_effort)

    def position(self, closure, stroke):
        return stroke.noetic(closure)

    def effort(self, torque):
        return C.noetic_effort(torque)


UNITS = {u.name: u for u in (Percent(), Radians())}
