#!/usr/bin/env python3
"""The paper's toy experiment from Python: a classroom of ALP-GMM students trained in a Python
loop makes the history H (HistoryBuilder); new students are then taught by AGAIN-R, which
pre-trains, selects an earlier student from their KC pre-test and follows its curriculum, and,
for comparison, by ALP-GMM alone. Prints the final % of cells mastered of both.

    PYTHONPATH=build/python python3 examples/python/again_toy.py            # the paper's scale
    PYTHONPATH=build/python python3 examples/python/again_toy.py --quick    # in a few seconds
"""
import argparse
import statistics
import time

import metaacl
from metaacl import envs, teachers


def train(teacher, student, episodes, pretest_at=None, on_pretest=None, every=None):
    """The training loop; returns the scores at each `every` episodes."""
    scores = [student.score()]
    for episode in range(1, episodes + 1):
        task = teacher.sample()
        teacher.update(task, student.train_episode(task))
        if episode == pretest_at and on_pretest is not None:
            on_pretest(student.kc())
        if every and episode % every == 0:
            scores.append(student.score())
    return scores


def build_history(classroom, episodes, pretest_at, seed):
    builder = metaacl.HistoryBuilder(pretest_at=pretest_at)
    for i in range(classroom):
        student_type = (seed * 7919 + i) % 4  # the v1 types, spread over the classroom
        teacher = teachers.AlpGmm([0, 0], [1, 1], seed=seed * 100000 + i)
        student = envs.Toy("v1", student_type)
        kc_at_pretest = []
        scores = train(teacher, student, episodes, pretest_at, kc_at_pretest.append, pretest_at)
        builder.add(teacher, kc_at_pretest[0], student.kc(), scores, student_type=student_type,
                    final_step=episodes)
    return builder.build()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--classroom", type=int, default=128)
    parser.add_argument("--students", type=int, default=48)
    parser.add_argument("--episodes", type=int, default=200000)
    parser.add_argument("--pretest-at", type=int, default=20000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--quick", action="store_true",
                        help="16 classroom students, 6 new ones, 60000 episodes")
    args = parser.parse_args()
    if args.quick:
        args.classroom, args.students, args.episodes = 16, 6, 60000
    start = time.perf_counter()
    history = build_history(args.classroom, args.episodes, args.pretest_at, args.seed)
    print("classroom: %d students, %d kept by the filter (%.0f s)"
          % (len(history), len(history.eligible_ids), time.perf_counter() - start))

    results = {"AGAIN-R": [], "ALP-GMM": []}
    for i in range(args.students):
        student_type = i % 4
        seed = 10**6 + i
        again = teachers.Again([0, 0], [1, 1], history=history, seed=seed, random_ratio_low=0.02)
        student = envs.Toy("v1", student_type)
        train(again, student, args.episodes, args.pretest_at, again.observe_kc)
        results["AGAIN-R"].append(student.score())
        baseline = envs.Toy("v1", student_type)
        train(teachers.AlpGmm([0, 0], [1, 1], seed=seed), baseline, args.episodes)
        results["ALP-GMM"].append(baseline.score())
        print("student %d (type %d): AGAIN-R %.1f (followed classroom student %d), ALP-GMM %.1f"
              % (i, student_type, results["AGAIN-R"][-1], again.choice["selected"],
                 results["ALP-GMM"][-1]))
    for name, scores in results.items():
        spread = statistics.stdev(scores) if len(scores) > 1 else 0.0
        print("%-8s %.1f ± %.1f %% of cells mastered (%d students)"
              % (name, statistics.mean(scores), spread, len(scores)))
    print("%.0f s in all" % (time.perf_counter() - start))


if __name__ == "__main__":
    main()
