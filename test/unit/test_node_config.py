"""The node's configuration and its interfaces' units, without a master (ros/config.py,
ros/interface.py)."""
import math
import types

import pytest

from sake_sim.gripper import command as C
from sake_sim.gripper import params as P
from sake_sim.ros.config import IGNORED, GripperLayout, NodeConfig
from sake_sim.ros.interface import UNITS


def config(**params):
    return NodeConfig.from_params({"~" + k: v for k, v in params.items()}.get)


def test_defaults_are_the_real_drivers():
    c = config()
    assert c.interface == "driver" and c.engine == "bullet" and c.mount == "lift"
    assert c.grippers == (GripperLayout("main", (1,), "/ezgripper/main"),)
    assert c.servo_ids == {"main": [1]}
    assert c.calibrate_on_start and not c.paused and c.real_time_factor == 1.0


def test_interface_a_grippers_are_named_by_the_dict():
    c = config(grippers={"left": [1], "right": [2, 3]})
    assert [(g.name, g.servo_ids, g.action) for g in c.grippers] == [
        ("left", (1,), "/ezgripper/left"), ("right", (2, 3), "/ezgripper/right")]


def test_interface_b_grippers_are_read_as_the_noetic_driver_reads_them():
    params = {"~interface": "noetic", "~no_of_grippers": 2,
              "~gripper_2/action_name": "cmd", "~gripper_2/robot_ns": "arm_2",
              "~gripper_2/servo_ids": [4]}
    c = NodeConfig.from_params(params.get)
    assert c.grippers == (
        GripperLayout("ezgripper_single_mount/gripper_cmd", (1,),
                      "/ezgripper_single_mount/ezgripper_controller/gripper_cmd",
                      "ezgripper_single_mount"),
        GripperLayout("arm_2/cmd", (4,), "/arm_2/ezgripper_controller/cmd", "arm_2"))


def test_a_scene_file_wins_over_the_object():
    assert config(object="tennis_ball").scene == "tennis_ball"
    assert config(object="tennis_ball", scene="s.yaml").scene == "s.yaml"


def test_the_serial_settings_are_accepted_and_ignored():
    assert config(**{k.lstrip("~"): "x" for k in IGNORED}) == config()


@pytest.mark.parametrize("params, says", [
    ({"interface": "ros2"}, "unknown interface 'ros2'; valid: driver, noetic"),
    ({"engine": "ode"}, "unknown engine 'ode'"),
    ({"model": "clay"}, "unknown model 'clay'"),
    ({"mount": "crane"}, "unknown mount 'crane'"),
    ({"real_time_factor": -1}, "~real_time_factor must be >= 0"),
    ({"real_time_factor": math.nan}, "~real_time_factor must be >= 0"),
    ({"real_time_factor": "fast"}, "~real_time_factor must be a number"),
    ({"calibration_duration": math.inf}, "~calibration_duration must be >= 0"),
    ({"clock_rate": 0}, "~clock_rate must be positive"),
    ({"grippers": []}, "~grippers must be a dict"),
    ({"grippers": {"main": 1}}, "servo ids must be a list"),
    ({"interface": "noetic", "no_of_grippers": 0}, "~no_of_grippers must be a whole number"),
    ({"mount": "iiwa", "grippers": {"a": [1], "b": [2]}}, "mount iiwa carries one gripper"),
])
def test_bad_parameters_are_named_with_what_they_accept(params, says):
    with pytest.raises(ValueError) as e:
        config(**params)
    assert says in str(e.value)


STROKE = C.Stroke(P.STROKE_CLOSURE)


def report(closure, torque=0.0):
    return types.SimpleNamespace(closure=closure, torque=torque, stalled=False,
                                 reached_goal=True)


@pytest.mark.parametrize("interface, opened, closed", [("driver", 100.0, 0.0),
                                                       ("noetic", P.NOETIC_OPEN, P.NOETIC_CLOSED)])
def test_each_interface_reports_the_stroke_in_its_units(interface, opened, closed):
    units = UNITS[interface]
    assert units.result(report(0.0), STROKE).position == pytest.approx(opened, abs=1e-6)
    assert units.result(report(P.STROKE_CLOSURE), STROKE).position == pytest.approx(
        closed, abs=1e-6)
    rejected = units.rejected_result(0.0, 0.0, STROKE)
    assert rejected.position == pytest.approx(opened, abs=1e-6) and not rejected.reached_goal


def test_full_effort_reads_100_percent_on_a_and_1_on_b():
    torque = P.SERVO_TORQUE_AT_FULL_EFFORT
    assert UNITS["driver"].effort(torque) == pytest.approx(100.0)
    assert UNITS["noetic"].effort(torque) == pytest.approx(1.0)


def test_only_interface_b_sends_feedback():
    assert UNITS["driver"].feedback(0.0, 0.0, STROKE) is None
    fb = UNITS["noetic"].feedback(0.0, 0.0, STROKE)
    assert fb.position == pytest.approx(P.NOETIC_OPEN, abs=1e-6)


@pytest.mark.parametrize("interface", ["driver", "noetic"])
@pytest.mark.parametrize("position, effort", [(math.nan, 0.5), (0.5, math.inf),
                                              (-math.inf, 0.5)])
def test_malformed_goals_are_refused_with_the_reason(interface, position, effort):
    cmd = types.SimpleNamespace(position=position, max_effort=effort)
    with pytest.raises(C.BadCommand, match="finite"):
        UNITS[interface].goal(cmd)


def test_the_target_is_passed_by_name_and_empty_means_the_scenes_own():
    assert config().target == ""
    assert config(scene="s.yaml", target="can").target == "can"
