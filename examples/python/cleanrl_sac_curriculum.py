#!/usr/bin/env python3
"""CleanRL-style single-file SAC on metaacl's stump BipedalWalker, ALP-GMM choosing the stumps.

Modelled on CleanRL's sac_continuous_action.py (twin Q networks, Polyak-averaged target
networks, delayed policy updates, optional automatic entropy tuning, a numpy replay buffer), on
a gymnasium 1.x vector env of metaacl/BipedalWalker-v0 whose sub-envs are metaacl.gym.TaskSlot:
metaacl.gym.CurriculumVectorWrapper keeps an ALP-GMM teacher (metaacl.teachers.AlpGmm) in this
process, which picks the task (stump height, spacing) of every episode from the returns of the
earlier ones. Every --eval-every steps: the mean deterministic return on the first
--eval-tasks of the env's test_tasks and the paper's score on them (% above 230), printed and
written to --csv.

    .venv/bin/python examples/python/cleanrl_sac_curriculum.py --quick       # seconds
    .venv/bin/python examples/python/cleanrl_sac_curriculum.py --total-timesteps 3000 \
        --learning-starts 500 --eval-every 1000 --max-episode-steps 200 --fit-rate 10 \
        --bootstrap 10                             # --quick's run, with CleanRL's 256-unit nets
    .venv/bin/python examples/python/cleanrl_sac_curriculum.py               # 1M steps: hours

Seeded: the same --seed gives the same CSV, with SyncVectorEnv (--vector sync) as with
AsyncVectorEnv (metaacl.gym makes every teacher call in this process, in sub-env order).
"""
import argparse
import csv
import dataclasses
import os
import random
import time
from dataclasses import dataclass

import gymnasium as gym
import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F
import torch.optim as optim

import metaacl.envs
from metaacl import teachers
from metaacl.gym import RETURN_KEY, CurriculumVectorWrapper, TaskSlot, test_returns


def flag(default, help, **argparse_options):
    """A setting of Args: its default, its one-line help, other options for argparse."""
    return dataclasses.field(default=default, metadata=dict(help=help, **argparse_options))


@dataclass
class Args:
    seed: int = flag(1, "seed of the experiment")
    torch_threads: int = flag(1, "torch.set_num_threads (0: torch's default)")
    cuda: bool = flag(False, "use CUDA when torch has it")
    csv: str = flag("", "the evaluations' CSV (runs/cleanrl_sac_curriculum_seed<seed>.csv)")
    quick: bool = flag(False, "a run of seconds: 3000 steps, small nets, short episodes (QUICK)")

    # the environment and the teacher
    body: str = flag("walker", "the BipedalWalker's body: walker or short-walker")
    num_envs: int = flag(4, "sub-envs of the vector env")
    vector: str = flag("auto", "auto (async when num-envs > 1), sync or async",
                       choices=["auto", "sync", "async"])
    max_episode_steps: int = flag(0, "cut training episodes at N steps (0: the env's own 2000)")
    fit_rate: int = flag(50, "ALP-GMM: episodes between GMM fits")
    bootstrap: int = flag(50, "ALP-GMM: uniform episodes before the first fit")
    random_ratio: float = flag(0.1, "ALP-GMM: the share of uniform tasks after the bootstrap")

    # the algorithm
    total_timesteps: int = flag(1_000_000, "env steps in all (over the sub-envs)")
    buffer_size: int = flag(1_000_000, "the replay buffer's size")
    gamma: float = flag(0.99, "the discount factor")
    tau: float = flag(0.005, "target smoothing coefficient")
    batch_size: int = flag(256, "the minibatch size")
    learning_starts: int = flag(5000, "env steps of random actions before learning")
    policy_lr: float = flag(3e-4, "the policy's learning rate")
    q_lr: float = flag(1e-3, "the Q networks' learning rate")
    hidden: int = flag(256, "units of each of the two hidden layers")
    gradient_steps: int = flag(1, "gradient steps per vector step (CleanRL: 1)")
    policy_frequency: int = flag(2, "policy updates every N gradient steps (delayed, TD3-style)")
    target_network_frequency: int = flag(1, "target updates every N gradient steps")
    alpha: float = flag(0.2, "the entropy coefficient (the initial one with --autotune)")
    autotune: bool = flag(True, "tune the entropy coefficient automatically")

    # evaluation
    eval_every: int = flag(20_000, "env steps between evaluations")
    eval_tasks: int = flag(5, "evaluate on the first N of the env's test_tasks")


