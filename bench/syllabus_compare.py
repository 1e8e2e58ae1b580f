#!/usr/bin/env python3
"""The per-env-step cost of a curriculum's machinery: Syllabus against metaacl.gym, in one run.

Syllabus (PyPI `syllabus-rl` 0.7) keeps the curriculum in the main process, where a thread
(`CurriculumSyncWrapper`, made by `make_multiprocessing_curriculum`) answers the workers'
requests; each worker's env is wrapped in `GymnasiumSyncWrapper`, which at every reset takes its
next task from a shared task queue and at every episode's end puts an update (with a request
for a new task) on a shared update queue. metaacl keeps the teacher in the main process too:
`CurriculumVecEnv` calls it in sub-env order from what each step returned and writes each
sub-env's next task into its `TaskSlot` (SB3's `env_method`, one round trip per finished
episode).

One tiny env for all (`TinyEnv`: a 2-d task in [0, 1]^2, episodes of 20 + 180 * task[0] steps,
about 1 us a step on the 2-core machine), stepped with random actions through SB3's
`SubprocVecEnv` (start_method "fork": Syllabus's queues and lock segfault a worker started with
SB3's default "forkserver", or "spawn") or `DummyVecEnv`, with 1 and 8 sub-envs:
  base       the bare VecEnv, no curriculum (the env draws its own uniform task at reset)
  syllabus   Syllabus DomainRandomization over a BoxTaskSpace, multiprocessing sync,
             GymnasiumSyncWrapper's default buffer_size=1
  syllabus2  the same with buffer_size=2 (one extra task queued per env; Syllabus warns above 2)
  random     metaacl teachers.Random through metaacl.gym.CurriculumVecEnv + TaskSlot
  alpgmm     metaacl teachers.AlpGmm through the same (its GMM fits and ALP included; the
             teacher is warmed past its bootstrap first, outside the timing)
The variants run interleaved (round 1: every variant, round 2: every variant, ...); a variant's
cost per env step in a round is (its time - the baseline's time in that round) / env steps, and
the table gives the median over rounds, in wall time and in CPU time (the main process's, and
the main process's plus the workers' from /proc). `--ppo-steps N` also times SB3 PPO's learn()
on each; `--check` runs each curriculum twice with 8 sub-envs (and once with DummyVecEnv) and
compares the tasks each sub-env ran.

Needs Syllabus, so it runs in a venv that has it (not the project's .venv):
    /usr/bin/python3 -m venv /tmp/syllabus-venv
    /tmp/syllabus-venv/bin/pip install torch==2.13.0
    /tmp/syllabus-venv/bin/pip install syllabus-rl==0.7 gymnasium==1.4.0 \
        stable-baselines3==2.9.2 numpy==2.4.6 matplotlib scipy
    env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE PYTHONPATH=build/python \
        /tmp/syllabus-venv/bin/python bench/syllabus_compare.py --steps 40000 --rounds 5
(Syllabus 0.7 imports matplotlib and scipy without declaring them.)
"""
import argparse
import json
import os
import statistics
import sys
import time
import warnings

import gymnasium as gym
import numpy as np

LOW, HIGH = [0.0, 0.0], [1.0, 1.0]


class TinyEnv(gym.Env):
    """A 2-d task t in [0, 1]^2: episodes last 20 + round(180 * t[0]) steps; the observation is
    (t[0], t[1], fraction of the episode done); the reward 1/200 when the action (0 or 1) is
    t[1] > 0.5, else 0, so a return lies in [0, 1]. The task comes from reset(options={"task":
    t}), or from `task` set beforehand (Syllabus's change_task); with neither, reset draws one
    uniformly with the env's np_random."""

    metadata = {"render_modes": []}

    def __init__(self):
        self.observation_space = gym.spaces.Box(0.0, 1.0, (3,), np.float32)
        self.action_space = gym.spaces.Discrete(2)
        self.task = None          # the task of the next reset, when set from outside
        self._task = np.zeros(2)
        self._obs = np.zeros(3, np.float32)
        self._length = self._t = self._target = 0

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        if options is not None and options.get("task") is not None:
            task = np.asarray(options["task"], dtype=np.float64)
        elif self.task is not None:
            task = np.asarray(self.task, dtype=np.float64)
        else:
            task = self.np_random.uniform(LOW, HIGH)
        self._task = task
        self._length = 20 + int(round(180.0 * float(task[0])))
        self._target = int(task[1] > 0.5)
        self._t = 0
        self._obs[0], self._obs[1], self._obs[2] = task[0], task[1], 0.0
        return self._obs.copy(), {}

    def step(self, action):
        self._t += 1
        self._obs[2] = self._t / self._length
        reward = 0.005 if int(action) == self._target else 0.0
        return self._obs.copy(), reward, self._t >= self._length, False, {}


