#!/usr/bin/env python3
"""Meta-ACL with Stable-Baselines3 SAC students on metaacl's stump BipedalWalker, at a small scale.

The paper's protocol (Portelas et al. 2021, section 3), every student an SB3 SAC:

1. A classroom of N students, each taught by ALP-GMM through metaacl.gym.CurriculumVecEnv, of
   two bodies ("walker" and "short-walker", so that students differ). At step K_pre each takes a
   KC pre-test (metaacl.gym.pretest_kc: its returns on a fixed KC task set, mapped to [0, 1]),
   at the end again; its score (metaacl.gym.test_score, the % of test tasks above 230) is taken
   every K_pre steps. metaacl.HistoryBuilder makes the history H of them.
2. M new students, each trained twice from the same seed (SAC's and the env's; the teachers
   draw their own tasks): taught by AGAIN (ALP-GMM until its pre-test at K_pre, where
   teacher.observe_kc(kc) makes it choose the earlier student of H with the best final KC sum
   among the nearest pre-test KC vectors, then that student's curriculum beside its own
   ALP-GMM), and by ALP-GMM alone. Prints each one's final score and AGAIN's choice, then a
   table.

    .venv/bin/python examples/python/sb3_meta_acl.py --quick   # 4 + 2 students, 3000 steps
    .venv/bin/python examples/python/sb3_meta_acl.py --tiny    # 3 + 1, 1200 steps (the test)
    .venv/bin/python examples/python/sb3_meta_acl.py           # 8 + 4 students, 20000 steps

At these budgets the students barely learn to walk: the run shows the plumbing of the protocol
(the pre-test, H, AGAIN's choice and switch), not the paper's gains, which need ~10^7 steps.
The ALP of so short runs is small, hence a classroom filter threshold (--lp-threshold) below the
paper's 0.2: H keeps only students with a Gaussian of ALP above it (and a score that did not
drop after K_pre), and AGAIN follows only such Gaussians.
"""
import argparse
import statistics
import time

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3 import SAC
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import DummyVecEnv

import metaacl
import metaacl.envs  # noqa: F401  (registers metaacl/BipedalWalker-v0)
from metaacl import teachers
from metaacl.gym import CurriculumVecEnv, TaskSlot, pretest_kc, test_returns

BODIES = ("walker", "short-walker")  # a student's type is its body's index
REWARD_RANGE = (-150.0, 350.0)       # the paper's BipedalWalker returns, for the teachers and KC
THRESHOLD = 230.0                    # a test task counts as mastered above this return


# The presets: a run of a few minutes, and the test's run (python/tests/test_examples.py).
QUICK = dict(classroom=4, students=2, steps=3000, pretest_at=1000, learning_starts=500,
             fit_rate=8, bootstrap=8, max_episode_steps=200, train_freq=2, batch_size=64)
