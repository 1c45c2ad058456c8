"""The node's configuration: its private ROS parameters read, checked and held as one value.

Built from any lookup ``get(name, default)``: rospy.get_param in the node, a dict's
``get`` in the tests, so every rule about a parameter holds without a master. A bad
value is a ValueError naming the parameter and what it accepts; the node logs it and
exits with status 2 before it advertises anything.
"""
import dataclasses
import math

from sake_sim import backends
from sake_sim.gripper import params as P
from sake_sim.model import geometry, mounts

#: The two driver eras the node speaks (ros/interface.py: their units).
INTERFACES = ("driver", "noetic")
#: /clock messages per second of sim time, at most one per control period (100 Hz).
#: CHOSEN: as gazebo_ros (pub_clock_frequency, 100 Hz); each rospy publish costs
#: about as much as a physics step, so /clock at every 1 ms step would cap the node.
CLOCK_RATE = 100.0
#: The real driver's serial settings: accepted and ignored (DRV), so a launch file
#: written for the hardware runs here unchanged.
IGNORED = ("~port", "~baud", "~baudrate")


@dataclasses.dataclass(frozen=True)
class GripperLayout:
    """One gripper: its name in the simulation, servo ids, action name and (interface B)
    the robot namespace its driver publishes joint_states under."""
    name: str
    servo_ids: tuple
    action: str
    namespace: str = ""


@dataclasses.dataclass(frozen=True)
class NodeConfig:
    interface: str = "driver"
    grippers: tuple = (GripperLayout("main", (1,), "/ezgripper/main"),)
    engine: str = backends.ENGINES[0]
    #: A YCB object, a URDF path or a scene file (scenes.named.scene_for).
    scene: str = "soup_can"
    #: The object to grasp, by name: the palm starts over it (the scene file's target,
    #: else its first object, when empty).
    target: str = ""
    model: str = geometry.DEFAULT_MODEL
    mount: str = mounts.DEFAULT_MOUNT
    gui: bool = False
    #: Sim seconds per wall second; 0 runs as fast as the machine allows.
    real_time_factor: float = 1.0
    calibrate_on_start: bool = True
    #: Gazebo's paused:=true: the physics paused once the node is ready.
    paused: bool = False
    calibration_duration: float = P.CALIBRATION_DURATION
    clock_rate: float = CLOCK_RATE

    def __post_init__(self):
        _one_of("~interface", self.interface, INTERFACES)
        _one_of("~engine", self.engine, backends.ENGINES)
        _one_of("~model", self.model, geometry.MODELS)
        _one_of("~mount", self.mount, mounts.MOUNTS)
        _at_least("~real_time_factor", self.real_time_factor, 0.0, " (0 = unpaced)")
        _at_least("~calibration_duration", self.calibration_duration, 0.0, " s")
        if not (math.isfinite(self.clock_rate) and self.clock_rate > 0):
            raise ValueError("~clock_rate must be positive, got %r" % (self.clock_rate,))
        if self.mount in mounts.ARMS and len(self.grippers) > 1:
            raise ValueError("mount %s carries one gripper; ~grippers names %d"
                             % (self.mount, len(self.grippers)))

    @classmethod
    def from_params(cls, get):
        """The configuration the node's private parameters describe."""
        interface = get("~interface", "driver")
        _one_of("~interface", interface, INTERFACES)
        layout = _driver_grippers(get) if interface == "driver" else _noetic_grippers(get)
        return cls(
            interface=interface, grippers=layout,
            engine=get("~engine", cls.engine),
            scene=get("~scene", "") or get("~object", cls.scene),  # a scene file wins
            target=str(get("~target", "")),
            model=get("~model", cls.model), mount=get("~mount", cls.mount),
            gui=bool(get("~gui", False)),
            real_time_factor=_number("~real_time_factor", get("~real_time_factor", 1.0)),
            calibrate_on_start=bool(get("~calibrate_on_start", True)),
            paused=bool(get("~paused", False)),
            calibration_duration=_number("~calibration_duration",
                                         get("~calibration_duration", P.CALIBRATION_DURATION)),
            clock_rate=_number("~clock_rate", get("~clock_rate", CLOCK_RATE)))

    @property
    def servo_ids(self):
        """Gripper name -> servo ids, as Simulation takes them."""
        return {g.name: list(g.servo_ids) for g in self.grippers}


def _driver_grippers(get):
    """Interface A: ``~grippers``, a dict name -> [servo ids]; action /ezgripper/<name>."""
    grippers = get("~grippers", {"main": [1]})
    if not isinstance(grippers, dict) or not grippers:
        raise ValueError("~grippers must be a dict name -> [servo ids], got %r" % (grippers,))
    return tuple(GripperLayout(str(n), _ids(n, ids), "/ezgripper/%s" % n)
                 for n, ids in grippers.items())


def _noetic_grippers(get):
    """Interface B: ``~no_of_grippers`` and per gripper ``~gripper_<i>/`` its action name,
    robot namespace and servo ids, as the noetic driver reads them."""
    count = get("~no_of_grippers", 1)
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise ValueError("~no_of_grippers must be a whole number >= 1, got %r" % (count,))
    layout = []
    for i in range(1, count + 1):
        key = "~gripper_%d/" % i
        action = get(key + "action_name", "gripper_cmd")
        robot_ns = get(key + "robot_ns", "ezgripper_single_mount")
        name = "%s/%s" % (robot_ns, action)
        layout.append(GripperLayout(name, _ids(name, get(key + "servo_ids", [1])),
                                    "/%s/ezgripper_controller/%s" % (robot_ns, action),
                                    robot_ns))
    return tuple(layout)


def _ids(name, ids):
    if not isinstance(ids, (list, tuple)) or not ids:
        raise ValueError("gripper %s: servo ids must be a list, got %r" % (name, ids))
    return tuple(ids)


def _one_of(param, value, choices):
    if value not in choices:
        raise ValueError("unknown %s %r; valid: %s" % (param.lstrip("~"), value,
                                                       ", ".join(choices)))


def _number(param, value):
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ValueError("%s must be a number, got %r" % (param, value)) from None


def _at_least(param, value, low, unit):
    if not (math.isfinite(value) and value >= low):
        raise ValueError("%s must be >= %g%s, got %r" % (param, low, unit, value))
