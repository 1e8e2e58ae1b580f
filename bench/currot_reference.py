#!/usr/bin/env python3
"""CURROT side by side with its published code (psclklnk/currot, main branch, commit 4147270).

The reference's CurrOT (deep_sprl/teachers/spl/currot.py, with wasserstein_interpolation.py,
sliced_wasserstein.py and the NadarayaWatson of teachers/util.py over its compiled
nadaraya_watson module) is run on a scripted student, with the glue of its TeachMyAgent
adapter (spl/currot_tma.py) restated here: initial particles and the target distribution
uniform over the task space, epsilon 0.05 * norm(high - low) unless given, an update every
`episodes_per_update` episodes with the batch's tasks and returns. (The adapter casts tasks to
float32; here they stay float64, as ours are.) Ours runs in metaacl_teachers_tests
(CurrotReference.ReplaysTheBenchInput) on the same random numbers and the same returns.

Same random numbers: the reference's numpy draws (np.random.uniform, normal, choice, randint,
the only ones its teacher makes) are replaced, for the run, by functions that take uniforms and
standard normals from two splitmix64 streams that ours computes too (the formula is in
currot_reference_test.cpp): uniform(lo, hi) is lo + (hi - lo) u, normal(0, s) is s z, an
integer in [0, k) is floor(u k), choice with p is numpy's own rule (cumulative sum, divided by
its last value, searched for u). So both draw the same numbers in the same order, and what is
compared is the rest: the success buffer, the model, the assignments, the sliced-Wasserstein
step, the ball and the choice in it.

Compared after every update: the particles and the success buffer (contexts and returns, in
order), within TOLERANCE, and the task of every episode. One difference is expected and
reported, not hidden: when more than n_max = len(train) / 2 contexts lie within 3 bandwidths
of a query, both models average over a reservoir sample of n_max of them, the reference in its
kd-tree's (nanoflann) visiting order and ours in buffer order, so the samples differ. The
script counts, from the reference's own data, the queries of each update where that happens;
the comparison is exact up to the first such update and reported after it. A second round
runs both with n_max = every context (the reference's NadarayaWatson given n_max, ours through
CurrotTeacher::TEST_keep_all_in_radius), where no sample is drawn and every update compares.

Needs the fetched reference (not committed), its nadaraya_watson module built against the
venv's Python, and a venv with numpy and scipy (the project's /work/runs/refvenv: numpy 1.26.4,
scipy 1.13.1):
    git --git-dir=<mirror of psclklnk/currot> archive HEAD | tar x -C /work/runs/currot-src
    cd /work/runs/currot-src/nadaraya-watson && g++ -O2 -shared -fPIC -fopenmp -std=c++17 \\
        -Iinclude -I/usr/include/python3.11 interface.cpp \\
        -o /work/runs/currot-nw/nadaraya_watson.cpython-311-x86_64-linux-gnu.so
    (its bundled pybind11 predates Python 3.11; Debian's /usr/include/pybind11 builds it)
    cmake --build build --target metaacl_teachers_tests
    /work/runs/refvenv/bin/python bench/currot_reference.py \\
        --currot /work/runs/currot-src --nadaraya-watson /work/runs/currot-nw
The code uses np.bool, gone since numpy 1.24: the script sets it to the builtin bool it aliased.
Exits 1 when a comparison before the first subsampled update fails.
"""
import argparse
import importlib.util
import json
import math
import os
import pathlib
import re
import subprocess
import sys
import tempfile
import types

import numpy as np

REPO = pathlib.Path(__file__).resolve().parent.parent
TESTS = REPO / "build/src/metaacl/metaacl_teachers_tests"
TEST_FILE = REPO / "src/metaacl/teachers/currot_reference_test.cpp"
TOLERANCE = 1e-9
MASK = (1 << 64) - 1
GOLDEN = 0x9E3779B97F4A7C15

