"""A Gymnasium environment of one grasp: the comparison's trial as an episode an agent drives.

The simulation core is the node's and the comparison's (backends, GripperController,
the Driver); only the commands come from the agent. Every ACTION_PERIOD the agent gives

* the gripper command as the real driver takes it (interface A): position percent
  (100 open .. 0 = torque-mode close) and effort percent (0 = release); a goal is sent
  when the command changes, so an unchanged command finishes and drops to the
  driver's holding torque as on the real gripper;
* the palm's target as offsets from where the mount starts (x, y, z, m), reached on
  the mount's minimum-jerk path (GripperController.move_palm, clipped).

Episode: the object (``obj``) stands where the seed puts it (the comparison's offsets
and turn, seed 0 centred), the gripper opens, then the agent has GRASP_TIME to approach,
close and lift. Then the comparison's test: the mount holds where the agent left it for
the hold time, shakes about there (where a blocked move stopped, if it was), settles, and the episode ends (terminated) with
``info["held"]``, the comparison's success test (risen 80 % of its 10 cm lift and still
under the palm). During the test the agent still commands the gripper, not the mount.
A diverged engine ends the episode, not held, with ``info["error"]``.

Observation (a Dict of float64 boxes, SI): the four finger joints' angles and speeds,
the four proximity readings (m from each face, PROXIMITY_RANGE when nothing is in
range; all four sampled), the driver's state (mode one-hot: released, position,
torque; its target closure, rad; its torque limit and the torque the servo holds, N m
at the shaft; whether a goal runs), the palm's world pose (x, y, z, qx, qy, qz, qw),
the episode's time, and with ``observe_object`` the object's world pose.
"""
import gymnasium as gym
import numpy as np
from gymnasium import spaces

from sake_sim import backends
from sake_sim.backends.base import PhysicsError
from sake_sim.orchestration import metrics as M
from sake_sim.orchestration import trial
from sake_sim.gripper import params as P
from sake_sim.orchestration.controller import GripperController, ticks
from sake_sim.gripper.driver import Goal, Mode
from sake_sim.learn import grasp_quality, rewards
from sake_sim.model import names
from sake_sim.model.geometry import DEFAULT_MODEL
from sake_sim.scenes.named import scene_for

#: s between the agent's actions. CHOSEN: 5 control periods; the gripper and the mount
#: take ~0.1-1 s to move, so 20 Hz loses nothing and keeps episodes short to optimise.
ACTION_PERIOD = 0.05
#: s the agent has to approach, close and lift before the test. CHOSEN: a 3 cm approach
#: (0.4 s), a close (< 1 s), the 10 cm lift (0.94 s at LIFT_SPEED) and some waiting.
GRASP_TIME = 3.0
#: The scene's palm height above the object's top at the start, m. CHOSEN: the
#: comparison's higher grasp height (35 mm), so the approach depth is the agent's.
START_CLEARANCE = 0.035
#: Palm target offsets the agent can ask for, m: x and y within +-PALM_REACH (three
#: times the placement noise), z from START_CLEARANCE + 25 mm down to the lift's
#: 10 cm plus 5 cm up. CHOSEN.
PALM_REACH = 0.03
PALM_Z_RANGE = (-(START_CLEARANCE + 0.025), trial.LIFT_HEIGHT + 0.05)
#: The lift has begun once the palm is this far above its lowest point, m. CHOSEN:
#: above the mount's tracking noise, below anything an object slips in one period.
LIFT_ONSET = 0.002
#: Bounds of the observation boxes (none is reached by a simulation that did not diverge).
_POSE_BOUND = P.OBJECT_WORLD_BOUND
_JOINT_BOUNDS = (P.JOINT_LOWER - P.JOINT_STOP_VIOLATION, P.JOINT_UPPER + P.JOINT_STOP_VIOLATION)
_MODES = (Mode.RELEASED, Mode.POSITION, Mode.TORQUE)
_OPEN = (100.0, 100.0)  # the driver's open command: position 100 %, effort 100 %


def _box(low, high, n=None):
    low = np.full(n, low, dtype=np.float64) if n else np.asarray(low, dtype=np.float64)
    high = np.full(n, high, dtype=np.float64) if n else np.asarray(high, dtype=np.float64)
    return spaces.Box(low, high, dtype=np.float64)


def _pose_box():
    b = _POSE_BOUND
    return _box([-b, -b, -b, -1, -1, -1, -1], [b, b, b, 1, 1, 1, 1])