def env_step_us(steps):
    """The env's own cost: one TinyEnv, no wrapper, no vector env, random actions."""
    env = TinyEnv()
    env.reset(seed=0)
    actions = np.random.default_rng(0).integers(0, 2, size=steps)
    start = time.perf_counter()
    for a in actions:
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    return (time.perf_counter() - start) / steps * 1e6


# ---- the variants: each builds (venv, close) ----------------------------------------------

def _vec(kind, fns, start_method):
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv
    if kind == "dummy":
        return DummyVecEnv(fns)
    return SubprocVecEnv(fns, start_method=start_method)


def _make_base():
    return TinyEnv()


def build_base(n, vec, start_method, seed):
    venv = _vec(vec, [_make_base] * n, start_method)
    venv.seed(seed)
    return venv, venv.close, None


def build_syllabus(n, vec, start_method, seed, buffer_size):
    from gymnasium.spaces import Box
    from syllabus.core import GymnasiumSyncWrapper, TaskWrapper, make_multiprocessing_curriculum
    from syllabus.curricula import DomainRandomization
    from syllabus.task_space import BoxTaskSpace

    class TinyTaskWrapper(TaskWrapper):
        """Syllabus's task interface for TinyEnv: change_task sets the task of the next reset."""

        def change_task(self, new_task):
            self.task = new_task
            self.env.unwrapped.task = new_task

    task_space = BoxTaskSpace(Box(0.0, 1.0, (2,), np.float64))
    task_space.seed(seed)
    curriculum = make_multiprocessing_curriculum(DomainRandomization(task_space))
    components = curriculum.components

    def make():
        return GymnasiumSyncWrapper(TinyTaskWrapper(TinyEnv()), task_space, components,
                                    buffer_size=buffer_size)

    venv = _vec(vec, [make] * n, start_method)
    venv.seed(seed)

    def close():
        venv.close()
        curriculum.stop()   # joins the update thread, closes the queues, unlinks the shared list

    return venv, close, curriculum


def build_metaacl(n, vec, start_method, seed, teacher_name):
    from metaacl import teachers
    from metaacl.gym import CurriculumVecEnv, TaskSlot
    if teacher_name == "alpgmm":
        teacher = teachers.AlpGmm(LOW, HIGH, seed=seed, threads=1)
        rng = np.random.default_rng(seed)
        for _ in range(1000):   # past the bootstrap (250) and several fits, outside the timing
            task = teacher.sample()
            teacher.update(task, float(np.clip(task[0] + 0.1 * rng.standard_normal(), 0, 1)))
    else:
        teacher = teachers.Random(LOW, HIGH, seed=seed)

    def make():
        return TaskSlot(TinyEnv())

    inner = _vec(vec, [make] * n, start_method)
    inner.seed(seed)
    venv = CurriculumVecEnv(inner, teacher)
    return venv, venv.close, teacher


def build(variant, n, vec, start_method, seed):
    if variant == "base":
        return build_base(n, vec, start_method, seed)
    if variant == "syllabus":
        return build_syllabus(n, vec, start_method, seed, 1)
    if variant == "syllabus2":
        return build_syllabus(n, vec, start_method, seed, 2)
    if variant in ("random", "alpgmm"):
        return build_metaacl(n, vec, start_method, seed, variant)
    raise ValueError(variant)


# ---- timing --------------------------------------------------------------------------------

def _children():
    """The ids of this process's child processes (the VecEnv's workers), from /proc."""
    me, kids = str(os.getpid()), []
    for pid in os.listdir("/proc"):
        if pid.isdigit():
            try:
                with open("/proc/%s/stat" % pid) as f:
                    fields = f.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if fields[1] == me:
                kids.append(pid)
    return kids


def _cpu(pids):
    """User + system CPU seconds of processes `pids` so far (/proc/PID/stat, clock ticks)."""
    total = 0
    for pid in pids:
        try:
            with open("/proc/%s/stat" % pid) as f:
                fields = f.read().rsplit(")", 1)[1].split()
            total += int(fields[11]) + int(fields[12])
        except OSError:
            pass
    return total / os.sysconf("SC_CLK_TCK")


