#!/usr/bin/env python3
"""SAC updates of metaacl against an independent PyTorch implementation.

tests/sac_trace (C++) prints a small agent's weights and noise state, three updates on a fixed
batch, and the weights after them. This script rebuilds the agent from the first weights and
computes the same three updates the way Spinning Up's SAC (with a V network) does, with its own
code: separate policy and value losses, each with its own backward pass and Adam optimiser,
then the Polyak average. Losses and final weights must agree to float rounding. A wrong backup
(V instead of V_targ, max instead of min, +alpha log pi), a missing Q2 loss or a reversed Polyak
average each moves them far outside it.

    tests/sac_reference.py build/tests/sac_trace
"""
import json
import math
import subprocess
import sys

import torch

LOG_STD_MIN, LOG_STD_MAX = -20.0, 2.0


def linear_stack(params, prefix, count, x, activate_last=False, detach=False):
    for i in range(count):
        w, b = params[f"{prefix}.{i}.weight"], params[f"{prefix}.{i}.bias"]
        if detach:
            w, b = w.detach(), b.detach()
        x = torch.nn.functional.linear(x, w, b)
        if i + 1 < count or activate_last:
            x = torch.relu(x)
    return x


def policy(params, layers, obs, generator):
    """a~ = tanh(mu + sigma * xi) and log pi(a~|s), Spinning Up's squashed Gaussian."""
    features = linear_stack(params, "pi_trunk", layers, obs, activate_last=True)
    mu = linear_stack(params, "pi_mu", 1, features)
    log_std = torch.tanh(linear_stack(params, "pi_log_std", 1, features))
    log_std = LOG_STD_MIN + 0.5 * (LOG_STD_MAX - LOG_STD_MIN) * (log_std + 1)
    std = torch.exp(log_std)
    u = mu + torch.randn(mu.shape, generator=generator) * std
    log_gaussian = (-0.5 * (((u - mu) / (std + 1e-8)) ** 2 + 2 * log_std + math.log(2 * math.pi))).sum(1)
    # Spinning Up's clip_but_pass_gradient(1 - tanh(u)^2, 0, 1).
    one_minus = 1 - torch.tanh(u) ** 2
    clipped = one_minus + (one_minus.clamp(0, 1) - one_minus).detach()
    return torch.tanh(u), log_gaussian - torch.log(clipped + 1e-6).sum(1)