# name, low, high, options, episodes, student (centre of the easy corner, growth per episode)
CASES = [
    ("tma-defaults-2d", [0.0, 0.0], [1.0, 1.0],
     dict(delta=0.66, epsilon=0.0, n_samples=500, episodes_per_update=50,
          wait_until_threshold=False), 2000, 7),
    ("point-mass-like-3d", [-4.0, 0.5, 0.0], [4.0, 8.0, 2.0],
     dict(delta=0.5, epsilon=0.5, n_samples=100, episodes_per_update=20,
          wait_until_threshold=True), 1600, 8),
    ("small-1d", [0.0], [10.0],
     dict(delta=0.6, epsilon=1.0, n_samples=40, episodes_per_update=10,
          wait_until_threshold=False), 600, 9),
]


# The golden run of currot_reference_test.cpp (CurrotReference.MatchesCurrotOnTheGoldenRun): small
# enough to keep in the test, and its model never subsamples, so ctest checks ours against
# these figures exactly (1e-12) on every build.
GOLDEN_RUN = ("golden-3d", [0.0, 0.0, 0.0], [1.0, 1.0, 1.0],
          dict(delta=0.5, epsilon=0.005, n_samples=12, episodes_per_update=5,
               wait_until_threshold=False), 40, 5)
GOLDEN_TOLERANCE = 1e-12


def mix64(x):
    x = (x + GOLDEN) & MASK
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & MASK
    return x ^ (x >> 31)


class Streams:
    """The two streams of currot_reference_test.cpp, consumed in order."""

    def __init__(self, uniform_seed, normal_seed):
        self.us, self.ns, self.ui, self.ni = uniform_seed, normal_seed, 0, 0

    @staticmethod
    def value(seed, i):
        return (mix64((seed + i * GOLDEN) & MASK) >> 11) * 2.0 ** -53

    def uniform(self):
        u = self.value(self.us, self.ui)
        self.ui += 1
        return u

    def normal(self):
        a, b = self.value(self.ns, 2 * self.ni), self.value(self.ns, 2 * self.ni + 1)
        self.ni += 1
        return math.sqrt(-2.0 * math.log(1.0 - a)) * math.cos(2.0 * math.pi * b)

    def uniforms(self, shape):
        n = int(np.prod(shape)) if shape else 1
        return np.array([self.uniform() for _ in range(n)]).reshape(shape)

    def normals(self, shape):
        n = int(np.prod(shape)) if shape else 1
        return np.array([self.normal() for _ in range(n)]).reshape(shape)


def patch_numpy(streams):
    """np.random's uniform, normal, choice and randint, drawn from `streams` (row by row)."""

    def shape_of(size, *arrays):
        if size is not None:
            return tuple(np.atleast_1d(size))
        return np.broadcast(*[np.asarray(a) for a in arrays]).shape

    def uniform(low=0.0, high=1.0, size=None):
        low, high = np.asarray(low, float), np.asarray(high, float)
        return low + (high - low) * streams.uniforms(shape_of(size, low, high))

    def normal(loc=0.0, scale=1.0, size=None):
        loc, scale = np.asarray(loc, float), np.asarray(scale, float)
        return loc + scale * streams.normals(shape_of(size, loc, scale))

    def randint(low, high=None, size=None):
        if high is None:
            low, high = 0, low
        u = streams.uniforms(shape_of(size, 0))
        out = np.minimum(high - low - 1, np.floor(u * (high - low)).astype(int)) + low
        return int(out) if size is None else out

    def choice(a, size=None, p=None):
        k = int(a)
        u = streams.uniforms(shape_of(size, 0))
        if p is None:
            return np.minimum(k - 1, np.floor(u * k).astype(int))
        cdf = np.cumsum(p)
        cdf /= cdf[-1]
        return cdf.searchsorted(u, side="right")

    np.random.uniform, np.random.normal = uniform, normal
    np.random.randint, np.random.choice = randint, choice