# --quick: a run of seconds (flags given beside it still win)
QUICK = dict(total_timesteps=3000, learning_starts=500, eval_every=1000, eval_tasks=3,
             max_episode_steps=200, fit_rate=10, bootstrap=10, hidden=64, batch_size=64)


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for field in dataclasses.fields(Args):
        name = "--" + field.name.replace("_", "-")
        extra = {key: value for key, value in field.metadata.items() if key != "help"}
        if field.type is bool:
            parser.add_argument(name, action=argparse.BooleanOptionalAction,
                                default=field.default, help=field.metadata["help"])
        else:
            parser.add_argument(name, type=field.type, default=field.default,
                                help=field.metadata["help"] + " (default %(default)s)", **extra)
    if parser.parse_known_args()[0].quick:  # its settings, below the flags given
        parser.set_defaults(**QUICK)
    args = Args(**vars(parser.parse_args()))
    if not args.csv:
        args.csv = os.path.join("runs", "cleanrl_sac_curriculum_seed%d.csv" % args.seed)
    return args


def make_env(body, max_episode_steps):
    def thunk():  # runs in the worker process with AsyncVectorEnv
        import metaacl.envs  # noqa: F401  (registers metaacl/BipedalWalker-v0 there)
        env = gym.make("metaacl/BipedalWalker-v0", body=body,
                       max_episode_steps=max_episode_steps or None)
        return TaskSlot(env)  # runs the teacher's task of each episode, reports its return

    return thunk


class SoftQNetwork(nn.Module):
    def __init__(self, obs_dim, act_dim, hidden):
        super().__init__()
        self.fc1 = nn.Linear(obs_dim + act_dim, hidden)
        self.fc2 = nn.Linear(hidden, hidden)
        self.fc3 = nn.Linear(hidden, 1)

    def forward(self, x, a):
        x = torch.cat([x, a], 1)
        x = F.relu(self.fc1(x))
        x = F.relu(self.fc2(x))
        return self.fc3(x)


LOG_STD_MAX = 2
LOG_STD_MIN = -5


class Actor(nn.Module):
    def __init__(self, obs_dim, action_space, hidden):
        super().__init__()
        act_dim = int(np.prod(action_space.shape))
        self.fc1 = nn.Linear(obs_dim, hidden)
        self.fc2 = nn.Linear(hidden, hidden)
        self.fc_mean = nn.Linear(hidden, act_dim)
        self.fc_logstd = nn.Linear(hidden, act_dim)
        # action rescaling
        self.register_buffer("action_scale", torch.tensor(
            (action_space.high - action_space.low) / 2.0, dtype=torch.float32))
        self.register_buffer("action_bias", torch.tensor(
            (action_space.high + action_space.low) / 2.0, dtype=torch.float32))

    def forward(self, x):
        x = F.relu(self.fc1(x))
        x = F.relu(self.fc2(x))
        mean = self.fc_mean(x)
        log_std = torch.tanh(self.fc_logstd(x))
        log_std = LOG_STD_MIN + 0.5 * (LOG_STD_MAX - LOG_STD_MIN) * (log_std + 1)  # in [min, max]
        return mean, log_std

    def get_action(self, x):
        mean, log_std = self(x)
        std = log_std.exp()
        normal = torch.distributions.Normal(mean, std)
        x_t = normal.rsample()  # reparameterization trick (mean + std * N(0,1))
        y_t = torch.tanh(x_t)
        action = y_t * self.action_scale + self.action_bias
        log_prob = normal.log_prob(x_t)
        # the tanh squashing's correction
        log_prob -= torch.log(self.action_scale * (1 - y_t.pow(2)) + 1e-6)
        log_prob = log_prob.sum(1, keepdim=True)
        mean = torch.tanh(mean) * self.action_scale + self.action_bias
        return action, log_prob, mean


