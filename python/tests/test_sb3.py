"""Stable-Baselines3 trains on metaacl/BipedalWalker-v0 with ALP-GMM choosing the stumps: the
plumbing at tiny budgets (the returns the teacher hears are Monitor's, the tasks land in the env,
the pre-test KC of an SB3 policy reaches AGAIN)."""
import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
pytest.importorskip("stable_baselines3")

from stable_baselines3 import PPO, SAC  # noqa: E402
from stable_baselines3.common.monitor import Monitor  # noqa: E402
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv  # noqa: E402

import metaacl.envs  # noqa: E402,F401
from metaacl import teachers  # noqa: E402
from metaacl.gym import CurriculumVecEnv, TaskSlot, pretest_kc  # noqa: E402


class Heard:
    """ALP-GMM over the stump space, and what it heard."""

    def __init__(self, seed=1):
        space = metaacl.envs.BipedalWalker().task_space
        self.inner = teachers.AlpGmm(space["low"], space["high"], seed=seed,
                                     reward_range=(-150, 350), fit_rate=5, bootstrap=5)
        self.updates = []

    def sample(self):
        return self.inner.sample()

    def update(self, task, ret):
        self.updates.append((tuple(task), ret))
        self.inner.update(task, ret)


class Tasks(gym.Wrapper):
    """Keeps the task of every episode the env ran (read back with get_attr)."""

    def __init__(self, env):
        super().__init__(env)
        self.tasks_run = []

    def reset(self, *, seed=None, options=None):
        obs, info = self.env.reset(seed=seed, options=options)
        self.tasks_run.append(tuple(info["task"]))
        return obs, info


def make_env():
    return Monitor(TaskSlot(Tasks(gym.make("metaacl/BipedalWalker-v0"))))


def check_heard_what_ran(venv, heard):
    monitored = venv.env_method("get_episode_rewards")
    tasks_run = venv.get_attr("tasks_run")
    assert sum(map(len, monitored)) == len(heard.updates) > 0
    pairs = dict(heard.updates)
    for returns, tasks in zip(monitored, tasks_run):
        for ret, task in zip(returns, tasks):  # the last task may still be running
            assert pairs[task] == pytest.approx(ret, abs=1e-6)


def test_ppo_on_eight_subprocess_envs_with_alp_gmm():
    heard = Heard()
    venv = CurriculumVecEnv(SubprocVecEnv([make_env] * 8), heard)
    venv.seed(2)
    PPO("MlpPolicy", venv, n_steps=128, batch_size=256, n_epochs=1, seed=2,
        policy_kwargs=dict(net_arch=[32])).learn(total_timesteps=8 * 128 * 2)
    check_heard_what_ran(venv, heard)
    venv.close()
    assert len(heard.inner.fits) >= 1  # enough episodes for ALP-GMM to fit


def test_sac_on_one_env_with_alp_gmm_and_an_sb3_pretest_for_again():
    heard = Heard()
    venv = CurriculumVecEnv(DummyVecEnv([make_env]), heard)
    model = SAC("MlpPolicy", venv, learning_starts=200, batch_size=64, train_freq=8, seed=3,
                policy_kwargs=dict(net_arch=[32, 32])).learn(total_timesteps=1000)
    check_heard_what_ran(venv, heard)
    # The KC pre-test of this SB3 policy, on the experiments' BipedalWalker KC set.
    env = metaacl.envs.BipedalWalker()
    tasks = env.pretest_tasks[:2]
    kc = pretest_kc(lambda obs: model.predict(obs, deterministic=True)[0], env, tasks)
    assert kc.shape == (2,) and np.all((kc >= 0) & (kc <= 1))
    again = pretest_kc(lambda obs: model.predict(obs, deterministic=True)[0],
                       metaacl.envs.BipedalWalker(), tasks)
    assert np.array_equal(kc, again)  # deterministic policy, seeded episodes
