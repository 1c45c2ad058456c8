"""The Gymnasium grasp environment on both engines: Gymnasium's own checker, seeded
determinism, the vector env, real episodes under each reward, the gantry's x/y action."""
import functools
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from sake_sim import backends
from sake_sim.learn import ENV_ID
from sake_sim.learn import policy as pol
from sake_sim.learn.env import EZGripperGraspEnv
from sake_sim.scenes.named import scene_for

SHORT_HOLD = 1.0  # s: the test episodes' lifted hold (the comparison's is 10 s)
CENTRE = pol.from_unit([0.5] * len(pol.PARAMETERS))  # approach 27.5 mm, 55 %, lift after 0.8 s
#: The centre's approach, effort and offset, lifting once its close has wrapped the can: a
#: 55 % close runs at 55 % of the PWM's speed over the 2500-tick stroke, and its contacts
#: span the can's wrenches ~1 s after the command (at 0.8 s they do not yet: epsilon 0).
WRAPPED = CENTRE[:3] + (1.2,)


def make(engine, **kw):
    kw.setdefault("hold_time", SHORT_HOLD)
    return gym.make(ENV_ID, engine=engine, **kw)


def rollout(env, seed, actions):
    """Observations and rewards of ``actions`` from a reset with ``seed``."""
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, r, terminated, truncated, _ = env.step(a)
        out.append((obs, r, terminated, truncated))
    return out


def random_actions(env, n, seed=0):
    env.action_space.seed(seed)
    return [env.action_space.sample() for _ in range(n)]


def same(a, b):
    return gym.utils.env_checker.data_equivalence(a, b, exact=True)


@pytest.mark.parametrize("engine", backends.ENGINES)
def test_gymnasiums_checker_passes(engine):
    env = make(engine, observe_object=True)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # any complaint of the checker fails the test...
            # ...but its advice to normalise Box actions: ours are the driver's percent and
            # metres (gymnasium.wrappers.RescaleAction maps them to [-1, 1])
            warnings.filterwarnings("ignore", message=".*symmetric and normalized space")
            check_env(env.unwrapped, skip_render_check=True)
    finally:
        env.close()


def test_the_registered_id_builds_the_environment_with_its_options():
    env = make("dart", reward="sparse")
    try:
        assert isinstance(env.unwrapped, EZGripperGraspEnv)
        assert env.unwrapped.engine == "dart" and env.unwrapped.reward_name == "sparse"
        assert "object" not in env.observation_space.spaces  # the object's pose: optional
    finally:
        env.close()


@pytest.mark.parametrize("engine", backends.ENGINES)
def test_a_seed_gives_the_same_episode_whatever_ran_before(engine):
    a, b = make(engine), make(engine)
    try:
        actions = random_actions(a, 12)
        first = rollout(a, 7, actions)
        rollout(b, 5, actions[:6])  # another episode, abandoned half way
        assert same(rollout(b, 7, actions), first)
        assert same(rollout(a, 7, actions), first)
        assert not same(rollout(a, 8, actions), first)  # another seed, another placement
    finally:
        a.close()
        b.close()


@pytest.mark.parametrize("engine", backends.ENGINES)
def test_a_seed_places_the_object_as_the_comparisons_trial(engine):
    env = make(engine, observe_object=True)
    try:
        scene = scene_for("soup_can", position_noise=0.01, yaw_noise=np.radians(15.0))
        for seed in (0, 3):
            obs, _ = env.reset(seed=seed)
            (x, y, _), _ = scene.placements(seed)[0]
            assert obs["object"][:2] == pytest.approx((x, y), abs=5e-4)  # settled 0.3 s
        positions = [tuple(env.reset()[0]["object"][:2]) for _ in range(2)]  # unseeded
        assert positions[0] != positions[1]
    finally:
        env.close()


@pytest.mark.parametrize("engine", backends.ENGINES)
def test_each_reward_on_a_held_and_a_missed_grasp(engine):
    """A policy that waits for its close holds the can (sparse 1, positive grasp quality at
    the lift); a
    policy that lifts with open fingers (sparse 0, grasp quality 0, a far lower shaped
    return) does not."""
    returns = {}
    for reward in ("sparse", "shaped", "grasp_quality"):
        env = make(engine, reward=reward).unwrapped
        try:
            returns[reward, "held"] = pol.run_episode(env, WRAPPED, 2)[:2]
            returns[reward, "missed"] = _lift_without_closing(env, 2)
        finally:
            env.close()
    assert returns["sparse", "held"] == (1.0, True)
    assert returns["sparse", "missed"] == (0.0, False)
    assert returns["grasp_quality", "held"][0] > 0.05
    assert returns["grasp_quality", "missed"][0] == 0.0
    assert returns["shaped", "held"][0] > 1.5  # a full lift and the success bonus
    assert returns["shaped", "missed"][0] < 0.2