TINY = dict(classroom=3, students=1, steps=1200, pretest_at=600, kc_tasks=3, test_tasks=2,
            learning_starts=300, fit_rate=5, bootstrap=5, train_freq=4, batch_size=64,
            max_episode_steps=200, lp_threshold=0.01)


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--classroom", type=int, default=8, help="classroom students making H")
    parser.add_argument("--students", type=int, default=4,
                        help="new students, each taught by AGAIN and by ALP-GMM")
    parser.add_argument("--steps", type=int, default=20000, help="env steps per student")
    parser.add_argument("--pretest-at", type=int, default=5000,
                        help="K_pre: the step of the KC pre-test (scores every K_pre steps)")
    parser.add_argument("--kc-tasks", type=int, default=10,
                        help="the KC set: the first N of the env's pretest_tasks")
    parser.add_argument("--test-tasks", type=int, default=5,
                        help="the score's tasks: the last N of the env's test_tasks")
    parser.add_argument("--max-episode-steps", type=int, default=400,
                        help="cut training episodes at N steps (more, shorter episodes for the "
                             "teacher at these budgets; 0: the env's own 2000); the KC pre-test "
                             "and the scores run whole episodes")
    parser.add_argument("--fit-rate", type=int, default=20, help="ALP-GMM: episodes per GMM fit")
    parser.add_argument("--bootstrap", type=int, default=20,
                        help="ALP-GMM: uniform episodes before the first fit")
    parser.add_argument("--lp-threshold", type=float, default=0.05,
                        help="H's classroom filter and AGAIN's niches: Gaussians of ALP above it")
    parser.add_argument("--knn", type=int, default=3, help="AGAIN: the nearest KC vectors")
    parser.add_argument("--net", type=int, nargs="+", default=[64, 64], help="SAC hidden layers")
    parser.add_argument("--learning-starts", type=int, default=1000,
                        help="SAC: random-action steps before the first update")
    parser.add_argument("--batch-size", type=int, default=128, help="SAC: minibatch size")
    parser.add_argument("--train-freq", type=int, default=1,
                        help="SAC: env steps per gradient step")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--threads", type=int, default=1, help="torch.set_num_threads")
    parser.add_argument("--save-history", metavar="PATH",
                        help="also write H as a database (for `metaacl history` or an "
                             "experiment file's history:)")
    parser.add_argument("--quick", action="store_true",
                        help="4 classroom students, 2 new ones, 3000 steps (a few minutes; "
                             "QUICK)")
    parser.add_argument("--tiny", action="store_true",
                        help="3 classroom students, 1 new one, 1200 steps, 3 KC tasks, 2 test "
                             "tasks (the test's run, well under a minute; TINY)")
    known = parser.parse_known_args()[0]
    for preset, settings in ((known.quick, QUICK), (known.tiny, TINY)):
        if preset:  # its settings, below the flags given beside it
            parser.set_defaults(**settings)
    args = parser.parse_args()
    if not 0 < args.pretest_at < args.steps:
        parser.error("--pretest-at must be in (0, --steps)")
    return args


def deterministic_policy(model):
    """obs -> action of the SAC actor's mean: model.predict(obs, deterministic=True)[0] without
    SB3's per-call checks (2.5x faster; the action space is [-1, 1], nothing to rescale)."""
    actor = model.actor

    def act(obs):
        with torch.no_grad():
            return actor(torch.as_tensor(obs).unsqueeze(0), deterministic=True)[0].numpy()

    return act


class Protocol(BaseCallback):
    """The student's side of the protocol during model.learn: its score every K_pre steps, and at
    K_pre its KC pre-test, which goes to the teacher when it awaits one (AGAIN)."""

    def __init__(self, teacher, test_env, kc_tasks, test_tasks, pretest_at):
        super().__init__()
        self.teacher, self.test_env = teacher, test_env
        self.kc_tasks, self.test_tasks, self.pretest_at = kc_tasks, test_tasks, pretest_at
        self.scores, self.last_returns = [], None
        self.kc_pre = None
        self.episodes = 0             # the episodes that ended (each one update of the teacher)
        self.tasks_at_pretest = None  # how many tasks the teacher had drawn at K_pre

    def evaluate(self):
        """The score on the test tasks (metaacl.gym.test_score, computed from the returns it
        would run: the same episodes, one run of them)."""
        self.last_returns = test_returns(deterministic_policy(self.model), self.test_env,
                                         self.test_tasks)
        self.scores.append(100.0 * float(np.mean(self.last_returns > THRESHOLD)))

    def _on_training_start(self):
        self.evaluate()  # the score at step 0

    def _on_step(self):
        step = self.num_timesteps  # one env: +1 per call
        self.episodes += int(np.sum(self.locals["dones"]))
        if step == self.pretest_at:
            self.kc_pre = pretest_kc(deterministic_policy(self.model), self.test_env,
                                     self.kc_tasks, reward_range=REWARD_RANGE)
            self.tasks_at_pretest = len(self.teacher.origins)
            if self.teacher.awaits_pretest:  # AGAIN: choose the earlier student now
                self.teacher.observe_kc(self.kc_pre)
        if step % self.pretest_at == 0:
            self.evaluate()
        return True