def load_reference(root, nw_dir):
    """currot's teacher modules, imported by path, with stubs for what they import but do not
    use here (torch, gpytorch, matplotlib)."""
    sys.path.insert(0, str(nw_dir))
    np.bool = bool  # the alias (removed in numpy 1.24) the code was written with: the builtin
    for name in ("torch", "matplotlib", "matplotlib.pyplot"):
        sys.modules.setdefault(name, types.ModuleType(name))
    gpytorch = types.ModuleType("gpytorch")
    gpytorch.models = types.SimpleNamespace(ExactGP=object)
    sys.modules.setdefault("gpytorch", gpytorch)
    abstract = types.ModuleType("deep_sprl.teachers.abstract_teacher")
    abstract.AbstractTeacher = object
    for pkg in ("deep_sprl", "deep_sprl.teachers", "deep_sprl.teachers.spl"):
        module = types.ModuleType(pkg)
        module.__path__ = []
        sys.modules[pkg] = module
    sys.modules["deep_sprl.teachers.abstract_teacher"] = abstract
    modules = {}
    for name, rel in [("deep_sprl.teachers.util", "deep_sprl/teachers/util.py"),
                      ("deep_sprl.teachers.spl.sliced_wasserstein",
                       "deep_sprl/teachers/spl/sliced_wasserstein.py"),
                      ("deep_sprl.teachers.spl.wasserstein_interpolation",
                       "deep_sprl/teachers/spl/wasserstein_interpolation.py"),
                      ("deep_sprl.teachers.spl.currot", "deep_sprl/teachers/spl/currot.py")]:
        spec = importlib.util.spec_from_file_location(name, pathlib.Path(root) / rel)
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
        modules[name.rsplit(".", 1)[1]] = module
    return modules


def count_subsampling(util):
    """Wraps NadarayaWatson.predict_individual to count the queries with more than n_max
    contexts inside 3 bandwidths (where the two codes' reservoir samples differ)."""
    original = util.NadarayaWatson.predict_individual
    counter = {"queries": 0, "keep_all": False}

    def predict(self, x):
        flat = np.reshape(x, (-1, x.shape[-1]))
        data = self._train_contexts
        r2 = (self.radius_scale * self.lengthscale) ** 2
        for start in range(0, flat.shape[0], 2000):
            chunk = flat[start:start + 2000]
            d2 = ((chunk[:, None, :] - data[None, :, :]) ** 2).sum(-1)
            counter["queries"] += int(((d2 < r2).sum(-1) > self.n_max).sum())
        return original(self, x)

    init = util.NadarayaWatson.__init__

    def init_keep(self, contexts, returns, *args, **kwargs):
        if counter["keep_all"]:  # the second comparison: n_max = every context
            kwargs["n_max"] = contexts.shape[0]
        init(self, contexts, returns, *args, **kwargs)
        self._train_contexts = np.array(contexts)

    util.NadarayaWatson.__init__ = init_keep
    util.NadarayaWatson.predict_individual = predict
    return counter


def student(low, high, episodes, seed):
    """A learning front: return ~1 near a corner, the solved radius growing with the episodes
    (continuous returns, never clipped, so that no two are equal: numpy's argsort orders equal
    returns its own way)."""
    low, high = np.array(low), np.array(high)
    rng = np.random.RandomState(seed)
    corner = low + 0.1 * (high - low)
    scale = np.linalg.norm(high - low)
    jitter = rng.uniform(-0.02, 0.02, size=episodes)

    def reward(task, episode):
        radius = scale * (0.15 + 0.8 * episode / episodes)
        z = (np.linalg.norm(task - corner) - radius) / (0.05 * scale)
        return float(0.02 + 0.96 / (1.0 + math.exp(z)) + jitter[episode])  # within (0, 1)

    return reward


