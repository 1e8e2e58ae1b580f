"""The environments from Python: the toy student and the Box2D worlds' gymnasium-style API."""
import numpy as np
import pytest

import metaacl
from metaacl import envs


def test_toy_student_learns_from_its_start_cell_only():
    student = envs.Toy("v1", 0)  # learnable corner at (0, 0)
    assert student.train_episode(np.array([0.99, 0.99])) == 0.0  # locked
    rewards = [student.train_episode(np.array([0.01, 0.01])) for _ in range(80)]
    assert rewards[0] == pytest.approx(0.01) and rewards[-1] == pytest.approx(0.8)
    assert student.score() == pytest.approx(100 / 400)
    kc = student.kc()
    assert kc.shape == (400,) and kc.sum() == 80
    with pytest.raises(ValueError, match="student type 7"):
        envs.Toy("v1", 7)


def test_parkour_follows_gymnasiums_reset_and_step():
    env = envs.Parkour(body="climber", leg_scale=0.8)
    assert env.action_space.shape == (8,) and env.observation_space.shape == (34,)
    obs, info = env.reset(seed=4, options={"task": [4.0, 3.0]})
    assert obs.dtype == np.float32 and obs.shape == (34,)
    assert list(info["task"]) == [4.0, 3.0]
    rng = np.random.default_rng(0)
    total, steps, done = 0.0, 0, False
    while not done:
        obs, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, 8))
        total += reward
        steps += 1
        done = terminated or truncated
    assert steps <= env.max_episode_steps
    again = envs.Parkour(body="climber", leg_scale=0.8)
    again.reset(seed=4, options={"task": [4.0, 3.0]})
    rng = np.random.default_rng(0)
    replay = sum(again.step(rng.uniform(-1, 1, 8))[1] for _ in range(steps))
    assert replay == pytest.approx(total)  # same seed, task and actions: the same episode
    with pytest.raises(ValueError, match="gate_y"):
        env.reset(options={"task": [9.0, 3.0]})


def test_bipedal_walker_renders_rgb_and_refuses_bad_actions():
    env = envs.BipedalWalker(body="short-walker", render_mode="rgb_array")
    env.reset(seed=1, options={"task": [1.0, 2.0]})
    image = env.render()
    assert image.dtype == np.uint8 and image.ndim == 3 and image.shape[2] == 3
    assert image.shape[1] == 600 and image.std() > 5  # a picture, not a blank
    with pytest.raises(ValueError, match="takes 4"):
        env.step([0.0, 0.0])
    assert env.task_space["names"] == ["stump_height", "stump_spacing"]


def test_an_episode_is_truncated_at_the_time_limit_and_observations_keep_their_bounds():
    env = envs.Parkour(body="walker")  # its hull is not critical: lying still is no failure
    obs, _ = env.reset(seed=2, options={"task": [2.5, 6.0]})
    low, high = env.observation_space.low, env.observation_space.high
    steps, terminated, truncated = 0, False, False
    while not (terminated or truncated):
        assert np.all(obs >= low) and np.all(obs <= high)
        obs, reward, terminated, truncated, _ = env.step(np.zeros(4))  # standing still
        assert isinstance(reward, float)
        steps += 1
    assert truncated and not terminated and steps == env.max_episode_steps == 2000
    with pytest.raises(ValueError, match="after the episode ended .* call reset"):
        env.step(np.zeros(4))  # the episode is over: reset first


def test_the_package_says_its_version_and_lists_the_teachers():
    assert metaacl.__version__.count(".") == 2
    assert "again" in metaacl._metaacl.teacher_kinds()