def time_stepping(variant, n, vec, start_method, steps, warmup, seed):
    """Wall seconds, main-process CPU seconds, and CPU seconds of the main process and the
    workers together, for `steps` env steps (steps // n VecEnv steps)."""
    venv, close, _ = build(variant, n, vec, start_method, seed)
    try:
        vsteps = max(1, steps // n)
        actions = np.random.default_rng(seed).integers(0, 2, size=(warmup + vsteps, n))
        venv.reset()
        for k in range(warmup):
            venv.step(actions[k])
        episodes = 0
        workers = _children()
        cpu0, wcpu0, t0 = time.process_time(), _cpu(workers), time.perf_counter()
        for k in range(warmup, warmup + vsteps):
            _, _, dones, _ = venv.step(actions[k])
            episodes += int(dones.sum())
        wall, cpu = time.perf_counter() - t0, time.process_time() - cpu0
        return wall, cpu, cpu + _cpu(workers) - wcpu0, vsteps * n, episodes
    finally:
        close()


def time_ppo(variant, n, vec, start_method, steps, seed):
    import torch
    from stable_baselines3 import PPO
    torch.set_num_threads(1)
    venv, close, _ = build(variant, n, vec, start_method, seed)
    try:
        model = PPO("MlpPolicy", venv, n_steps=max(64, 2048 // n), seed=seed, device="cpu",
                    verbose=0)
        t0 = time.perf_counter()
        model.learn(total_timesteps=steps)
        return time.perf_counter() - t0, model.num_timesteps
    finally:
        close()


def check_order(n, vec, start_method, seed, vsteps):
    """Which task each sub-env ran, episode by episode, under one variant's curriculum: for
    comparing two runs (or SubprocVecEnv against DummyVecEnv)."""
    out = {}
    for variant in ("syllabus", "random", "alpgmm"):
        venv, close, _ = build(variant, n, vec, start_method, seed)
        try:
            actions = np.random.default_rng(seed).integers(0, 2, size=(vsteps, n))
            venv.reset()
            record = [[] for _ in range(n)]
            for k in range(vsteps):
                _, _, dones, infos = venv.step(actions[k])
                for i in np.flatnonzero(dones):
                    key = "task" if variant == "syllabus" else "metaacl_task"
                    record[i].append([round(float(x), 12) for x in infos[i][key]])
            out[variant] = record
        finally:
            close()
    return out


def print_table(args, counts, variants, results):
    print("\n%s, %d env steps per timing, %d interleaved rounds, medians over rounds" % (
        "SubprocVecEnv(start_method=%r)" % args.start_method if args.vec == "subproc"
        else "DummyVecEnv", args.steps, args.rounds))
    print("| envs | variant | wall us/step | machinery, wall us/step (min .. max) | main CPU "
          "us/step | all-process CPU us/step | machinery, CPU us/step | episodes |")
    print("|---|---|---|---|---|---|---|---|")
    wall_cost, cpu_cost = {}, {}
    for n in counts:
        base = results[(n, "base")]
        for v in variants:
            rows = results[(n, v)]
            per = [w / s * 1e6 for w, _, _, s, _ in rows]
            diffs = [(w - b[0]) / s * 1e6 for (w, _, _, s, _), b in zip(rows, base)]
            cdiffs = [(t - b[2]) / s * 1e6 for (_, _, t, s, _), b in zip(rows, base)]
            wall_cost[(n, v)] = statistics.median(diffs)
            cpu_cost[(n, v)] = statistics.median(cdiffs)
            print("| %d | %s | %.1f | %s | %.1f | %.1f | %s | %d |" % (
                n, v, statistics.median(per),
                "-" if v == "base" else "%.1f (%.1f .. %.1f)" % (wall_cost[(n, v)], min(diffs),
                                                                max(diffs)),
                statistics.median(c / s * 1e6 for _, c, _, s, _ in rows),
                statistics.median(t / s * 1e6 for _, _, t, s, _ in rows),
                "-" if v == "base" else "%.1f" % cpu_cost[(n, v)],
                statistics.median(e for *_, e in rows)))
    for n in counts:
        for s in ("syllabus", "syllabus2"):
            for m in ("random", "alpgmm"):
                if (n, s) in wall_cost and (n, m) in wall_cost:
                    print("%d envs: %s / %s machinery cost: wall %s, CPU %s" % (
                        n, s, m, _ratio(wall_cost[(n, s)], wall_cost[(n, m)]),
                        _ratio(cpu_cost[(n, s)], cpu_cost[(n, m)])))


def _ratio(a, b):
    return "%.1f" % (a / b) if b > 0 else "n/a (metaacl's cost %.2f us is within noise)" % b


def load():
    return "%.2f %.2f %.2f" % os.getloadavg()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=40_000, help="env steps per timing")
    parser.add_argument("--warmup", type=int, default=200, help="VecEnv steps before timing")
    parser.add_argument("--rounds", type=int, default=5, help="interleaved repetitions")
    parser.add_argument("--envs", default="1,8", help="sub-env counts")
    parser.add_argument("--variants", default="base,syllabus,syllabus2,random,alpgmm")
    parser.add_argument("--vec", default="subproc", choices=["subproc", "dummy"])
    parser.add_argument("--start-method", default="fork",
                        help="SubprocVecEnv's (Syllabus's queues need fork; see the report)")
    parser.add_argument("--ppo-steps", type=int, default=0, help="also time PPO.learn (0: off)")
    parser.add_argument("--ppo-rounds", type=int, default=3)
    parser.add_argument("--check", action="store_true",
                        help="run each curriculum twice (8 envs) and compare tasks per sub-env")
    parser.add_argument("--json", help="write every measurement here")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    warnings.filterwarnings("ignore", category=UserWarning)

    counts = [int(x) for x in args.envs.split(",")]
    variants = args.variants.split(",")
    if variants[0] != "base":
        sys.exit("--variants must start with base (the baseline)")
    import metaacl
    import stable_baselines3
    import syllabus  # noqa: F401
    from importlib.metadata import version
    print("python %s, gymnasium %s, SB3 %s, numpy %s, syllabus-rl %s, metaacl %s" % (
        sys.version.split()[0], gym.__version__, stable_baselines3.__version__, np.__version__,
        version("syllabus-rl"), metaacl.__version__))
    print("OPENBLAS_CORETYPE=%r OPENBLAS_L2_SIZE=%r; %d CPUs; load %s" % (
        os.environ.get("OPENBLAS_CORETYPE"), os.environ.get("OPENBLAS_L2_SIZE"),
        os.cpu_count(), load()))
    record = {"args": vars(args), "rounds": [], "ppo": [], "load": [load()]}

    env_us = statistics.median(env_step_us(200_000) for _ in range(3))
    print("TinyEnv.step alone (one env, no wrapper, resets included): %.2f us/step" % env_us)
    record["env_step_us"] = env_us

    results = {(n, v): [] for n in counts for v in variants}
    for r in range(args.rounds):
        for n in counts:
            for v in variants:
                wall, cpu, total, steps, episodes = time_stepping(
                    v, n, args.vec, args.start_method, args.steps, args.warmup, args.seed + r)
                results[(n, v)].append((wall, cpu, total, steps, episodes))
                record["rounds"].append(dict(round=r, envs=n, variant=v, wall=wall, cpu=cpu,
                                             total_cpu=total, steps=steps, episodes=episodes,
                                             load=load()))
        print("round %d done, load %s" % (r + 1, load()), flush=True)
        record["load"].append(load())

    if args.rounds:
        print_table(args, counts, variants, results)

    if args.ppo_steps:
        ppo = {(n, v): [] for n in counts for v in variants}
        for r in range(args.ppo_rounds):
            for n in counts:
                for v in variants:
                    wall, done = time_ppo(v, n, args.vec, args.start_method, args.ppo_steps,
                                          args.seed + r)
                    ppo[(n, v)].append((wall, done))
                    record["ppo"].append(dict(round=r, envs=n, variant=v, wall=wall,
                                              steps=done, load=load()))
            print("PPO round %d done, load %s" % (r + 1, load()), flush=True)
        print("\nPPO.learn(%d steps), n_steps = 2048 / envs, median over %d rounds" % (
            args.ppo_steps, args.ppo_rounds))
        print("| envs | variant | us/step | minus base |")
        print("|---|---|---|---|")
        for n in counts:
            for v in variants:
                per = [w / s * 1e6 for w, s in ppo[(n, v)]]
                diffs = [(w - bw) / s * 1e6 for (w, s), (bw, _) in zip(ppo[(n, v)],
                                                                      ppo[(n, "base")])]
                print("| %d | %s | %.1f | %s |" % (n, v, statistics.median(per),
                                                  "-" if v == "base" else "%.1f" %
                                                  statistics.median(diffs)))

    if args.check:
        first = check_order(8, args.vec, args.start_method, args.seed, 3000)
        second = check_order(8, args.vec, args.start_method, args.seed, 3000)
        dummy = check_order(8, "dummy", args.start_method, args.seed, 3000)
        print("\nTasks per sub-env, 8 envs, 3000 VecEnv steps, same seeds:")
        for v in first:
            same_sets = sorted(map(tuple, sum(first[v], []))) == sorted(
                map(tuple, sum(second[v], [])))
            print("  %-9s run 1 == run 2: %s (same multiset of tasks: %s); SubprocVecEnv == "
                  "DummyVecEnv: %s" % (v, first[v] == second[v], same_sets, first[v] == dummy[v]))
        record["check"] = {"first": first, "second": second, "dummy": dummy}

    print("\nload at the end: %s" % load())
    if args.json:
        with open(args.json, "w") as f:
            json.dump(record, f)


if __name__ == "__main__":
    main()