class ReplayBuffer:
    """Transitions in numpy arrays, sampled uniformly with the buffer's own seeded Generator."""

    def __init__(self, size, obs_dim, act_dim, seed, device):
        self.size, self.pos, self.full, self.device = size, 0, False, device
        self.observations = np.zeros((size, obs_dim), dtype=np.float32)
        self.next_observations = np.zeros((size, obs_dim), dtype=np.float32)
        self.actions = np.zeros((size, act_dim), dtype=np.float32)
        self.rewards = np.zeros(size, dtype=np.float32)
        self.dones = np.zeros(size, dtype=np.float32)  # terminated (not truncated): no bootstrap
        self.rng = np.random.default_rng(seed)

    def __len__(self):
        return self.size if self.full else self.pos

    def add(self, obs, next_obs, action, reward, terminated):
        self.observations[self.pos] = obs
        self.next_observations[self.pos] = next_obs
        self.actions[self.pos] = action
        self.rewards[self.pos] = reward
        self.dones[self.pos] = float(terminated)
        self.pos = (self.pos + 1) % self.size
        self.full = self.full or self.pos == 0

    def sample(self, batch_size):
        idx = self.rng.integers(0, len(self), size=batch_size)
        as_tensor = lambda a: torch.as_tensor(a[idx], device=self.device)  # noqa: E731
        return (as_tensor(self.observations), as_tensor(self.actions), as_tensor(self.rewards),
                as_tensor(self.next_observations), as_tensor(self.dones))


def evaluate(actor, env, tasks, device):
    """The deterministic policy's return on each task (metaacl.gym.test_returns: one episode
    each, reset with seed i) and the paper's score, the % above 230: the number
    metaacl.gym.test_score(policy, env, tasks) gives, from the same episodes run once."""
    def policy(obs):
        with torch.no_grad():
            _, _, mean = actor.get_action(torch.as_tensor(obs, device=device).unsqueeze(0))
        return mean[0].cpu().numpy()

    returns = test_returns(policy, env, tasks)
    return returns, 100.0 * float(np.mean(returns > 230.0))