def run_reference(mods, counter, low, high, o, episodes, seed):
    low, high = np.array(low), np.array(high)
    streams = Streams(2 * seed + 1, 2 * seed + 2)
    patch_numpy(streams)
    d = len(low)
    eps = o["epsilon"] if o["epsilon"] > 0 else 0.05 * np.linalg.norm(high - low)
    target = lambda n: np.random.uniform(low, high, size=(n, d))  # noqa: E731
    init = np.random.uniform(low, high, size=(o["n_samples"], d))
    import contextlib
    import io
    teacher = mods["currot"].CurrOT((low, high), init, target, o["delta"], eps,
                                    wait_until_threshold=o["wait_until_threshold"])
    reward_of = student(low, high, episodes, seed)
    tasks, rewards, batches, cs, rs = [], [], [], [], []
    for e in range(episodes):
        task = teacher.sample()
        r = reward_of(task, e)
        tasks.append(task.tolist())
        rewards.append(r)
        cs.append(task)
        rs.append(r)
        if len(cs) < o["episodes_per_update"]:
            continue
        before = counter["queries"]
        with contextlib.redirect_stdout(io.StringIO()):
            teacher.update_distribution(np.array(cs), np.array(rs))
        cs, rs = [], []
        sb = teacher.success_buffer
        batches.append({"particles": teacher.teacher.current_samples.tolist(),
                        "buffer_contexts": sb.contexts.tolist(),
                        "buffer_returns": sb.returns.tolist(),
                        "threshold_reached": bool(teacher.threshold_reached),
                        "delta_reached": bool(sb.delta_reached),
                        "subsampled_queries": counter["queries"] - before,
                        "draws": [streams.ui, streams.ni]})
    return {"uniform_seed": streams.us, "normal_seed": streams.ns, "tasks": tasks,
            "rewards": rewards, "batches": batches}


def run_ours(tests, low, high, o, ref, keep_all):
    spec = {"low": low, "high": high, "options": o, "uniform_seed": ref["uniform_seed"],
            "normal_seed": ref["normal_seed"], "rewards": ref["rewards"],
            "keep_all_in_radius": keep_all}
    with tempfile.TemporaryDirectory() as tmp:
        inp, out = os.path.join(tmp, "in.json"), os.path.join(tmp, "out.json")
        with open(inp, "w") as f:
            json.dump(spec, f)
        env = dict(os.environ, METAACL_CURROT_INPUT=inp, METAACL_CURROT_OUTPUT=out)
        subprocess.run([str(tests), "--gtest_filter=CurrotReference.ReplaysTheBenchInput"],
                       env=env, check=True, stdout=subprocess.DEVNULL)
        with open(out) as f:
            return json.load(f)


def max_diff(a, b):
    a, b = np.array(a, float), np.array(b, float)
    if a.shape != b.shape:
        return math.inf
    return float(np.max(np.abs(a - b))) if a.size else 0.0


def compare(name, ref, ours):
    ok = True
    first_sub = next((i for i, b in enumerate(ref["batches"]) if b["subsampled_queries"]), None)
    exact_until = len(ref["batches"]) if first_sub is None else first_sub
    print(f"{name}: {len(ref['batches'])} updates; reference subsampled its model first at "
          f"update {first_sub if first_sub is not None else '-'}; exact comparison of updates "
          f"0..{exact_until - 1}")
    epu = len(ref["tasks"]) // max(1, len(ref["batches"]))
    worst = [0.0, 0.0, 0.0]  # particles, buffer, tasks over the exactly compared updates
    for i, (rb, ob) in enumerate(zip(ref["batches"], ours["batches"])):
        dp = max_diff(rb["particles"], ob["particles"])
        dc = max_diff(rb["buffer_contexts"], ob["buffer_contexts"])
        dr = max_diff(rb["buffer_returns"], ob["buffer_returns"])
        dt = max_diff(ref["tasks"][i * epu:(i + 1) * epu], ours["tasks"][i * epu:(i + 1) * epu])
        flags = rb["threshold_reached"] == ob["threshold_reached"] and \
            rb["delta_reached"] == ob["delta_reached"] and rb["draws"] == ob["draws"]
        exact = i < exact_until
        good = max(dp, dc, dr, dt) <= TOLERANCE and flags
        if exact and not good:
            ok = False
        if exact:
            worst = [max(worst[0], dp), max(worst[1], dc, dr), max(worst[2], dt)]
        print(f"  update {i:3d}{'' if exact else ' (after subsampling)'}: particles {dp:.2e}, "
              f"buffer {dc:.2e}/{dr:.2e} ({len(rb['buffer_returns'])}), tasks {dt:.2e}, "
              f"flags and draws {'same' if flags else 'DIFFER'}, subsampled queries "
              f"{rb['subsampled_queries']}{'' if good or not exact else '  FAIL'}")
    print(f"  max over updates 0..{exact_until - 1}: particles {worst[0]:.2e}, buffer "
          f"{worst[1]:.2e}, tasks {worst[2]:.2e}")
    if exact_until < len(ref["batches"]):  # the particle sets as distributions, at the end
        pr = np.array(ref["batches"][-1]["particles"])
        po = np.array(ours["batches"][-1]["particles"])
        print(f"  last update: particle mean {np.round(pr.mean(0), 3)} (reference) against "
              f"{np.round(po.mean(0), 3)} (ours), std {np.round(pr.std(0), 3)} against "
              f"{np.round(po.std(0), 3)}")
    if len(ref["batches"]) != len(ours["batches"]):
        print(f"  FAIL: {len(ref['batches'])} updates against {len(ours['batches'])}")
        ok = False
    return ok


