#!/usr/bin/env python3
"""SB3's SAC on metaacl's stump BipedalWalker with ALP-GMM choosing the stumps: the paper's test
curve (% of the 100 test tracks mastered, return > 230) at the steps one machine affords.

SAC takes rl-baselines3-zoo's BipedalWalker-v3 settings (the same as bench/sb3_bipedal_compare.py,
which checks them on the flat walker); the teacher is metaacl.teachers.AlpGmm with the paper's
defaults (fit_rate 250, bootstrap 250 episodes, random_ratio 0.1) over the task space
(stump_height, stump_spacing), hearing each episode's return through metaacl.gym.TaskSlot and
CurriculumVecEnv. Every --eval-every steps the deterministic policy runs the 100 test tracks of
the experiments (metaacl.envs.BipedalWalker().test_tasks); a row
`steps,mastered_percent,mean_return,episodes,gmm_fits,wall_s` goes to DIR/curve.csv. DIR also
holds the model, its replay buffer and the pickled teacher after each evaluation, so that a
killed run goes on from its last evaluation with the same command (SB3 does not save its random
streams: a resumed run is not bit for bit an uninterrupted one).

    .venv/bin/pip install -r python/requirements-bench.txt -c python/constraints.txt
    PYTHONPATH=build/python .venv/bin/python bench/sb3_stump_curve.py --steps 1000000 --out results/sb3_stump
    PYTHONPATH=build/python .venv/bin/python bench/sb3_stump_curve.py --plot results/sb3_stump --png docs/images/sb3_stump.png
"""
import argparse
import csv
import os
import pickle
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sb3_bipedal_compare import ZOO_POLICY, ZOO_SAC, episode_return  # noqa: E402  (one place)

FIELDS = ["steps", "mastered_percent", "mean_return", "episodes", "gmm_fits", "wall_s"]
MASTERED = 230.0  # the paper's threshold on a test track's return


def make_slot():
    import gymnasium as gym
    from stable_baselines3.common.monitor import Monitor

    import metaacl.envs  # noqa: F401  (registers metaacl/BipedalWalker-v0)
    from metaacl.gym import TaskSlot
    return Monitor(TaskSlot(gym.make("metaacl/BipedalWalker-v0")))


def test_curve_point(model, env, tasks):
    """% of `tasks` whose deterministic return exceeds 230, and the mean return."""
    returns = np.array([episode_return(model, env, 2000 + k, {"task": list(task)})
                        for k, task in enumerate(tasks)])
    return 100.0 * float(np.mean(returns > MASTERED)), float(np.mean(returns))


def replace_after(write, path, suffix=""):
    """write(temporary path), then rename it onto `path` (SB3 appends .zip/.pkl: `suffix`)."""
    temporary = path + ".tmp" + suffix
    write(temporary)
    os.replace(temporary, path)


def pickle_to(obj):
    def write(path):
        with open(path, "wb") as f:
            pickle.dump(obj, f)
    return write


def load_or_start(args, venv_factory):
    from stable_baselines3 import SAC

    from metaacl import envs, teachers
    paths = {name: os.path.join(args.out, name)
             for name in ("model.zip", "replay_buffer.pkl", "teacher.pkl", "curve.csv")}
    rows = []
    if all(os.path.exists(p) for p in paths.values()):
        with open(paths["teacher.pkl"], "rb") as f:
            teacher = pickle.load(f)
        venv = venv_factory(teacher)
        model = SAC.load(paths["model.zip"], env=venv)
        model.load_replay_buffer(paths["replay_buffer.pkl"])
        with open(paths["curve.csv"]) as f:
            rows = list(csv.DictReader(f))
        print("resuming at step %d" % model.num_timesteps, file=sys.stderr)
    else:
        space = envs.BipedalWalker().task_space
        teacher = teachers.AlpGmm(space["low"], space["high"], space["names"], seed=args.seed,
                                  reward_range=(-150, 350))
        venv = venv_factory(teacher)
        model = SAC("MlpPolicy", venv, seed=args.seed, policy_kwargs=ZOO_POLICY, verbose=0,
                    **ZOO_SAC)
    return model, venv, teacher, rows, paths


