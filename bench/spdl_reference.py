#!/usr/bin/env python3
"""SPDL's update: currot's SelfPacedTeacherV2 against metaacl's SpdlTeacher, side by side.

currot (psclklnk/currot, commit 41472700, deep_sprl/teachers/spl/self_paced_teacher_v2.py) is
imported from a checkout and given batches of (context, return) as its SelfPacedWrapper gives
them (the episode's return, use_undiscounted_reward), its target the uniform one of the task
space as its maze experiment writes a uniform target (a constant log-likelihood and uniform
draws), or TeachMyAgent's Gaussian of the space. The same batches go to ours through the
teachers' test program (SpdlReference.ReplaysTheBenchInput, skipped without its input), and
the distributions after each update are compared:
  - per step: both start each update from the reference's distribution; this compares the
    optimisers (scipy's trust-constr, gtol 1e-4 and xtol 1e-6 as currot sets them, against our
    augmented Lagrangian run to 1e-7);
  - chained: each keeps its own distribution from update to update, as a run does.
The contexts of a batch are drawn by this script from the reference's current distribution
(100 tries inside the box, as its sample() does); the returns come from a scripted student
whose competence grows outward from one corner. The Monte-Carlo draws of both come from one
splitmix64 stream (spdl_reference_test.cpp says how): the reference's
GaussianTorchDistribution.sample and target sampler are replaced by readers of that stream.

currot's abstract_teacher imports gym and stable_baselines3 for its wrappers; only its
AbstractTeacher base class (abstract sample/save/load, no code) is needed, and a stand-in module
gives it. Run in a venv with numpy 1.26.4, scipy 1.13.1 and torch 2.13.0 (CPU):
    /usr/bin/python3 -m venv /work/runs/spdl-venv
    /work/runs/spdl-venv/bin/pip install numpy==1.26.4 scipy==1.13.1 torch==2.13.0
    /work/runs/spdl-venv/bin/python bench/spdl_reference.py --currot <currot checkout>
"""
import argparse
import contextlib
import io
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import types
from abc import ABC, abstractmethod

import numpy as np

REPO = pathlib.Path(__file__).resolve().parent.parent
MASK = (1 << 64) - 1
GOLDEN = 0x9E3779B97F4A7C15

# name, low, high, options (ours), updates, episodes per update, competence seed.
RUNS = [
    ("class-defaults", [2.5, 0.0], [7.5, 6.0], {}, 25, 50, 1),
    ("currot-eps-0.25", [2.5, 0.0], [7.5, 6.0], {"spdl_max_kl": 0.25}, 25, 50, 2),
    ("std-bound", [2.5, 0.0], [7.5, 6.0],
     {"spdl_max_kl": 0.25, "spdl_std_lower_bound": 0.1, "spdl_kl_threshold": 0.0}, 20, 50, 3),
    ("gaussian-target", [2.5, 0.0], [7.5, 6.0], {"spdl_target": "gaussian"}, 20, 50, 4),
    ("3-d", [0.0, 0.0, -1.0], [1.0, 2.0, 1.0], {"spdl_max_kl": 0.25}, 20, 40, 5),
]


def mix64(x):
    x = (x + GOLDEN) & MASK
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & MASK
    return x ^ (x >> 31)


class Stream:
    """The draws both sides read: uniform i is (mix64(seed + i·golden) >> 11)·2⁻⁵³, a normal
    takes two (Box–Muller, cosine), an (n, D) block is filled draw by draw."""

    def __init__(self, seed):
        self.seed, self.i = seed, 0

    def uniform(self):
        bits = mix64((self.seed + self.i * GOLDEN) & MASK) >> 11
        self.i += 1
        return bits * 2.0 ** -53

    def block(self, n, d, normal):
        out = np.empty((n, d))
        for j in range(n):
            for k in range(d):
                if normal:
                    u1, u2 = self.uniform(), self.uniform()
                    out[j, k] = np.sqrt(-2.0 * np.log(1.0 - u1)) * np.cos(2.0 * np.pi * u2)
                else:
                    out[j, k] = self.uniform()
        return out


