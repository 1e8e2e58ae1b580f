#!/usr/bin/env python3
"""The SAC update and action of the paper's students (SpinningUp v0.1 SAC with a V network,
(400, 300) MLPs, batch 1000, two Adam optimisers at 1e-3, alpha 0.005, gamma 0.99, polyak
0.995) in PyTorch, for a side-by-side timing with build/bench/sac_step. Written for this
project; the env is left out (a random 24-D observation), so the schedule figure is the
SAC-only cost: 1 / (act + update / 10).
"""
import argparse
import math
import time

import numpy as np
import torch
import torch.nn as nn

OBS, ACT, BATCH = 24, 4, 1000


def mlp(sizes, last_relu=False):
    layers = []
    for i in range(len(sizes) - 1):
        layers.append(nn.Linear(sizes[i], sizes[i + 1]))
        if i + 2 < len(sizes) or last_relu:
            layers.append(nn.ReLU())
    return nn.Sequential(*layers)


class Policy(nn.Module):
    def __init__(self):
        super().__init__()
        self.trunk = mlp([OBS, 400, 300], last_relu=True)
        self.mu = nn.Linear(300, ACT)
        self.log_std = nn.Linear(300, ACT)

    def forward(self, obs, deterministic=False):
        h = self.trunk(obs)
        mu = self.mu(h)
        log_std = -20 + 0.5 * 22 * (torch.tanh(self.log_std(h)) + 1)
        std = log_std.exp()
        pre = mu if deterministic else mu + torch.randn_like(mu) * std
        logp = (-0.5 * (((pre - mu) / (std + 1e-8)) ** 2 + 2 * log_std + math.log(2 * math.pi))).sum(1)
        a = torch.tanh(pre)
        one_minus = 1 - a ** 2
        clipped = one_minus + (one_minus.clamp(0, 1) - one_minus).detach()
        return a, logp - torch.log(clipped + 1e-6).sum(1)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    pi, q1, q2, v = Policy(), mlp([OBS + ACT, 400, 300, 1]), mlp([OBS + ACT, 400, 300, 1]), mlp([OBS, 400, 300, 1])
    v_targ = mlp([OBS, 400, 300, 1])
    v_targ.load_state_dict(v.state_dict())
    pi_opt = torch.optim.Adam(pi.parameters(), lr=1e-3)
    value_params = list(q1.parameters()) + list(q2.parameters()) + list(v.parameters())
    value_opt = torch.optim.Adam(value_params, lr=1e-3)
    size = 10000
    rng = np.random.default_rng(0)
    o = rng.standard_normal((size, OBS)).astype(np.float32)
    a = rng.uniform(-1, 1, (size, ACT)).astype(np.float32)
    r = rng.standard_normal(size).astype(np.float32)
    d = np.zeros(size, dtype=np.float32)

    def update():
        idx = rng.integers(0, size, BATCH)
        obs, act, rew, nxt, done = (torch.as_tensor(x[idx]) for x in (o, a, r, o, d))
        pi_a, logp = pi(obs)
        q1_v, q2_v, v_v = q1(torch.cat([obs, act], 1)).squeeze(1), q2(torch.cat([obs, act], 1)).squeeze(1), v(obs).squeeze(1)
        q1_pi = q1(torch.cat([obs, pi_a], 1)).squeeze(1)
        q2_pi = q2(torch.cat([obs, pi_a], 1)).squeeze(1)
        with torch.no_grad():
            v_t = v_targ(nxt).squeeze(1)
            q_backup = rew + 0.99 * (1 - done) * v_t
        v_backup = (torch.min(q1_pi, q2_pi) - 0.005 * logp).detach()
        pi_loss = (0.005 * logp - q1_pi).mean()
        value_loss = 0.5 * ((q_backup - q1_v) ** 2).mean() + 0.5 * ((q_backup - q2_v) ** 2).mean() + 0.5 * ((v_backup - v_v) ** 2).mean()
        pi_opt.zero_grad()
        pi_loss.backward(retain_graph=True)
        value_opt.zero_grad()
        value_loss.backward()
        pi_opt.step()
        value_opt.step()
        with torch.no_grad():
            for p, pt in zip(v.parameters(), v_targ.parameters()):
                pt.mul_(0.995).add_(p, alpha=0.005)

    for _ in range(3):
        update()
    n = 30
    start = time.perf_counter()
    for _ in range(n):
        update()
    update_ms = (time.perf_counter() - start) * 1000 / n

    obs1 = torch.as_tensor(o[:1])
    n_act = 5000
    start = time.perf_counter()
    with torch.no_grad():
        for i in range(n_act):
            pi(obs1)[0].numpy()
    act_us = (time.perf_counter() - start) * 1e6 / n_act
    print(f"pytorch_update_ms={update_ms:.2f}")
    print(f"pytorch_act_us={act_us:.1f}")
    print(f"pytorch_sac_only_steps_per_s={1 / (act_us * 1e-6 + update_ms * 1e-3 / 10):.0f}")


if __name__ == "__main__":
    main()