def golden_block(ref):
    lines = ["  // currot-golden: begin (bench/currot_reference.py --emit)",
             f"  // uniform_seed {ref['uniform_seed']}, normal_seed {ref['normal_seed']}",
             "  {" + ", ".join(f"{r:.17g}" for r in ref["rewards"]) + "},",
             "  {"]
    for b in ref["batches"]:
        lines.append("      {" + ", ".join(f"{x:.17g}" for row in b["particles"] for x in row)
                     + "},")
    lines += ["  },", "  // currot-golden: end"]
    return "\n".join(lines)


def check_golden(mods, counter, emit):
    name, low, high, o, episodes, seed = GOLDEN_RUN
    counter["keep_all"] = False
    ref = run_reference(mods, counter, low, high, o, episodes, seed)
    assert all(b["subsampled_queries"] == 0 for b in ref["batches"]), "the golden run subsamples"
    if emit:
        print(golden_block(ref))
        return True
    text = TEST_FILE.read_text()
    block = text[text.index("// currot-golden: begin"):text.index("// currot-golden: end")]
    numbers = [float(x) for x in re.findall(r"-?\d+\.?\d*(?:e-?\d+)?", block.split("\n", 2)[2])]
    mine = ref["rewards"] + [x for b in ref["batches"] for row in b["particles"] for x in row]
    ok = len(numbers) == len(mine) and max_diff(numbers, mine) <= GOLDEN_TOLERANCE
    print(f"{name}: the test's golden block is the reference's run ({len(ref['batches'])} "
          f"updates, {len(mine)} numbers): {'yes' if ok else 'NO'}"
          + (f", max difference {max_diff(numbers, mine):.2e}" if len(numbers) == len(mine)
             else f", {len(numbers)} numbers in the block"))
    return ok


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--currot", required=True, help="checkout of psclklnk/currot")
    parser.add_argument("--nadaraya-watson", required=True,
                        help="folder holding the built nadaraya_watson module")
    parser.add_argument("--tests", default=str(TESTS), help="the teachers' test program")
    parser.add_argument("--emit", action="store_true",
                        help="print the golden block of currot_reference_test.cpp and stop")
    args = parser.parse_args()
    mods = load_reference(args.currot, args.nadaraya_watson)
    counter = count_subsampling(mods["util"])
    ok = check_golden(mods, counter, args.emit)
    if args.emit:
        return 0
    for keep_all in (False, True):
        counter["keep_all"] = keep_all
        for name, low, high, o, episodes, seed in CASES:
            ref = run_reference(mods, counter, low, high, o, episodes, seed)
            ours = run_ours(args.tests, low, high, o, ref, keep_all)
            label = name + (", n_max = all on both sides" if keep_all else ", the code's n_max")
            ok = compare(label, ref, ours) and ok
    print("all exact comparisons within tolerance" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
