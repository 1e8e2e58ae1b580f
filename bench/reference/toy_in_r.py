#!/usr/bin/env python3
"""IN-R on the toy env (v1), re-stated in Python from the reference facts (§3.1 priors and mu_r,
§3.5 reward-based stepping), to check metaacl's IN-R and its classroom side by side.
Not the authors' code: written from the facts in docs/reference.md.

Two sources of curriculum priors:
  --history FILE.json   trajectories exported by `metaacl history DIR --json` (metaacl's classroom)
  --classroom N         N ALP-GMM students trained here with scikit-learn (toy_alp_gmm.py), seeds 1..N

For each trajectory, --students M new students of the trajectory's type are trained by IN-R from
episode 0 (no pre-training, as with ground-truth selection) for --episodes episodes. One line per
student: trajectory, student seed, final score, GMM index reached / last index. A student "stalls"
when its final score is below --stall (default 50).

    /usr/bin/python3 bench/reference/toy_in_r.py --classroom 4 --students 12 --save-history h.json
"""
import argparse
import json
import os
import sys
import time
from collections import deque

import numpy as np

from toy_alp_gmm import AlpGmm, ToyEnvV1

LP_THRESHOLD = 0.2  # delta_LP, strict >
FIT_RATE = 250


class RecordingAlpGmm(AlpGmm):
    """ALP-GMM that remembers each task's origin (-1 random, else the Gaussian index)."""

    def sample(self):
        if len(self.tasks) < self.fit_rate or self.rs.random_sample() < self.rnd:
            self.origin = -1
            return self.box_rs.uniform(0, 1, 2)
        alps = self.gmm.means_[:, -1]
        i = self.rs.choice(len(alps), p=alps / alps.sum()) if alps.sum() > 0 else self.rs.randint(len(alps))
        self.origin = int(i)
        return np.clip(self.rs.multivariate_normal(self.gmm.means_[i], self.gmm.covariances_[i])[:-1], 0, 1)


def train_classroom_student(seed, episodes):
    """One ALP-GMM run; returns its trajectory in the JSON layout of `metaacl history --json`."""
    np.random.seed(seed)
    rot = np.random.randint(0, 4)
    env, teacher = ToyEnvV1(rot), RecordingAlpGmm(seed)
    fits, origins, rewards = [], [], []
    score_10k = None
    for episode in range(episodes):
        task = teacher.sample()
        reward = env.episode(task)
        origins.append(teacher.origin)
        rewards.append(float(np.float16(reward)))  # toy_run.py dumps the rewards as float16
        teacher.update(task, reward)
        if len(teacher.tasks) % FIT_RATE == 0:
            g = teacher.gmm
            fits.append({'episode': len(teacher.tasks), 'gaussians': [
                {'mean': g.means_[i].tolist(), 'covariance': g.covariances_[i].tolist(),
                 'weight': float(g.weights_[i])} for i in range(len(g.weights_))]})
        if episode + 1 == 10000:
            score_10k = env.score()
    for t, fit in enumerate(fits):  # mu_r over [e_t, e_t + 250): the last <= 50 kept-Gaussian tasks
        kept = {i for i, gauss in enumerate(fit['gaussians']) if gauss['mean'][-1] > LP_THRESHOLD}
        window = range(fit['episode'], min(fit['episode'] + FIT_RATE, episodes))
        picked = [rewards[e] for e in reversed(window) if origins[e] in kept][:50]
        fit['reward_mean'] = float(np.mean(picked)) if picked else float('nan')
    return {'student': seed, 'type': int(rot), 'score': float(env.comp.sum()),
            'eligible': bool(env.score() >= score_10k), 'final_score': env.score(), 'fits': fits}


def extract_priors(trajectory):
    """C and R (docs/reference.md §3.1): keep Gaussians with mean ALP > delta_LP; drop GMMs left empty."""
    steps = []
    for fit in trajectory['fits']:
        kept = [g for g in fit['gaussians'] if g['mean'][-1] > LP_THRESHOLD]
        if kept:
            steps.append((np.array([g['mean'] for g in kept]), np.array([g['covariance'] for g in kept]),
                          fit['reward_mean']))
    return steps