def load_currot(root):
    root = pathlib.Path(root)
    sys.path.insert(0, str(root))
    stand_in = types.ModuleType("deep_sprl.teachers.abstract_teacher")

    class AbstractTeacher(ABC):
        @abstractmethod
        def sample(self):
            pass

        @abstractmethod
        def save(self, path):
            pass

        @abstractmethod
        def load(self, path):
            pass

    stand_in.AbstractTeacher = AbstractTeacher
    import deep_sprl.teachers  # noqa: F401  (the package, its __init__ only)
    sys.modules["deep_sprl.teachers.abstract_teacher"] = stand_in
    import importlib.util
    path = root / "deep_sprl/teachers/spl/self_paced_teacher_v2.py"
    spec = importlib.util.spec_from_file_location("spdl_v2", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def make_target(kind, low, high, stream):
    width = high - low
    if kind == "gaussian":  # TeachMyAgent's whole-space Gaussian: centre, std width/4
        mean, std = 0.5 * (low + high), width / 4.0

        def log_likelihood(cs):
            z = (np.atleast_2d(cs) - mean) / std
            return -0.5 * np.sum(z * z, axis=1) - np.sum(np.log(std)) - 0.5 * len(low) * np.log(
                2 * np.pi)

        return log_likelihood, lambda n: mean + std * stream.block(n, len(low), True)
    log_volume = np.sum(np.log(width))
    return (lambda cs: -log_volume * np.ones(np.atleast_2d(cs).shape[0]),
            lambda n: low + width * stream.block(n, len(low), False))


def weights_of(mean, cov):
    chol = np.linalg.cholesky(cov)
    d = len(mean)
    return np.concatenate([mean, np.log(np.diag(chol)), chol[np.tril_indices(d, k=-1)]])


def competence(contexts, low, high, progress, rng):
    """A student that succeeds near the low corner first: return 1 − distance / reach, the
    reach growing with progress (0 to 1), plus noise, in [0, 1]."""
    dist = np.linalg.norm((contexts - low) / (high - low), axis=1)
    reach = 0.3 + 1.5 * progress
    r = np.clip(1.0 - dist / reach, 0.0, 1.0) + 0.05 * rng.standard_normal(len(contexts))
    return np.clip(r, 0.0, 1.0)


def draw_contexts(mean, cov, low, high, n, rng):
    chol, out = np.linalg.cholesky(cov), []
    for _ in range(n):
        for _ in range(100):
            c = mean + chol @ rng.standard_normal(len(mean))
            if np.all(low <= c) and np.all(c <= high):
                break
        else:
            c = rng.uniform(low, high) if np.all((low <= mean) & (mean <= high)) else np.clip(
                c, low, high)
        out.append(c)
    return np.array(out)


def tighten(module, tight):
    """With `tight`, the reference's trust-constr runs to gtol 1e-10 and xtol 1e-12 (up to
    5000 iterations) instead of currot's 1e-4 and 1e-6: what its problem's optimum is."""
    published = getattr(module, "_published_minimize", module.minimize)
    module._published_minimize = published

    def minimize(*args, options=None, **kwargs):
        if tight:
            options = dict(options or {}, gtol=1e-10, xtol=1e-12, maxiter=5000)
        return published(*args, options=options, **kwargs)

    module.minimize = minimize


def run_reference(module, name, low, high, options, updates, n, seed):
    import torch
    stream_seed = 1000 + seed
    stream = Stream(stream_seed)
    d = len(low)
    log_likelihood, sampler = make_target(options.get("spdl_target", "uniform"), low, high, stream)
    std_share = options.get("spdl_std_lower_bound", 0.0)
    teacher = module.SelfPacedTeacherV2(
        log_likelihood, sampler, 0.5 * (low + high) + 0.1 * (high - low),
        np.diag(((high - low) / 8.0) ** 2), (low.copy(), high.copy()), 0.8,
        max_kl=options.get("spdl_max_kl", 0.1),
        std_lower_bound=std_share * (high - low) if std_share > 0 else None,
        kl_threshold=options.get("spdl_kl_threshold") if std_share > 0 else None)
    gaussian_class = module.GaussianTorchDistribution

    def stream_sample(self, sample_shape=torch.Size()):
        if len(sample_shape) == 0:
            raise RuntimeError("the bench gives the contexts; no single draw is expected")
        z = torch.from_numpy(stream.block(sample_shape[0], d, True))
        chol = self.distribution_t.scale_tril.detach()
        return (self._mu.detach() + z @ chol.T).to(self._mu.dtype)

    gaussian_class.sample = stream_sample
    rng = np.random.RandomState(seed)
    initial = teacher.context_dist.get_weights().copy()
    batches, expected = [], []
    for k in range(updates):
        start = teacher.context_dist.get_weights().copy()
        mean, cov = teacher.context_dist.mean(), teacher.context_dist.covariance_matrix()
        contexts = draw_contexts(mean, cov, low, high, n, rng)
        returns = competence(contexts, low, high, k / updates, rng)
        with contextlib.redirect_stdout(io.StringIO()) as said:
            teacher.update_distribution(contexts, returns)
        text = said.getvalue()
        batches.append({"contexts": contexts.tolist(), "returns": returns.tolist(),
                        "start": start.tolist()})
        expected.append({"phase": "kl" if "Optimizing KL" in text else "performance",
                         "accepted": "unsuccessful" not in text and "keep old" not in text,
                         "mean": teacher.context_dist.mean().tolist(),
                         "covariance": teacher.context_dist.covariance_matrix().tolist()})
    ours_options = {k: v for k, v in options.items()}
    ours_options.setdefault("spdl_episodes_per_update", n)
    run = {"options": ours_options, "stream_seed": stream_seed, "initial": initial.tolist(),
           "batches": batches}
    return run, expected


def run_ours(tests, low, high, runs):
    with tempfile.TemporaryDirectory() as tmp:
        given, taken = os.path.join(tmp, "in.json"), os.path.join(tmp, "out.json")
        with open(given, "w") as f:
            json.dump({"low": low.tolist(), "high": high.tolist(), "runs": runs}, f)
        env = dict(os.environ, METAACL_SPDL_REFERENCE_INPUT=given,
                   METAACL_SPDL_REFERENCE_OUTPUT=taken)
        subprocess.run([tests, "--gtest_filter=SpdlReference.*"], env=env, check=True,
                       stdout=subprocess.DEVNULL)
        with open(taken) as f:
            return json.load(f)["runs"]


def gaussian_of(weights, d):
    chol = np.zeros((d, d))
    chol[np.diag_indices(d)] = np.exp(weights[d:2 * d])
    chol[np.tril_indices(d, k=-1)] = weights[2 * d:]
    return np.array(weights[:d]), chol @ chol.T


def log_pdf(x, mean, cov):
    r, inv = x - mean, np.linalg.inv(cov)
    return (-0.5 * np.einsum("ij,jk,ik->i", r, inv, r) - 0.5 * np.log(np.linalg.det(cov)) -
            0.5 * len(mean) * np.log(2 * np.pi))


def kl(m0, s0, m1, s1):
    inv = np.linalg.inv(s1)
    return 0.5 * (np.trace(inv @ s0) + (m1 - m0) @ inv @ (m1 - m0) - len(m0) +
                  np.log(np.linalg.det(s1) / np.linalg.det(s0)))


def compare(batches, expected, ours, width, max_kl):
    """Largest differences over the updates, in units of the task space's widths; and, for the
    performance phase, the updates where ours is worse than the reference on the reference's own
    problem (a lower Ĵ, or KL(old‖new) above ε), restated here in numpy."""
    scale = np.outer(width, width)
    d = len(width)
    worst = {"mean": 0.0, "cov": 0.0, "phase": 0, "accepted": 0, "worse": 0, "gain": 0.0}
    for b, e, o in zip(batches, expected, ours):
        worst["mean"] = max(worst["mean"],
                            np.max(np.abs(np.array(e["mean"]) - o["mean"]) / width))
        worst["cov"] = max(worst["cov"],
                           np.max(np.abs(np.array(e["covariance"]) - o["covariance"]) / scale))
        worst["phase"] += e["phase"] != o["phase"]
        worst["accepted"] += e["accepted"] != o["accepted"]
        if e["phase"] != "performance" or not (e["accepted"] and o["accepted"]):
            continue
        m0, s0 = gaussian_of(np.array(b["start"]), d)
        c, r = np.array(b["contexts"]), np.array(b["returns"])
        base = log_pdf(c, m0, s0)

        def perf(mean, cov):
            return np.mean(np.exp(log_pdf(c, mean, cov) - base) * r)

        me, se = np.array(e["mean"]), np.array(e["covariance"])
        mo, so = np.array(o["mean"]), np.array(o["covariance"])
        gain = perf(mo, so) - perf(me, se)
        worst["worse"] += gain < -1e-9 or kl(m0, s0, mo, so) > max_kl + 1e-8
        worst["gain"] = max(worst["gain"], gain)
    return worst


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--currot", required=True, help="a checkout of psclklnk/currot")
    parser.add_argument("--tests", default=str(REPO / "build/src/metaacl/metaacl_teachers_tests"))
    parser.add_argument("--dump", help="write the inputs and both sides' updates here (JSON)")
    parser.add_argument("--only", help="run only the named case")
    parser.add_argument("--tight", action="store_true",
                        help="run the reference's optimiser to tight tolerances (see tighten)")
    args = parser.parse_args()
    module = load_currot(args.currot)
    tighten(module, args.tight)
    failed, dumped = False, []
    for name, low, high, options, updates, n, seed in RUNS:
        if args.only and name != args.only:
            continue
        low, high = np.array(low), np.array(high)
        run, expected = run_reference(module, name, low, high, options, updates, n, seed)
        ours = run_ours(args.tests, low, high, [run])[0]
        dumped.append({"name": name, "run": run, "reference": expected, "ours": ours})
        width = high - low
        max_kl = options.get("spdl_max_kl", 0.1)
        step = compare(run["batches"], expected, ours["per_step"], width, max_kl)
        chain = compare(run["batches"], expected, ours["chained"], width, max_kl)
        phases = "".join("K" if e["phase"] == "kl" else "P" for e in expected)
        print(f"{name}: {updates} updates ({phases}); per step: mean {step['mean']:.2e}, "
              f"cov {step['cov']:.2e}, phase/accept mismatches {step['phase']}/"
              f"{step['accepted']}, performance updates where ours is worse {step['worse']} (ours "
              f"higher by up to {step['gain']:.1e}); chained: mean {chain['mean']:.2e}, cov {chain['cov']:.2e}, "
              f"mismatches {chain['phase']}/{chain['accepted']}")
        failed |= step["phase"] > 0 or step["worse"] > 0
    if args.dump:
        with open(args.dump, "w") as f:
            json.dump(dumped, f)
    print("FAILED" if failed else "same phases; ours never below the reference on its problem")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