if __name__ == "__main__":
    args = parse_args()
    if args.torch_threads > 0:
        torch.set_num_threads(args.torch_threads)

    # seeding
    random.seed(args.seed)
    np.random.seed(args.seed)
    torch.manual_seed(args.seed)
    torch.backends.cudnn.deterministic = True
    device = torch.device("cuda" if args.cuda and torch.cuda.is_available() else "cpu")

    # env setup: TaskSlot sub-envs, the teacher in this process
    use_async = args.vector == "async" or (args.vector == "auto" and args.num_envs > 1)
    vector_env = gym.vector.AsyncVectorEnv if use_async else gym.vector.SyncVectorEnv
    space = metaacl.envs.BipedalWalker(args.body).task_space  # stump_height, stump_spacing
    teacher = teachers.AlpGmm(space["low"], space["high"], seed=args.seed,
                              reward_range=(-150, 350), fit_rate=args.fit_rate,
                              bootstrap=args.bootstrap, random_ratio=args.random_ratio)
    envs = CurriculumVectorWrapper(
        vector_env([make_env(args.body, args.max_episode_steps)] * args.num_envs,
                   autoreset_mode=gym.vector.AutoresetMode.NEXT_STEP),  # gymnasium 1.x's default
        teacher)
    assert isinstance(envs.single_action_space, gym.spaces.Box), "continuous actions only"
    envs.action_space.seed(args.seed)
    eval_env = metaacl.envs.BipedalWalker(args.body)  # whole episodes, reseeded by each test
    eval_tasks = eval_env.test_tasks[:args.eval_tasks]

    obs_dim = int(np.prod(envs.single_observation_space.shape))
    act_dim = int(np.prod(envs.single_action_space.shape))
    actor = Actor(obs_dim, envs.single_action_space, args.hidden).to(device)
    qf1 = SoftQNetwork(obs_dim, act_dim, args.hidden).to(device)
    qf2 = SoftQNetwork(obs_dim, act_dim, args.hidden).to(device)
    qf1_target = SoftQNetwork(obs_dim, act_dim, args.hidden).to(device)
    qf2_target = SoftQNetwork(obs_dim, act_dim, args.hidden).to(device)
    qf1_target.load_state_dict(qf1.state_dict())
    qf2_target.load_state_dict(qf2.state_dict())
    q_optimizer = optim.Adam(list(qf1.parameters()) + list(qf2.parameters()), lr=args.q_lr)
    actor_optimizer = optim.Adam(list(actor.parameters()), lr=args.policy_lr)

    # automatic entropy tuning
    if args.autotune:
        target_entropy = -float(act_dim)
        log_alpha = torch.zeros(1, requires_grad=True, device=device)
        with torch.no_grad():
            log_alpha.fill_(np.log(args.alpha))
        alpha = log_alpha.exp().item()
        a_optimizer = optim.Adam([log_alpha], lr=args.q_lr)
    else:
        alpha = args.alpha

    rb = ReplayBuffer(min(args.buffer_size, args.total_timesteps), obs_dim, act_dim,
                      args.seed, device)
    os.makedirs(os.path.dirname(os.path.abspath(args.csv)), exist_ok=True)
    csv_file = open(args.csv, "w", newline="")
    writer = csv.writer(csv_file)
    writer.writerow(["global_step", "episodes", "train_return_last20", "test_return", "test_score",
                     "teacher_fits", "alpha", "qf_loss", "actor_loss"])
    print("SAC on metaacl/BipedalWalker-v0 (%s), %d %s sub-envs, ALP-GMM teacher; CSV: %s"
          % (args.body, args.num_envs, "async" if use_async else "sync", args.csv))

    start_time = time.time()
    episode_returns = []
    qf_loss = actor_loss = torch.zeros(())
    updates = 0
    obs, _ = envs.reset(seed=args.seed)
    # gymnasium 1.x next-step autoreset: a sub-env whose episode ended resets at its next step(),
    # which ignores the action and returns the first observation of the new episode (reward 0).
    # That step's "transition" (terminal obs -> reset obs) is no transition: it is not stored.
    autoreset = np.zeros(args.num_envs, dtype=bool)
    global_step, next_eval = 0, args.eval_every
    while global_step < args.total_timesteps:
        # ALGO LOGIC: put action logic here
        if global_step < args.learning_starts:
            actions = envs.action_space.sample()
        else:
            with torch.no_grad():
                actions, _, _ = actor.get_action(torch.as_tensor(obs, dtype=torch.float32,
                                                                 device=device))
            actions = actions.cpu().numpy()

        # TRY NOT TO MODIFY: execute the game and log data.
        next_obs, rewards, terminations, truncations, infos = envs.step(actions)
        global_step += args.num_envs
        if RETURN_KEY in infos:  # the episodes that ended (what the teacher just heard)
            ended = np.flatnonzero(infos["_" + RETURN_KEY])
            episode_returns.extend(float(infos[RETURN_KEY][i]) for i in ended)

        # TRY NOT TO MODIFY: save data to the replay buffer. In next-step mode the step that
        # ends an episode returns its real last observation, so next_obs needs no fixing; a
        # truncated episode is stored as not done (its value is bootstrapped).
        for i in range(args.num_envs):
            if not autoreset[i]:
                rb.add(obs[i], next_obs[i], actions[i], rewards[i], terminations[i])
        autoreset = np.logical_or(terminations, truncations)

        # TRY NOT TO MODIFY: CRUCIAL step easy to overlook
        obs = next_obs

        # ALGO LOGIC: training.
        if global_step > args.learning_starts and len(rb) >= args.batch_size:
            for _ in range(args.gradient_steps):
                updates += 1
                b_obs, b_actions, b_rewards, b_next_obs, b_dones = rb.sample(args.batch_size)
                with torch.no_grad():
                    next_state_actions, next_state_log_pi, _ = actor.get_action(b_next_obs)
                    qf1_next_target = qf1_target(b_next_obs, next_state_actions)
                    qf2_next_target = qf2_target(b_next_obs, next_state_actions)
                    min_qf_next_target = (torch.min(qf1_next_target, qf2_next_target)
                                          - alpha * next_state_log_pi)
                    next_q_value = (b_rewards + (1 - b_dones) * args.gamma
                                    * min_qf_next_target.view(-1))

                qf1_a_values = qf1(b_obs, b_actions).view(-1)
                qf2_a_values = qf2(b_obs, b_actions).view(-1)
                qf1_loss = F.mse_loss(qf1_a_values, next_q_value)
                qf2_loss = F.mse_loss(qf2_a_values, next_q_value)
                qf_loss = qf1_loss + qf2_loss

                # optimize the model
                q_optimizer.zero_grad()
                qf_loss.backward()
                q_optimizer.step()

                if updates % args.policy_frequency == 0:  # TD3 Delayed update support
                    for _ in range(args.policy_frequency):  # compensate for the delay
                        pi, log_pi, _ = actor.get_action(b_obs)
                        qf1_pi = qf1(b_obs, pi)
                        qf2_pi = qf2(b_obs, pi)
                        min_qf_pi = torch.min(qf1_pi, qf2_pi)
                        actor_loss = ((alpha * log_pi) - min_qf_pi).mean()

                        actor_optimizer.zero_grad()
                        actor_loss.backward()
                        actor_optimizer.step()

                        if args.autotune:
                            with torch.no_grad():
                                _, log_pi, _ = actor.get_action(b_obs)
                            alpha_loss = (-log_alpha.exp() * (log_pi + target_entropy)).mean()

                            a_optimizer.zero_grad()
                            alpha_loss.backward()
                            a_optimizer.step()
                            alpha = log_alpha.exp().item()

                # update the target networks
                if updates % args.target_network_frequency == 0:
                    for net, target in ((qf1, qf1_target), (qf2, qf2_target)):
                        for param, target_param in zip(net.parameters(), target.parameters()):
                            target_param.data.copy_(args.tau * param.data
                                                    + (1 - args.tau) * target_param.data)

        # evaluation: the deterministic policy on the env's first test tasks
        if global_step >= next_eval or global_step >= args.total_timesteps:
            while next_eval <= global_step:
                next_eval += args.eval_every
            returns, score = evaluate(actor, eval_env, eval_tasks, device)
            last = episode_returns[-20:]
            train_return = float(np.mean(last)) if last else float("nan")
            writer.writerow([global_step, len(episode_returns), "%.4f" % train_return,
                             "%.4f" % float(np.mean(returns)), "%.1f" % score,
                             len(teacher.fits), "%.6f" % alpha, "%.6f" % qf_loss.item(),
                             "%.6f" % actor_loss.item()])
            csv_file.flush()
            print("global_step=%d: test return %.1f (mean of %d tasks), test score %.0f %%; "
                  "%d episodes (last 20: %.1f), %d GMM fits, alpha %.3f, SPS %d"
                  % (global_step, float(np.mean(returns)), len(eval_tasks), score,
                     len(episode_returns), train_return, len(teacher.fits), alpha,
                     int(global_step / (time.time() - start_time))))

    envs.close()
    csv_file.close()
    print("done: %d steps, %d episodes, %d GMM fits in %.1f s"
          % (global_step, len(episode_returns), len(teacher.fits), time.time() - start_time))
