#!/usr/bin/env python3
"""scikit-learn's side of build/bench/gmm_select: one ALP-GMM model selection.

For k = 2..10, fit sklearn.mixture.GaussianMixture(k) (full covariances, one k-means
initialisation with the same integer random state, no warm start, sklearn's defaults
otherwise: the published ALP-GMM's settings, docs/reference.md section 1.1) on one 250 x 3
window [x, y, ALP], and keep the lowest AIC. The nine estimators are built once and refitted,
as the published teacher does.

The window is the one bench/reference_window.hpp defines, built here from the same generator
(splitmix64, Box-Muller with one value per call) so that both sides fit the same points:
25 uniform exploration tasks with ALP 0, then 225 tasks cycling through three niches.

Prints one line, sklearn_gmm_select_ms=<median ms>; --verbose adds the chosen k (stderr).
"""
import argparse
import math
import sys
import time

import numpy as np
from sklearn.mixture import GaussianMixture

MASK = (1 << 64) - 1


class Generator:
    """splitmix64 and its doubles in [0, 1), as in reference_window.hpp."""

    def __init__(self, seed):
        self.state = seed & MASK

    def u64(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        return z ^ (z >> 31)

    def uniform(self):
        return (self.u64() >> 11) * 2.0 ** -53

    def normal(self):
        u1, u2 = self.uniform(), self.uniform()
        return math.sqrt(-2.0 * math.log(1.0 - u1)) * math.cos(2.0 * math.pi * u2)


def window(seed=12345, n=250):
    g = Generator(seed)
    niches = [(0.12, 0.10, 0.05), (0.30, 0.22, 0.02), (0.55, 0.15, 0.01)]
    points = [(g.uniform(), g.uniform(), 0.0) for _ in range(n // 10)]
    for i in range(n - n // 10):
        cx, cy, ca = niches[i % 3]
        x = min(max(cx + 0.04 * g.normal(), 0.0), 1.0)
        y = min(max(cy + 0.04 * g.normal(), 0.0), 1.0)
        points.append((x, y, abs(ca + 0.02 * g.normal())))
    return np.array(points)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reps", type=int, default=50)
    parser.add_argument("--warmup", type=int, default=3)
    parser.add_argument("--seed", type=int, default=42, help="GaussianMixture random_state")
    parser.add_argument("--verbose", action="store_true")
    args = parser.parse_args()

    points = window()
    ks = range(2, 11)
    models = [GaussianMixture(n_components=k, covariance_type="full", random_state=args.seed,
                              warm_start=False, n_init=1) for k in ks]

    def select():
        aics = [model.fit(points).aic(points) for model in models]
        return int(np.argmin(aics))

    for _ in range(args.warmup):
        select()
    times = []
    for _ in range(args.reps):
        start = time.perf_counter()
        best = select()
        times.append((time.perf_counter() - start) * 1e3)
    print("sklearn_gmm_select_ms=%.3f" % float(np.median(times)))
    if args.verbose:
        sys.stderr.write("chosen k = %d (median of %d repetitions)\n" % (ks[best], args.reps))


if __name__ == "__main__":
    main()
