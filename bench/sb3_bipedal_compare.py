#!/usr/bin/env python3
"""Our flat BipedalWalker against gymnasium's BipedalWalker-v3, under the agent the field knows.

Stable-Baselines3's SAC with rl-baselines3-zoo's tuned BipedalWalker-v3 hyperparameters
(rl_zoo3 2.9.2, hyperparams/sac.yml: lr 7.3e-4, buffer 300k, batch 256, ent_coef auto,
gamma 0.98, tau 0.02, train_freq 64, gradient_steps 64, learning_starts 10k, gSDE with
log_std_init -3, net_arch [400, 300], use_expln) trains on one of:
  --env gym      gymnasium's own BipedalWalker-v3 (Box2D from PyPI)
  --env metaacl  metaacl/BipedalWalker-v0, the paper's parametric walker, with task
                 [stump_height 0, stump_spacing 3]: flat ground, and still small stumps every
                 3.47 m (height max(0.05, N(0, 0.1)) terrain steps, as the paper's code draws)
Every --eval-every steps, 5 deterministic episodes on a separate env (seeds 1000..1004) give a row
`steps,mean_return,std_return,episodes,wall_s` of DIR/curve.csv. DIR also holds the model and its
replay buffer after each evaluation, so that a killed run goes on from its last evaluation with
the same command (not bit for bit: SB3 does not save its random streams).

    .venv/bin/pip install -r python/requirements-bench.txt -c python/constraints.txt
    OPENBLAS_CORETYPE= .venv/bin/python bench/sb3_bipedal_compare.py --env gym --steps 300000 --out results/zoo_gym
    .venv/bin/python bench/sb3_bipedal_compare.py --plot results/zoo_gym results/zoo_metaacl --png docs/images/zoo_bipedal.png
"""
import argparse
import csv
import os
import sys
import time

import numpy as np

ZOO_SAC = dict(learning_rate=7.3e-4, buffer_size=300_000, batch_size=256, ent_coef="auto",
               gamma=0.98, tau=0.02, train_freq=64, gradient_steps=64, learning_starts=10_000,
               use_sde=True)
ZOO_POLICY = dict(log_std_init=-3, net_arch=[400, 300], use_expln=True)


def make_env(kind):
    import gymnasium as gym
    if kind == "gym":
        return gym.make("BipedalWalker-v3")
    import metaacl.envs  # noqa: F401  (registers the ids)

    class FlatTrack(gym.Wrapper):
        """Every episode on the easiest track: stump height 0 (small stumps remain)."""

        def reset(self, *, seed=None, options=None):
            return self.env.reset(seed=seed, options={"task": [0.0, 3.0]})

    return FlatTrack(gym.make("metaacl/BipedalWalker-v0"))


def episode_return(model, env, seed, options=None):
    """The return of one deterministic episode of `model` on `env`."""
    obs, _ = env.reset(seed=seed, options=options)
    done, total = False, 0.0
    while not done:
        action, _ = model.predict(obs, deterministic=True)
        obs, reward, terminated, truncated, _ = env.step(action)
        total += float(reward)
        done = terminated or truncated
    return total


def evaluate(model, env, episodes=5):
    returns = [episode_return(model, env, 1000 + k) for k in range(episodes)]
    return float(np.mean(returns)), float(np.std(returns))


def train(args):
    import torch
    from stable_baselines3 import SAC
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.monitor import Monitor

    torch.set_num_threads(1)
    os.makedirs(args.out, exist_ok=True)
    curve_path = os.path.join(args.out, "curve.csv")
    model_path = os.path.join(args.out, "model.zip")
    buffer_path = os.path.join(args.out, "replay_buffer.pkl")
    env, eval_env = Monitor(make_env(args.env)), make_env(args.env)
    rows = []
    if os.path.exists(model_path) and os.path.exists(buffer_path) and os.path.exists(curve_path):
        model = SAC.load(model_path, env=env)
        model.load_replay_buffer(buffer_path)
        with open(curve_path) as f:
            rows = list(csv.DictReader(f))
        print("resuming at step %d" % model.num_timesteps, file=sys.stderr)
    else:
        model = SAC("MlpPolicy", env, seed=args.seed, policy_kwargs=ZOO_POLICY, verbose=0,
                    **ZOO_SAC)
    wall0 = float(rows[-1]["wall_s"]) if rows else 0.0
    # Monitor counts this process's episodes; the curve's column counts from the start. (Before
    # 2026-12-20 it added them to the last row's count, which overcounted after a resume.)
    episodes0 = int(rows[-1]["episodes"]) if rows else 0
    start = time.time()

    class Evaluate(BaseCallback):
        def _on_step(self):
            if self.num_timesteps % args.eval_every:
                return True
            mean, std = evaluate(self.model, eval_env)
            episodes = episodes0 + len(env.get_episode_rewards())
            rows.append(dict(steps=self.num_timesteps, mean_return="%.2f" % mean,
                             std_return="%.2f" % std, episodes=episodes,
                             wall_s="%.1f" % (wall0 + time.time() - start)))
            # The model and buffer first, then the curve: a kill between them repeats one interval.
            self.model.save(model_path + ".tmp.zip")
            self.model.save_replay_buffer(buffer_path + ".tmp.pkl")
            os.replace(model_path + ".tmp.zip", model_path)
            os.replace(buffer_path + ".tmp.pkl", buffer_path)
            with open(curve_path + ".tmp", "w", newline="") as f:
                writer = csv.DictWriter(f, ["steps", "mean_return", "std_return", "episodes",
                                            "wall_s"])
                writer.writeheader()
                writer.writerows(rows)
            os.replace(curve_path + ".tmp", curve_path)
            print("%s step %d: mean return %.1f ± %.1f (%.0f s)" % (
                args.env, self.num_timesteps, mean, std, wall0 + time.time() - start),
                file=sys.stderr, flush=True)
            return True

    remaining = args.steps - model.num_timesteps
    if remaining > 0:
        model.learn(total_timesteps=remaining, callback=Evaluate(), reset_num_timesteps=False)


def plot(args):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4))
    for folder in args.plot:
        with open(os.path.join(folder, "curve.csv")) as f:
            rows = list(csv.DictReader(f))
        steps = np.array([int(r["steps"]) for r in rows])
        mean = np.array([float(r["mean_return"]) for r in rows])
        std = np.array([float(r["std_return"]) for r in rows])
        ax.plot(steps, mean, label=os.path.basename(os.path.normpath(folder)))
        ax.fill_between(steps, mean - std, mean + std, alpha=0.2)
    ax.axhline(230, color="grey", lw=0.8, ls="--")
    ax.set_xlabel("env steps")
    ax.set_ylabel("deterministic test return (5 episodes)")
    ax.set_title("SB3 SAC, rl-zoo's BipedalWalker-v3 settings")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.png + ".tmp.png", dpi=110)
    os.replace(args.png + ".tmp.png", args.png)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", choices=["gym", "metaacl"])
    parser.add_argument("--steps", type=int, default=300_000)
    parser.add_argument("--eval-every", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--out", help="folder of the curve, model and replay buffer")
    parser.add_argument("--plot", nargs="+", metavar="DIR", help="draw these runs' curves")
    parser.add_argument("--png", default="docs/images/zoo_bipedal.png")
    args = parser.parse_args()
    if args.plot:
        return plot(args)
    if not args.env or not args.out:
        parser.error("--env and --out are needed to train (or --plot DIR... to draw)")
    train(args)


if __name__ == "__main__":
    main()