class EZGripperGraspEnv(gym.Env):
    """One grasp of ``obj`` on ``engine`` ('bullet' or 'dart'), rewarded by ``reward``
    (rewards.REWARDS). See the module's docstring for actions, observations, episodes."""

    metadata = {"render_modes": []}

    def __init__(self, engine="bullet", obj="soup_can", reward="shaped", model=DEFAULT_MODEL,
                 mount="gantry", observe_object=False, hold_time=trial.HOLD_TIME,
                 grasp_time=GRASP_TIME, start_clearance=START_CLEARANCE,
                 position_noise=0.01, yaw_noise=trial.YAW_NOISE):
        super().__init__()
        self.engine, self.obj, self.model, self.mount = engine, obj, model, mount
        self.reward_name = reward
        self._reward = rewards.reward_function(reward)
        self.observe_object = observe_object
        self.hold_time, self.grasp_time = hold_time, grasp_time
        #: s of simulated time from reset to the episode's end (the opening, the grasp
        #: time, the test), plus one action period of slack for rounding.
        self.episode_time = (trial.OPEN_TIME + grasp_time + hold_time + trial.SHAKE_TIME
                             + trial.SHAKE_SETTLE + ACTION_PERIOD)
        self._scene = scene_for(obj, position_noise=position_noise,
                                palm_clearance=start_clearance, yaw_noise=yaw_noise)
        if not self._scene.objects:
            raise ValueError("the grasp environment needs an object, got %r" % (obj,))
        self._name = self._scene.target
        target = next(o for o in self._scene.objects if o.name == self._name)
        self._size = grasp_quality.object_size(target.extent)
        self.backend = None
        self.controller = None
        self.action_space = _box([0.0, 0.0, -PALM_REACH, -PALM_REACH, PALM_Z_RANGE[0]],
                                 [100.0, 100.0, PALM_REACH, PALM_REACH, PALM_Z_RANGE[1]])
        obs = {"joints": _box(*_JOINT_BOUNDS, 4),
               "joint_velocities": _box(-P.DIVERGENCE_VELOCITY, P.DIVERGENCE_VELOCITY, 4),
               "proximity": _box(0.0, P.PROXIMITY_RANGE, 4),
               "driver": _box([0, 0, 0, 0, 0, 0, 0],
                              [1, 1, 1, P.CLOSURE_MAX, P.SERVO_TORQUE_AT_FULL_EFFORT,
                               P.SERVO_TORQUE_AT_FULL_EFFORT / P.SERVO_BACKDRIVE_EFFICIENCY, 1]),
               "palm": _pose_box(),
               "time": _box(0.0, self.episode_time, 1)}
        if observe_object:
            obs["object"] = _pose_box()
        self.observation_space = spaces.Dict(obs)
        self._periods = None  # control periods per action, set with the controller
        test = hold_time + trial.SHAKE_TIME + trial.SHAKE_SETTLE
        self._steps_total = ticks(grasp_time + test, ACTION_PERIOD)
        self._grasp_steps = ticks(grasp_time, ACTION_PERIOD)

    # --- gymnasium --------------------------------------------------------------
    def reset(self, *, seed=None, options=None):
        """The object placed by ``seed`` exactly as the comparison's trial of that seed
        places it (seed 0: centred); without a seed, a placement drawn from the env's
        generator."""
        super().reset(seed=seed)
        placement = seed if seed is not None else int(self.np_random.integers(1, 2 ** 31 - 1))
        # A fresh world each episode, as the comparison's trial: a world reset is not
        # bit-exact on DART (the object's rest on the floor differs by ~1e-10 m), and an
        # episode must not depend on the ones before it. Tens of ms (bench/bench_env.py).
        self.close()
        b = self.backend = backends.create(self.engine, model=self.model, mount=self.mount)
        b.load(self._scene)
        b.reset(placement)
        c = self.controller = GripperController(b)
        c.sense_all = True  # the agent sees all four sensors
        self._periods = ticks(ACTION_PERIOD, c.period)
        self._step = 0
        self._error = None
        self._start = b.object_pose(self._name)[0]
        self._palm_target = (0.0, 0.0, 0.0)  # where the palm goes (clipped), m
        self._requested = self._palm_target  # what the agent asked for last
        self._done = False
        self._lowest = 0.0
        self._onset_palm = None  # the object in the palm's frame when the lift began
        self._quality = None
        self._progress = rewards.GraspProgress()
        self._command = _OPEN
        c.command(Goal.from_percent(*_OPEN))  # open first, as the comparison's trial
        self._run(ticks(trial.OPEN_TIME, c.period))
        self._progress = self._measure(held=None)
        self._last_obs = self._observation()
        return self._last_obs, self._info()

    def step(self, action):
        a = np.asarray(action, dtype=np.float64)
        if a.shape != self.action_space.shape or not np.all(np.isfinite(a)):
            raise ValueError("action must be %d finite numbers (position %%, effort %%, x, y, "
                             "z m), got %r" % (self.action_space.shape[0], action))
        if self._done:
            raise RuntimeError("the episode has ended: call reset()")
        a = np.clip(a, self.action_space.low, self.action_space.high)
        c = self.controller
        command = (float(a[0]), float(a[1]))
        if command != self._command and self._error is None:
            self._command = command
            c.command(Goal.from_percent(*command))
        testing = self._step >= self._grasp_steps
        if not testing and self._error is None:
            target = (float(a[2]), float(a[3]), float(a[4]))
            if target != self._requested:  # a new target: a new move (not a blocked one again)
                self._requested = target
                self._palm_target = c.move_palm(*target)
        previous = self._progress
        self._step += 1
        terminated = self._step >= self._steps_total
        if self._error is None:
            try:
                start = (self._step - 1 - self._grasp_steps) * self._periods  # test's periods
                self._run(self._periods, test_period=start if testing else None)
            except PhysicsError as e:  # a diverged engine: the episode ends, not held
                self._error = str(e)
                terminated = True
        if self._error is None:
            self._progress = self._measure(held=self._held() if terminated else None)
        else:
            self._progress = rewards.GraspProgress(self._progress.rise, self._progress.slip,
                                                   self._progress.push, None, False)
        r = self._reward(previous, self._progress, terminated)
        self._done = terminated
        if self._error is None:  # a diverged world's state is garbage: the last good one
            self._last_obs = self._observation()
        return self._last_obs, float(r), bool(terminated), False, self._info()

    def close(self):
        if self.backend is not None:
            self.backend.close()
            self.backend = None

    # --- the episode --------------------------------------------------------------
    def _run(self, periods, test_period=None):
        """``periods`` control periods; in the test, the comparison's shake from the
        hold's end on (``test_period``: the test's period count at the first one)."""
        c = self.controller
        hold = ticks(self.hold_time, c.period) if self.hold_time > 0 else 0
        shake = ticks(trial.SHAKE_TIME, c.period)
        for k in range(periods):
            if test_period is not None:
                i = test_period + k - hold
                # about where the palm went: its target, or where a blocked move stopped
                centre = c.mount.stalled or self._palm_target
                if 0 <= i < shake:
                    trial.shake(c, centre, i)
                elif i == shake:
                    c.mount.servo_to(centre)
            c.step()
            self._watch_lift()

    def _palm_z(self):
        return self.controller.mount.palm_offset()[2]

    def _watch_lift(self):
        """Catches the moment the lift begins: the grasp quality of the contacts then, the
        push so far, and the object's place in the palm that slip is measured from."""
        if self._onset_palm is not None:
            return
        z = self._palm_z()
        self._lowest = min(self._lowest, z)
        if z - self._lowest > LIFT_ONSET:
            b = self.backend
            self._quality = grasp_quality.backend_epsilon(b, self._name, self._size)
            pos = b.object_pose(self._name)[0]
            self._onset_palm = trial.in_palm_frame(b, pos)
            self._onset_push = M.distance(self._start[:2], pos[:2])

    def _measure(self, held):
        b = self.backend
        pos = b.object_pose(self._name)[0]
        if self._onset_palm is None:
            slip, push = 0.0, M.distance(self._start[:2], pos[:2])
        else:
            slip = M.distance(self._onset_palm, trial.in_palm_frame(b, pos))
            push = self._onset_push
        quality, self._quality = self._quality, None  # paid once, at its step
        return rewards.GraspProgress(pos[2] - self._start[2], slip, push, quality, held)

    def _held(self):
        return trial.held(self.backend, self._name, self._start)

    def _observation(self):
        b, c = self.backend, self.controller
        sp = c.driver.setpoint
        prox = np.nan_to_num(np.asarray(c.sensor_distances, dtype=np.float64),
                             nan=P.PROXIMITY_RANGE, posinf=P.PROXIMITY_RANGE)
        driver = [float(sp.mode == m) for m in _MODES] + [
            sp.closure, sp.torque, c.servo_torque, float(c.driver.waiting)]
        palm = b.link_pose(names.PALM_LINK)
        obs = {"joints": b.joint_positions(), "joint_velocities": b.joint_velocities(),
               "proximity": prox, "driver": driver, "palm": tuple(palm[0]) + tuple(palm[1]),
               "time": (b.time,)}
        if self.observe_object:
            pose = b.object_pose(self._name)
            obs["object"] = tuple(pose[0]) + tuple(pose[1])
        out = {}
        for k, space in self.observation_space.spaces.items():
            out[k] = np.clip(np.asarray(obs[k], dtype=np.float64), space.low, space.high)
        return out

    def _info(self):
        p = self._progress
        info = {"rise": p.rise, "slip": p.slip, "push": p.push,
                "lift_began": self._onset_palm is not None, "steps": self._step}
        if p.held is not None:
            info["held"] = bool(p.held)
        if self._error is not None:
            info["error"] = self._error
        return info
