#!/usr/bin/env python3
"""A small Python re-statement of the reference ALP-GMM toy run (docs/reference.md §1-§2), with
scikit-learn's GaussianMixture and scipy's cKDTree, for side-by-side checks of metaacl's
scores and speed. Not the authors' code: written from the facts in docs/reference.md.

    /usr/bin/python3 bench/reference/toy_alp_gmm.py --seed 1 [--episodes 200000] [--random-teacher]
prints one line: seed, student type, final score (% cells mastered), seconds.
"""
import argparse
import time

import numpy as np
from scipy.spatial import cKDTree
from sklearn.mixture import GaussianMixture


class ToyEnvV1:
    def __init__(self, rot):
        self.rot = rot
        self.comp = np.zeros((20, 20), dtype=int)

    def cell(self, p):
        p = np.array(p, dtype=np.float64)
        p[p == 0.0] = 1e-6
        p[p == 1.0] = 1 - 1e-6
        x, y = p
        for _ in range(self.rot):
            x, y = 1.0 - y, x
        x, y = np.float32(x), np.float32(y)
        edges = np.arange(0, 1 + 1 / 20, 1 / 20)
        i = min(np.searchsorted(edges, x, side='right') - 1, 19)
        j = min(np.searchsorted(edges, y, side='right') - 1, 19)
        return i, j

    def episode(self, p):
        i, j = self.cell(p)
        unlocked = (i, j) == (0, 0)
        if not unlocked:
            for ni, nj in ((i - 1, j), (i, j - 1), (i - 1, j - 1)):
                ni, nj = max(ni, 0), max(nj, 0)
                if (ni, nj) != (i, j) and self.comp[ni, nj] >= 75:
                    unlocked = True
        if unlocked:
            self.comp[i, j] = min(self.comp[i, j] + 1, 100)
        return self.comp[i, j] / 100.0

    def score(self):
        return 100.0 * np.sum(self.comp > 75) / 400.0


class AlpGmm:
    def __init__(self, seed, rnd=0.1, fit_rate=250):
        self.rs = np.random.RandomState(seed)
        self.box_rs = np.random.RandomState(seed + 1)
        self.rnd, self.fit_rate = rnd, fit_rate
        self.gmms = [GaussianMixture(n_components=k, covariance_type='full', random_state=seed) for k in range(2, 11)]
        self.tasks, self.rewards, self.tasks_alps = [], [], []
        self.tree, self.tree_n = None, 0
        self.gmm = None

    def alp(self, task, reward):
        n = len(self.tasks)
        if n <= 5:
            return 0.0
        # exact nearest earlier task: a tree over the first tree_n points plus a linear scan of the rest
        best_d, best_r = np.inf, 0.0
        if self.tree is not None:
            d, idx = self.tree.query(task)
            best_d, best_r = d, self.rewards[idx]
        rest = np.array(self.tasks[self.tree_n:])
        if len(rest):
            ds = np.sqrt(((rest - task) ** 2).sum(axis=1))
            j = int(np.argmin(ds))
            if ds[j] < best_d:
                best_d, best_r = ds[j], self.rewards[self.tree_n + j]
        if n - self.tree_n >= 500:
            self.tree, self.tree_n = cKDTree(np.array(self.tasks)), n
        return abs(reward - best_r)

    def sample(self):
        if len(self.tasks) < self.fit_rate or self.rs.random_sample() < self.rnd:
            return self.box_rs.uniform(0, 1, 2)
        alps = self.gmm.means_[:, -1]
        i = self.rs.choice(len(alps), p=alps / alps.sum()) if alps.sum() > 0 else self.rs.randint(len(alps))
        return np.clip(self.rs.multivariate_normal(self.gmm.means_[i], self.gmm.covariances_[i])[:-1], 0, 1)

    def update(self, task, reward):
        a = self.alp(task, reward)
        self.tasks.append(np.array(task))
        self.rewards.append(reward)
        self.tasks_alps.append(np.append(task, a))
        if len(self.tasks) % self.fit_rate == 0:
            X = np.array(self.tasks_alps[-self.fit_rate:])
            fitted = [g.fit(X) for g in self.gmms]
            self.gmm = fitted[int(np.argmin([g.aic(X) for g in fitted]))]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--episodes', type=int, default=200000)
    ap.add_argument('--random-teacher', action='store_true')
    args = ap.parse_args()
    np.random.seed(args.seed)
    rot = np.random.randint(0, 4)
    env = ToyEnvV1(rot)
    teacher = AlpGmm(args.seed)
    start = time.time()
    for _ in range(args.episodes):
        task = np.random.uniform(0, 1, 2) if args.random_teacher else teacher.sample()
        r = env.episode(task)
        if not args.random_teacher:
            teacher.update(task, r)
    print('seed=%d type=%d score=%.2f seconds=%.1f' % (args.seed, rot, env.score(), time.time() - start))


if __name__ == '__main__':
    main()