def train_student(teacher, body, seed, args, kc_tasks, test_tasks):
    """One SB3 SAC student taught by `teacher` for args.steps steps: a dict of what the protocol
    keeps of it."""
    start = time.perf_counter()
    limit = args.max_episode_steps or None  # gym.make adds a TimeLimit when given one

    def make_env():
        return TaskSlot(gym.make("metaacl/BipedalWalker-v0", body=body, max_episode_steps=limit))

    venv = CurriculumVecEnv(DummyVecEnv([make_env]), teacher)
    venv.seed(seed)
    model = SAC("MlpPolicy", venv, seed=seed, learning_starts=args.learning_starts,
                batch_size=args.batch_size, train_freq=args.train_freq, gradient_steps=1,
                buffer_size=args.steps, policy_kwargs=dict(net_arch=list(args.net)), verbose=0)
    test_env = metaacl.envs.BipedalWalker(body)
    protocol = Protocol(teacher, test_env, kc_tasks, test_tasks, args.pretest_at)
    model.learn(total_timesteps=args.steps, callback=protocol)
    if args.steps % args.pretest_at:
        protocol.evaluate()  # the final score
    final_kc = pretest_kc(deterministic_policy(model), test_env, kc_tasks,
                          reward_range=REWARD_RANGE)
    venv.close()
    return dict(kc_pre=protocol.kc_pre, kc_final=final_kc, scores=protocol.scores,
                final_score=protocol.scores[-1], mean_return=float(np.mean(protocol.last_returns)),
                episodes=protocol.episodes, tasks_at_pretest=protocol.tasks_at_pretest,
                fits=len(teacher.fits), seconds=time.perf_counter() - start)


