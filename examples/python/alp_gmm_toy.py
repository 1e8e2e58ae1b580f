#!/usr/bin/env python3
"""ALP-GMM teaching the toy student from a Python loop: the same run as
`build/metaacl train --teacher alp-gmm --seed SEED`, whose progress.csv this reproduces exactly.

    PYTHONPATH=build/python python3 examples/python/alp_gmm_toy.py [--episodes 200000] [--seed 0]
"""
import argparse
import time

import metaacl


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=200000)
    parser.add_argument("--eval-every", type=int, default=10000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    seeds = metaacl.train_seeds(args.seed)  # what `metaacl train --seed` derives
    teacher = metaacl.teachers.AlpGmm(low=[0, 0], high=[1, 1], names=["x", "y"],
                                      seed=seeds["teacher_seed"])
    student = metaacl.envs.Toy("v1", seeds["student_type"])
    start = time.perf_counter()
    print("episode,score")
    print("0,%s" % student.score())
    for episode in range(1, args.episodes + 1):
        task = teacher.sample()
        teacher.update(task, student.train_episode(task))
        if episode % args.eval_every == 0 or episode == args.episodes:
            print("%d,%s" % (episode, student.score()))
    print("# student type %d, %d GMM fits, %.2f s" % (seeds["student_type"], len(teacher.fits),
                                                     time.perf_counter() - start))


if __name__ == "__main__":
    main()
