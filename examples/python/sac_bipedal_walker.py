#!/usr/bin/env python3
"""Your own agent, metaacl's teacher: a PyTorch SAC written here (the paper's SpinningUp v0.1
variant with a V network, docs/reference.md §6) learns the parametric BipedalWalker while
ALP-GMM chooses its stump tasks (stump_height, stump_spacing) from the episodes' returns.

    PYTHONPATH=build/python python3 examples/python/sac_bipedal_walker.py --steps 5000  # seconds
    PYTHONPATH=build/python python3 examples/python/sac_bipedal_walker.py               # 1M steps

Needs Debian's python3-torch (scripts/install-deps --bench).
"""
import argparse
import math
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before torch: idle OpenMP threads spin otherwise

import numpy as np  # noqa: E402
import torch  # noqa: E402
from torch import nn  # noqa: E402

import metaacl  # noqa: E402


def mlp(sizes, out_activation=None):
    layers = []
    for i in range(len(sizes) - 1):
        layers.append(nn.Linear(sizes[i], sizes[i + 1]))
        if i < len(sizes) - 2:
            layers.append(nn.ReLU())
    return nn.Sequential(*layers)


class Policy(nn.Module):
    """A tanh-squashed Gaussian; log σ in [-20, 2] as in the paper's SAC."""

    def __init__(self, obs, act, hidden):
        super().__init__()
        self.body = mlp([obs] + hidden)
        self.mu = nn.Linear(hidden[-1], act)
        self.log_std = nn.Linear(hidden[-1], act)

    def forward(self, o, deterministic=False):
        h = torch.relu(self.body(o))
        mu = self.mu(h)
        log_std = -20 + 0.5 * 22 * (torch.tanh(self.log_std(h)) + 1)
        u = mu if deterministic else mu + torch.randn_like(mu) * log_std.exp()
        log_p = (-0.5 * ((u - mu) / log_std.exp()) ** 2 - log_std - 0.5 * math.log(2 * math.pi)).sum(-1)
        log_p -= torch.log(torch.clamp(1 - torch.tanh(u) ** 2, 0, 1) + 1e-6).sum(-1)
        return torch.tanh(u), log_p


