#!/usr/bin/env python3
"""TensorBoard for metaacl: a PPO agent on the toy env with ALP-GMM choosing its tasks, the
teacher logged by metaacl.tensorboard.TeacherLogger, and (with --experiment) an experiment folder
of `metaacl run` exported beside it.

    PYTHONPATH=build/python .venv/bin/python examples/python/tensorboard_demo.py --logdir runs/demo
    PYTHONPATH=build/python .venv/bin/python examples/python/tensorboard_demo.py \
        --logdir runs/demo --experiment results/quickstart --steps 2048     # seconds
    .venv/bin/tensorboard --logdir runs/demo

runs/demo/ppo_1 holds SB3's values and the teacher's (teacher/tasks_sampled, teacher/task_mean/x,
teacher/gaussians, teacher/alp_max, ...); runs/demo/experiment the experiment's learning curves,
final scores, task-sampling images and GMM fits. LOGDIR must be new or empty.
"""
import argparse
import sys
from pathlib import Path

import gymnasium as gym
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import DummyVecEnv

import metaacl.envs  # noqa: F401  (registers metaacl/Toy-v0)
from metaacl import teachers
from metaacl import tensorboard as metaacl_tensorboard
from metaacl.gym import CurriculumVecEnv, TaskSlot


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--logdir", required=True, help="TensorBoard folder (new or empty)")
    parser.add_argument("--experiment", help="also export this experiment folder")
    parser.add_argument("--steps", type=int, default=20_000, help="env steps (toy episodes)")
    parser.add_argument("--envs", type=int, default=4)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    logdir = Path(args.logdir)
    if logdir.exists() and any(logdir.iterdir()):
        sys.exit("%s is not empty: give a new folder" % logdir)

    if args.experiment:  # first, so that a bad folder is refused before training
        try:
            metaacl_tensorboard.write_experiment(args.experiment, logdir / "experiment",
                                                 quiet=False)
        except metaacl_tensorboard.ExportError as error:
            sys.exit("error: %s" % error)

    torch.set_num_threads(1)  # small networks: one thread is faster than several
    teacher = teachers.AlpGmm([0, 0], [1, 1], names=["x", "y"], seed=args.seed, fit_rate=100,
                              bootstrap=100)
    make = lambda: TaskSlot(gym.make("metaacl/Toy-v0"))  # noqa: E731
    venv = CurriculumVecEnv(DummyVecEnv([make] * args.envs), teacher)
    model = PPO("MlpPolicy", venv, n_steps=128, batch_size=128, seed=args.seed,
                tensorboard_log=str(logdir), verbose=0)
    model.learn(total_timesteps=args.steps, tb_log_name="ppo",
                callback=metaacl_tensorboard.TeacherLogger(venv, log_every=512))
    print("%d tasks sampled, %d GMM fits; now: tensorboard --logdir %s"
          % (len(teacher.origins), len(teacher.fits), logdir))


if __name__ == "__main__":
    main()