def main():
    trace = json.loads(subprocess.run([sys.argv[1]], capture_output=True, text=True, check=True).stdout)
    c, b = trace["config"], trace["batch"]
    layers = len(c["hidden_sizes"]) + 1  # Q and V: hidden layers and the output
    n, obs_size, act_size = len(b["rewards"]), c["observations"], c["actions"]
    initial = {name: values for name, values in trace["initial"]}
    final = {name: values for name, values in trace["final"]}
    shapes = {}
    for name, values in trace["initial"]:
        net, index, kind = name.rsplit(".", 2)
        shapes[name] = (len(values),)
    params = {}
    # Rebuild shapes from the layer sizes: pi trunk obs -> hidden..., heads hidden[-1] -> act.
    sizes = {"pi_trunk": [obs_size] + c["hidden_sizes"], "pi_mu": [c["hidden_sizes"][-1], act_size],
             "pi_log_std": [c["hidden_sizes"][-1], act_size]}
    for net in ("q1", "q2"):
        sizes[net] = [obs_size + act_size] + c["hidden_sizes"] + [1]
    for net in ("v", "v_target"):
        sizes[net] = [obs_size] + c["hidden_sizes"] + [1]
    for net, dims in sizes.items():
        for i in range(len(dims) - 1):
            params[f"{net}.{i}.weight"] = torch.tensor(initial[f"{net}.{i}.weight"]).reshape(dims[i + 1], dims[i])
            params[f"{net}.{i}.bias"] = torch.tensor(initial[f"{net}.{i}.bias"])
    for p in params.values():
        p.requires_grad_(True)
    policy_params = [p for k, p in params.items() if k.startswith("pi_")]
    value_params = [p for k, p in params.items() if k.split(".")[0] in ("q1", "q2", "v")]
    # metaacl's optimiser order: trunk, mu, log_std; q1, q2, v (each weight then bias, by layer).
    policy_opt = torch.optim.Adam(policy_params, lr=c["learning_rate"])
    value_opt = torch.optim.Adam(value_params, lr=c["learning_rate"])
    generator = torch.Generator()
    generator.set_state(torch.tensor(trace["noise_state"], dtype=torch.uint8))

    obs = torch.tensor(b["observations"]).reshape(n, obs_size)
    act = torch.tensor(b["actions"]).reshape(n, act_size)
    rew = torch.tensor(b["rewards"])
    obs2 = torch.tensor(b["next_observations"]).reshape(n, obs_size)
    done = torch.tensor(b["dones"])
    alpha, gamma, rho = c["alpha"], c["discount"], c["polyak"]
    failures = []
    for update, expected in enumerate(trace["losses"]):
        pi_action, log_pi = policy(params, layers - 1, obs, generator)
        q1 = linear_stack(params, "q1", layers, torch.cat([obs, act], 1)).squeeze(1)
        q2 = linear_stack(params, "q2", layers, torch.cat([obs, act], 1)).squeeze(1)
        v = linear_stack(params, "v", layers, obs).squeeze(1)
        q1_pi = linear_stack(params, "q1", layers, torch.cat([obs, pi_action], 1), detach=True).squeeze(1)
        q2_pi = linear_stack(params, "q2", layers, torch.cat([obs, pi_action], 1), detach=True).squeeze(1)
        with torch.no_grad():
            v_targ = linear_stack(params, "v_target", layers, obs2).squeeze(1)
            q_backup = rew + gamma * (1 - done) * v_targ
            v_backup = torch.min(q1_pi, q2_pi) - alpha * log_pi
        pi_loss = (alpha * log_pi - q1_pi).mean()
        q1_loss = 0.5 * ((q_backup - q1) ** 2).mean()
        q2_loss = 0.5 * ((q_backup - q2) ** 2).mean()
        v_loss = 0.5 * ((v_backup - v) ** 2).mean()
        policy_opt.zero_grad()
        pi_loss.backward(retain_graph=True)
        value_opt.zero_grad()
        (q1_loss + q2_loss + v_loss).backward()
        policy_opt.step()
        value_opt.step()
        with torch.no_grad():
            for i in range(layers):
                for kind in ("weight", "bias"):
                    target = params[f"v_target.{i}.{kind}"]
                    target.mul_(rho).add_((1 - rho) * params[f"v.{i}.{kind}"])
        for name, value in (("policy", pi_loss), ("q1", q1_loss), ("q2", q2_loss), ("value", v_loss)):
            ours, theirs = expected[name], value.item()
            if abs(ours - theirs) > 1e-4 * max(1.0, abs(theirs)):
                failures.append(f"update {update + 1}: {name} loss {ours} vs PyTorch {theirs}")
    for name, values in final.items():
        theirs = params[name].detach().reshape(-1)
        largest = (torch.tensor(values) - theirs).abs().max().item()
        # At initialisation log sigma is about -9: d/dmu of ((u - mu)/sigma)^2 is 0 in exact
        # arithmetic but rounding noise times 1/sigma^2 in floats, and Adam turns a gradient of
        # noise into a step of up to lr. The policy's weights agree to a third of one step; the
        # losses (which a wrong backup moves) and the value networks agree to float rounding.
        tolerance = c["learning_rate"] / 3 if name.startswith("pi_") else 1e-5
        if largest > tolerance:
            failures.append(f"{name} after 3 updates differs by {largest:.3g}")
    for failure in failures:
        print("FAIL", failure)
    print(f"SAC against PyTorch: {len(trace['losses'])} updates, {len(final)} tensors, "
          f"{len(failures)} differences")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