def train_in_r(priors, rot, seed, episodes, window):
    """IN-R alone (docs/reference.md §3.5): every task from the current GMM's niches, chosen in proportion
    to their ALP; step when the last `window` rewards average >= mu_r, then empty the window.
    A niche's task is drawn from its marginal over the task dimensions (the reference draws the
    3-D Gaussian and drops ALP: the same distribution, with a Cholesky factor instead of numpy's
    per-draw SVD, which was most of the time)."""
    rs = np.random.RandomState(seed)
    env = ToyEnvV1(rot)
    idx, last = 0, len(priors) - 1
    rewards = deque(maxlen=window)
    step = None
    for _ in range(episodes):
        if step != idx:  # the task marginal of each niche: mean and Cholesky factor of its 2x2 block
            means, covs, mu_r = priors[idx]
            cumulative = np.cumsum(means[:, -1]) / means[:, -1].sum()
            factors = [np.linalg.cholesky(c[:-1, :-1] + 1e-12 * np.eye(2)) for c in covs]
            step = idx
        i = min(int(np.searchsorted(cumulative, rs.random_sample(), side='right')), len(factors) - 1)
        draw = means[i, :-1] + factors[i] @ rs.standard_normal(2)
        task = np.clip(draw, 0, 1).astype(np.float32)
        rewards.append(env.episode(task))
        if len(rewards) == window and np.mean(rewards) >= mu_r:  # NaN mu_r: never
            idx = min(idx + 1, last)
            rewards = deque(maxlen=window)
    return env.score(), idx, last


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    source = ap.add_mutually_exclusive_group(required=True)
    source.add_argument('--history', help='JSON from `metaacl history DIR --json`')
    source.add_argument('--classroom', type=int, help='train this many ALP-GMM students here')
    ap.add_argument('--trajectories', type=str, default='', help='comma-separated students to use (default all eligible)')
    ap.add_argument('--students', type=int, default=12, help='IN-R students per trajectory')
    ap.add_argument('--episodes', type=int, default=200000)
    ap.add_argument('--window', type=int, default=10, help='IN-R reward window (-rlen)')
    ap.add_argument('--stall', type=float, default=50.0)
    ap.add_argument('--save-history', help='write the classroom trained here as JSON')
    args = ap.parse_args()

    if args.history:
        with open(args.history) as f:
            history = json.load(f)['trajectories']
    else:
        history = []
        for seed in range(1, args.classroom + 1):
            start = time.time()
            history.append(train_classroom_student(seed, args.episodes))
            t = history[-1]
            print('# classroom student %d type %d score %.2f eligible %s (%.0f s)'
                  % (seed, t['type'], t['final_score'], t['eligible'], time.time() - start), flush=True)
            if args.save_history:  # after each student, atomically: a long classroom can be stopped
                with open(args.save_history + '.tmp', 'w') as f:
                    json.dump({'trajectories': history}, f)
                os.replace(args.save_history + '.tmp', args.save_history)
    wanted = {int(s) for s in args.trajectories.split(',') if s}
    print('trajectory,type,seed,final_score,index,last')
    stalls = total = 0
    for t in history:
        if (wanted and t['student'] not in wanted) or (not wanted and not t['eligible']):
            continue
        priors = extract_priors(t)
        if not priors:
            continue
        for seed in range(1, args.students + 1):
            score, idx, last = train_in_r(priors, t['type'], seed, args.episodes, args.window)
            stalls += score < args.stall
            total += 1
            print('%d,%d,%d,%.2f,%d,%d' % (t['student'], t['type'], seed, score, idx, last), flush=True)
    print('# %d of %d students below %.0f%%' % (stalls, total, args.stall), file=sys.stderr)


if __name__ == '__main__':
    main()