class Sac:
    def __init__(self, obs, act, hidden=(400, 300), lr=1e-3, alpha=0.005, gamma=0.99,
                 polyak=0.995, batch=1000, capacity=2_000_000, seed=0):
        torch.manual_seed(seed)
        hidden = list(hidden)
        self.pi = Policy(obs, act, hidden)
        self.q1, self.q2 = mlp([obs + act] + hidden + [1]), mlp([obs + act] + hidden + [1])
        self.v, self.v_targ = mlp([obs] + hidden + [1]), mlp([obs] + hidden + [1])
        self.v_targ.load_state_dict(self.v.state_dict())
        self.pi_opt = torch.optim.Adam(self.pi.parameters(), lr=lr)
        values = list(self.q1.parameters()) + list(self.q2.parameters()) + list(self.v.parameters())
        self.value_opt = torch.optim.Adam(values, lr=lr)
        self.alpha, self.gamma, self.polyak, self.batch = alpha, gamma, polyak, batch
        self.buffer = {k: np.zeros((capacity, n), np.float32)
                       for k, n in (("o", obs), ("a", act), ("r", 1), ("o2", obs), ("d", 1))}
        self.size, self.next, self.capacity = 0, 0, capacity
        self.rng = np.random.default_rng(seed)

    def act(self, o, deterministic=False):
        with torch.no_grad():
            return self.pi(torch.as_tensor(o).unsqueeze(0), deterministic)[0][0].numpy()

    def store(self, o, a, r, o2, d):
        for key, value in zip(("o", "a", "r", "o2", "d"), (o, a, r, o2, d)):
            self.buffer[key][self.next] = value
        self.next = (self.next + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def update(self):
        idx = self.rng.integers(0, self.size, min(self.batch, self.size))
        o, a, r, o2, d = (torch.as_tensor(self.buffer[k][idx]) for k in ("o", "a", "r", "o2", "d"))
        pi_a, log_p = self.pi(o)
        q1_pi = self.q1(torch.cat([o, pi_a], -1)).squeeze(-1)
        pi_loss = (self.alpha * log_p - q1_pi).mean()  # π's step first, with Q1 only
        self.pi_opt.zero_grad()
        pi_loss.backward()
        self.pi_opt.step()
        with torch.no_grad():
            q_backup = r.squeeze(-1) + self.gamma * (1 - d.squeeze(-1)) * self.v_targ(o2).squeeze(-1)
            pi_a, log_p = self.pi(o)
            q_pi = torch.min(self.q1(torch.cat([o, pi_a], -1)), self.q2(torch.cat([o, pi_a], -1)))
            v_backup = q_pi.squeeze(-1) - self.alpha * log_p
        oa = torch.cat([o, a], -1)
        value_loss = 0.5 * (((self.q1(oa).squeeze(-1) - q_backup) ** 2).mean()
                            + ((self.q2(oa).squeeze(-1) - q_backup) ** 2).mean()
                            + ((self.v(o).squeeze(-1) - v_backup) ** 2).mean())
        self.value_opt.zero_grad()
        value_loss.backward()
        self.value_opt.step()
        with torch.no_grad():
            for p, p_targ in zip(self.v.parameters(), self.v_targ.parameters()):
                p_targ.mul_(self.polyak).add_((1 - self.polyak) * p)


def run_episode(env, agent, task, seed, learn, random_actions=False):
    o, _ = env.reset(seed=seed, options={"task": task})
    total, length, done = 0.0, 0, False
    while not done:
        a = (np.random.uniform(-1, 1, env.action_space.shape).astype(np.float32) if random_actions
             else agent.act(o, deterministic=not learn))
        o2, r, terminated, truncated, _ = env.step(a)
        if learn:
            agent.store(o, a, r, o2, float(terminated))  # a time-limit cut is not terminal
        o, total, length, done = o2, total + r, length + 1, terminated or truncated
    return total, length


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1_000_000)
    parser.add_argument("--body", default="walker", choices=["walker", "short-walker"])
    parser.add_argument("--hidden", type=int, nargs="+", default=[400, 300])
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    torch.set_num_threads(1)
    env = metaacl.envs.BipedalWalker(body=args.body)
    space = env.task_space
    teacher = metaacl.teachers.AlpGmm(space["low"], space["high"], space["names"], seed=args.seed,
                                      reward_range=env.reward_range)
    agent = Sac(env.observation_space.shape[0], env.action_space.shape[0], args.hidden,
                batch=min(1000, max(64, args.steps // 20)), seed=args.seed)
    start_steps = min(10_000, args.steps // 5)
    steps, episodes, started = 0, 0, time.perf_counter()
    while steps < args.steps:
        task = teacher.sample()
        ret, length = run_episode(env, agent, list(task), args.seed * 10**6 + episodes, True,
                                  random_actions=steps < start_steps)
        teacher.update(task, ret)  # raw return: the teacher maps it from reward_range
        steps, episodes = steps + length, episodes + 1
        if steps >= start_steps:
            for _ in range(math.ceil(length / 10)):  # at the end of each episode
                agent.update()
        if episodes % 20 == 0:
            print("steps %d, episodes %d, last return %.1f, task (%.2f, %.2f), %.0f s"
                  % (steps, episodes, ret, task[0], task[1], time.perf_counter() - started))
    tests = [[h, s] for h in (0.0, 1.0, 2.0) for s in (1.0, 3.0, 5.0)]
    returns = [run_episode(env, agent, t, 4242 + i, False)[0] for i, t in enumerate(tests)]
    print("test returns on %d tasks: mean %.1f; %d above 230 (mastered); %d GMM fits"
          % (len(tests), float(np.mean(returns)), sum(r > 230 for r in returns), len(teacher.fits)))


if __name__ == "__main__":
    main()
