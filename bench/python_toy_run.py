#!/usr/bin/env python3
"""The toy ALP-GMM run driven from Python through metaacl's bindings, side by side in one run
with build/bench/toy_run (the same run in C++) and bench/reference/toy_alp_gmm.py (the
reference algorithm with scikit-learn, where python3-sklearn is installed).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_toy_run.py [--episodes 200000]
        [--reference-episodes N] [--seed 1]

Prints key=value lines: python_run_s, cpp_run_s, sklearn_run_s (scaled to --episodes when the
reference ran fewer), the ratios, and the per-call overhead of sample + update in µs (a Random
teacher, whose own work is a few ns, so the time is the bindings').
"""
import argparse
import os
import re
import subprocess
import sys
import time

import metaacl

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def python_run(episodes, seed):
    seeds = metaacl.train_seeds(seed)
    teacher = metaacl.teachers.AlpGmm([0, 0], [1, 1], seed=seeds["teacher_seed"])
    student = metaacl.envs.Toy("v1", seeds["student_type"])
    start = time.perf_counter()
    for _ in range(episodes):
        task = teacher.sample()
        teacher.update(task, student.train_episode(task))
    return time.perf_counter() - start, student.score()


def call_overhead_us(calls=200000):
    teacher = metaacl.teachers.Random([0, 0], [1, 1], seed=1)
    start = time.perf_counter()
    for _ in range(calls):
        teacher.update(teacher.sample(), 0.5)
    return (time.perf_counter() - start) / calls * 1e6


def value(output, key):
    match = re.search(r"%s=([0-9.eE+-]+)" % key, output)
    return float(match.group(1)) if match else None


def cpp_run(episodes):
    program = os.path.join(ROOT, "build", "bench", "toy_run")
    if not os.path.exists(program):
        return None
    out = subprocess.run([program, "--seeds", "1", "--episodes", str(episodes), "--threads", "1"],
                         capture_output=True, text=True, check=True).stdout
    return value(out, "toy_run_s")


def sklearn_run(episodes, seed):
    script = os.path.join(HERE, "reference", "toy_alp_gmm.py")
    result = subprocess.run([sys.executable, script, "--seed", str(seed), "--episodes",
                             str(episodes)], capture_output=True, text=True)
    if result.returncode != 0:
        return None
    return value(result.stdout, "seconds")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=200000)
    parser.add_argument("--reference-episodes", type=int, default=None,
                        help="episodes of the scikit-learn run (default: --episodes)")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    forced = [v for v in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE") if v in os.environ]
    if forced:
        print("warning: %s set: OpenBLAS is forced to those kernels; unset them to measure what "
              "a user's machine does" % ", ".join(forced), file=sys.stderr)
    else:
        print("openblas: OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE unset", file=sys.stderr)

    python_s, score = python_run(args.episodes, args.seed)
    print("python_run_s=%.3f" % python_s)
    print("python_final_score=%.2f" % score)
    cpp_s = cpp_run(args.episodes)
    if cpp_s is not None:
        print("cpp_run_s=%.3f" % cpp_s)
        print("ratio_python_vs_cpp=%.2fx" % (python_s / cpp_s))
    print("sample_update_overhead_us=%.2f" % call_overhead_us())
    reference = args.reference_episodes or args.episodes
    sklearn_s = sklearn_run(reference, args.seed)
    if sklearn_s is None:
        print("(no scikit-learn side: scripts/install-deps --bench)", file=sys.stderr)
        return
    scaled = sklearn_s * args.episodes / reference
    print("sklearn_run_s=%.1f%s" % (scaled, "" if reference == args.episodes else
                                    " (scaled from %d episodes)" % reference))
    print("ratio_sklearn_vs_python=%.0fx" % (scaled / python_s))


if __name__ == "__main__":
    main()