def main():
    args = parse_args()
    torch.set_num_threads(args.threads)
    start = time.perf_counter()
    probe = metaacl.envs.BipedalWalker()
    space = probe.task_space  # stump_height, stump_spacing
    kc_tasks = probe.pretest_tasks[:args.kc_tasks]    # the same tasks, in the same order, for all
    test_tasks = probe.test_tasks[-args.test_tasks:]  # apart from the KC tasks
    alp_gmm = dict(reward_range=REWARD_RANGE, fit_rate=args.fit_rate, bootstrap=args.bootstrap)
    print("K_pre = %d of %d steps; KC: %d tasks, score: %d test tasks; SAC %s"
          % (args.pretest_at, args.steps, len(kc_tasks), len(test_tasks), args.net))

    # 1. The classroom: ALP-GMM students, their pre-test KC at K_pre, H.
    builder = metaacl.HistoryBuilder(pretest_at=args.pretest_at, lp_threshold=args.lp_threshold)
    classroom = []
    for i in range(args.classroom):
        body_index = i % len(BODIES)
        seed = args.seed * 1000 + i
        teacher = teachers.AlpGmm(space["low"], space["high"], seed=seed, **alp_gmm)
        run = train_student(teacher, BODIES[body_index], seed, args, kc_tasks, test_tasks)
        builder.add(teacher, run["kc_pre"], run["kc_final"], run["scores"],
                    student_type=body_index, final_step=args.steps)
        largest_alp = max((max(fit["mean_alps"]) for fit in teacher.fits), default=0.0)
        classroom.append(dict(run, body=BODIES[body_index], largest_alp=largest_alp))
        print("classroom %d (%s): score %.0f %%, KC sum %.2f at K_pre, %.2f at the end; "
              "%d episodes, %d GMM fits (largest ALP %.3f); %.0f s"
              % (i, BODIES[body_index], run["final_score"], run["kc_pre"].sum(),
                 run["kc_final"].sum(), run["episodes"], run["fits"], largest_alp,
                 run["seconds"]))
    history = builder.build()
    eligible = list(history.eligible_ids)
    print("H: %d students, %d kept by the classroom filter %s"
          % (len(history), len(eligible), eligible))
    if args.save_history:
        builder.save(args.save_history)
        print("H written to %s" % args.save_history)
    if not eligible:
        raise SystemExit("no classroom student passes the filter (no Gaussian of ALP above "
                         "--lp-threshold %g): lower it, or train longer" % args.lp_threshold)

    # 2. New students: AGAIN with H against ALP-GMM alone, from the same seed and body.
    results = []
    for j in range(args.students):
        body_index = j % len(BODIES)
        body, seed = BODIES[body_index], args.seed * 1000 + 500 + j
        again = teachers.Again(space["low"], space["high"], history=history, seed=seed,
                               knn=args.knn, **alp_gmm)
        assert again.awaits_pretest and again.choice["selected"] == -1
        run_again = train_student(again, body, seed, args, kc_tasks, test_tasks)
        choice = again.choice
        if again.awaits_pretest or choice is None or choice["selected"] < 0:
            raise SystemExit("AGAIN made no choice at K_pre: %r" % (choice,))
        after = np.asarray(again.origins)[run_again["tasks_at_pretest"]:]  # drawn after K_pre
        niche_share = float(np.mean(after == teachers.ORIGIN_NICHE)) if after.size else 0.0
        if not niche_share:
            print("warning: none of AGAIN's %d tasks after K_pre came from the chosen student's "
                  "curriculum" % after.size)
        baseline = teachers.AlpGmm(space["low"], space["high"], seed=seed, **alp_gmm)
        run_alp = train_student(baseline, body, seed, args, kc_tasks, test_tasks)
        results.append(dict(student=j, body=body, choice=choice, niche_share=niche_share,
                            again=run_again, alp=run_alp))
        print("new student %d (%s): AGAIN score %.0f %% (mean test return %.1f; chose classroom "
              "student %d of neighbours %s; %.0f %% of its %d tasks after K_pre from that "
              "student's curriculum), ALP-GMM score %.0f %% (mean test return %.1f)"
              % (j, body, run_again["final_score"], run_again["mean_return"],
                 choice["selected"], choice["neighbours"], 100 * niche_share, after.size,
                 run_alp["final_score"], run_alp["mean_return"]))

    # 3. The table.
    print()
    print("| student | body | teacher | AGAIN's choice | KC sum at K_pre | final KC sum "
          "| final score (%) | mean test return |")
    print("|---|---|---|---|---|---|---|---|")
    for i, run in enumerate(classroom):
        print("| classroom %d | %s | ALP-GMM | %s | %.2f | %.2f | %.0f | %.1f |"
              % (i, run["body"], "kept in H" if i in eligible else "filtered out",
                 run["kc_pre"].sum(), run["kc_final"].sum(), run["final_score"],
                 run["mean_return"]))
    for result in results:
        for name, key, chose in (("AGAIN", "again", "%d" % result["choice"]["selected"]),
                                 ("ALP-GMM", "alp", "-")):
            run = result[key]
            print("| new %d | %s | %s | %s | %.2f | %.2f | %.0f | %.1f |"
                  % (result["student"], result["body"], name, chose, run["kc_pre"].sum(),
                     run["kc_final"].sum(), run["final_score"], run["mean_return"]))
    for name, key in (("AGAIN", "again"), ("ALP-GMM", "alp")):
        returns = [result[key]["mean_return"] for result in results]
        spread = statistics.stdev(returns) if len(returns) > 1 else 0.0
        print("%-8s mean test return %.1f ± %.1f, score %.0f %% (%d new students)"
              % (name, statistics.mean(returns), spread,
                 statistics.mean(result[key]["final_score"] for result in results),
                 len(results)))
    print("%.0f s in all" % (time.perf_counter() - start))


if __name__ == "__main__":
    main()