def train(args):
    import torch
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.vec_env import DummyVecEnv

    from metaacl import envs
    from metaacl.gym import CurriculumVecEnv

    torch.set_num_threads(1)
    os.makedirs(args.out, exist_ok=True)

    def venv_factory(teacher):
        venv = CurriculumVecEnv(DummyVecEnv([make_slot]), teacher)
        venv.seed(args.seed)
        return venv

    model, venv, teacher, rows, paths = load_or_start(args, venv_factory)
    eval_env = envs.BipedalWalker()
    tasks = eval_env.test_tasks[:args.tracks]
    wall0 = float(rows[-1]["wall_s"]) if rows else 0.0
    episodes0 = int(rows[-1]["episodes"]) if rows else 0  # this process's Monitor counts from 0
    start = time.time()

    def write_curve(path):
        with open(path, "w", newline="") as f:
            writer = csv.DictWriter(f, FIELDS)
            writer.writeheader()
            writer.writerows(rows)

    class Evaluate(BaseCallback):
        def _on_step(self):
            if self.num_timesteps % args.eval_every:
                return True
            mastered, mean = test_curve_point(self.model, eval_env, tasks)
            episodes = episodes0 + sum(len(r) for r in venv.env_method("get_episode_rewards"))
            rows.append(dict(steps=self.num_timesteps, mastered_percent="%.1f" % mastered,
                             mean_return="%.2f" % mean, episodes=episodes,
                             gmm_fits=len(teacher.fits),
                             wall_s="%.1f" % (wall0 + time.time() - start)))
            # Model, buffer and teacher first, then the curve: a kill between them repeats one
            # interval.
            replace_after(self.model.save, paths["model.zip"], ".zip")
            replace_after(self.model.save_replay_buffer, paths["replay_buffer.pkl"], ".pkl")
            replace_after(pickle_to(teacher), paths["teacher.pkl"])
            replace_after(write_curve, paths["curve.csv"])
            print("step %d: %.0f%% of the test tracks mastered, mean return %.1f, %d GMM fits "
                  "(%.0f s)" % (self.num_timesteps, mastered, mean, len(teacher.fits),
                                wall0 + time.time() - start), file=sys.stderr, flush=True)
            return True

    remaining = args.steps - model.num_timesteps
    if remaining > 0:
        model.learn(total_timesteps=remaining, callback=Evaluate(), reset_num_timesteps=False)
    venv.close()


def plot(args):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    with open(os.path.join(args.plot, "curve.csv")) as f:
        rows = list(csv.DictReader(f))
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot([int(r["steps"]) for r in rows], [float(r["mastered_percent"]) for r in rows],
            marker="o", label="SB3 SAC + ALP-GMM (metaacl)")
    ax.set_xlabel("env steps")
    ax.set_ylabel("% of the 100 test tracks with return > 230")
    ax.set_title("Stump BipedalWalker, default walker")
    ax.set_ylim(0, 100)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.png + ".tmp.png", dpi=110)
    os.replace(args.png + ".tmp.png", args.png)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1_000_000)
    parser.add_argument("--eval-every", type=int, default=50_000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--tracks", type=int, default=100,
                        help="test tracks per evaluation (fewer only to try the script)")
    parser.add_argument("--out", help="folder of the curve, model, replay buffer and teacher")
    parser.add_argument("--plot", metavar="DIR", help="draw this run's curve")
    parser.add_argument("--png", default="docs/images/sb3_stump.png")
    args = parser.parse_args()
    if args.plot:
        return plot(args)
    if not args.out:
        parser.error("--out is needed to train (or --plot DIR to draw)")
    if args.steps < 1 or args.eval_every < 1:
        parser.error("--steps and --eval-every must be >= 1")
    train(args)


if __name__ == "__main__":
    main()
