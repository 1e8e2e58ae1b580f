#!/usr/bin/env python3
"""Stable-Baselines3 (PPO or SAC) on metaacl's stump BipedalWalker, ALP-GMM choosing the stumps.

    .venv/bin/python examples/python/sb3_curriculum.py --algo ppo --envs 8 --steps 200000
    .venv/bin/python examples/python/sb3_curriculum.py --algo sac --envs 1 --steps 5000   # seconds

The teacher lives in this process; each sub-env (a worker process with --envs > 1) is a TaskSlot
that runs the tasks the teacher chose and reports each episode's return (metaacl.gym). At the
end it prints what the teacher heard and the last GMM it fitted.
"""
import argparse

import gymnasium as gym
import numpy as np
from stable_baselines3 import PPO, SAC
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

import metaacl.envs  # noqa: F401  (registers metaacl/BipedalWalker-v0)
from metaacl import teachers
from metaacl.gym import CurriculumVecEnv, TaskSlot


def make_env():
    return Monitor(TaskSlot(gym.make("metaacl/BipedalWalker-v0")))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--algo", choices=["ppo", "sac"], default="ppo")
    parser.add_argument("--envs", type=int, default=8, help="sub-envs (worker processes if > 1)")
    parser.add_argument("--steps", type=int, default=200_000, help="env steps in all")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    space = metaacl.envs.BipedalWalker().task_space  # stump_height, stump_spacing
    teacher = teachers.AlpGmm(space["low"], space["high"], seed=args.seed,
                              reward_range=(-150, 350), fit_rate=50, bootstrap=50)
    vec = SubprocVecEnv if args.envs > 1 else DummyVecEnv
    venv = CurriculumVecEnv(vec([make_env] * args.envs), teacher)
    venv.seed(args.seed)
    algo = PPO if args.algo == "ppo" else SAC
    model = algo("MlpPolicy", venv, seed=args.seed, verbose=0)
    model.learn(total_timesteps=args.steps)
    returns = [r for env_returns in venv.env_method("get_episode_rewards") for r in env_returns]
    venv.close()
    print("episodes: %d, mean return of the last 20: %.1f, GMM fits: %d"
          % (len(returns), np.mean(returns[-20:]) if returns else float("nan"), len(teacher.fits)))


if __name__ == "__main__":
    main()