def _lift_without_closing(env, seed):
    env.reset(seed=seed)
    total, done, info = 0.0, False, {}
    while not done:
        _, r, done, _, info = env.step(np.array([100.0, 100.0, 0.0, 0.0, 0.1]))
        total += r
    return total, info["held"]


def test_the_gantry_offsets_the_palm_and_the_lift_refuses_x():
    env = make("bullet").unwrapped
    try:
        env.reset(seed=0)
        for _ in range(10):
            env.step(np.array([100.0, 100.0, 0.02, -0.01, 0.0]))
        assert env.controller.mount.palm_offset() == pytest.approx((0.02, -0.01, 0.0), abs=1e-3)
    finally:
        env.close()
    lift = make("bullet", mount="lift").unwrapped
    try:
        lift.reset(seed=0)
        with pytest.raises(ValueError, match="offset along x must be 0"):
            lift.step(np.array([100.0, 100.0, 0.01, 0.0, 0.0]))
    finally:
        lift.close()


def test_malformed_actions_and_steps_past_the_end_are_clear_errors():
    env = make("dart", hold_time=0.0).unwrapped
    try:
        env.reset(seed=1)
        with pytest.raises(ValueError, match="5 finite numbers"):
            env.step(np.array([np.nan, 100.0, 0.0, 0.0, 0.0]))
        with pytest.raises(ValueError, match="5 finite numbers"):
            env.step(np.array([100.0, 100.0]))
        done = False
        while not done:
            _, _, done, _, info = env.step(np.array([100.0, 100.0, 0.0, 0.0, 0.0]))
        assert info["held"] is False
        with pytest.raises(RuntimeError, match="call reset"):
            env.step(np.array([100.0, 100.0, 0.0, 0.0, 0.0]))
    finally:
        env.close()
    with pytest.raises(ValueError, match="unknown reward"):
        EZGripperGraspEnv(reward="dense")


@pytest.mark.slow
def test_async_vector_env_runs_every_engine_as_the_single_envs_do():
    fns = [functools.partial(make, e) for e in backends.ENGINES]
    vec = gym.vector.AsyncVectorEnv(fns, context="spawn")
    try:
        singles = [make(e) for e in backends.ENGINES]
        actions = random_actions(singles[0], 8, seed=3)
        expect = [rollout(s, 11, actions) for s in singles]
        obs, _ = vec.reset(seed=[11] * len(fns))
        got = [obs]
        for a in actions:
            obs, r, term, trunc, _ = vec.step(np.stack([a] * len(fns)))
            got.append((obs, r))
        for k in range(len(singles)):
            for key in obs:
                assert np.array_equal(got[0][key][k], expect[k][0][key])
            for step, (o, r) in enumerate(got[1:], 1):
                e_obs, e_r = expect[k][step][:2]
                assert r[k] == e_r
                for key in o:
                    assert np.array_equal(o[key][k], e_obs[key])
        for s in singles:
            s.close()
    finally:
        vec.close()


@pytest.mark.parametrize("engine", backends.ENGINES)
def test_a_diverged_world_ends_the_episode_not_held_with_its_cause(engine):
    env = make(engine).unwrapped
    try:
        obs, _ = env.reset(seed=1)
        env.backend.set_object_pose("soup_can", (0.0, 0.0, 50.0))  # out of the world
        obs, r, terminated, truncated, info = env.step(np.array([0.0, 100.0, 0.0, 0.0, 0.0]))
        assert terminated and not truncated
        assert info["held"] is False and "diverged" in info["error"]
        assert env.observation_space.contains(obs)
        with pytest.raises(RuntimeError, match="call reset"):
            env.step(np.array([0.0, 100.0, 0.0, 0.0, 0.0]))
        env.reset(seed=1)  # and the next episode is a fresh world
        assert env.step(np.array([0.0, 100.0, 0.0, 0.0, 0.0]))[2] is False
    finally:
        env.close()
