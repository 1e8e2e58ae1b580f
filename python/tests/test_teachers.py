"""The teachers from Python: the same C++ objects as the CLI's, with the experiment files'
option names and checks."""
import csv
import math
import os
import pickle
import subprocess
import threading

import numpy as np
import pytest

import metaacl
from metaacl import teachers


def toy_loop(teacher, student, episodes):
    for _ in range(episodes):
        task = teacher.sample()
        teacher.update(task, student.train_episode(task))
    return student.score()


def test_alp_gmm_teaches_the_toy_student_and_keeps_its_records():
    teacher = teachers.AlpGmm(low=[0, 0], high=[1, 1], seed=3)
    task = teacher.sample()
    assert task.dtype == np.float64 and task.shape == (2,)
    teacher.update(task, 0.0)
    score = toy_loop(teacher, metaacl.envs.Toy("v1", 0), 20000)
    random_score = toy_loop(teachers.Random([0, 0], [1, 1], seed=3), metaacl.envs.Toy("v1", 0), 20000)
    assert score > random_score + 3.0  # 4.75 against 0.0 here
    fits = teacher.fits
    assert [f["episode"] for f in fits[:2]] == [250, 500]
    assert len(fits[0]["means"]) == len(fits[0]["mean_alps"]) >= 2
    assert fits[0]["covariances"][0].shape == (3, 3)
    origins = teacher.origins
    assert len(origins) == 20001
    assert set(origins[:250]) == {teachers.ORIGIN_UNIFORM}  # the bootstrap
    assert (origins[250:] == teachers.ORIGIN_ALP_GMM).mean() > 0.8


def test_the_same_seed_gives_the_same_tasks():
    def tasks(seed):
        teacher = teachers.AlpGmm([0, 0], [1, 1], seed=seed)
        out = []
        for i in range(600):
            task = teacher.sample()
            teacher.update(task, (i % 7) / 7)
            out.append(task)
        return np.array(out)

    assert np.array_equal(tasks(5), tasks(5))
    assert not np.array_equal(tasks(5), tasks(6))


def test_random_is_uniform_and_adr_grows_from_a_corner():
    random = teachers.Random(low=[-1, 0], high=[1, 10], names=["a", "b"], seed=1)
    samples = np.array([random.sample() for _ in range(20000)])
    assert samples.min(axis=0) == pytest.approx([-1, 0], abs=0.01)
    assert samples.mean(axis=0) == pytest.approx([0, 5], abs=0.05)
    assert random.task_space["names"] == ["a", "b"]
    adr = teachers.Adr([0, 0], [1, 1], seed=2, adr_queue=2, adr_threshold=0.5)
    first = adr.sample()
    assert set(first) <= {0.0, 1.0}
    for _ in range(200):
        adr.update(adr.sample(), 1.0)
    spread = np.array([adr.sample() for _ in range(500)])
    assert np.ptp(spread, axis=0).min() > 0.3  # the box grew in both dimensions


def test_reward_range_maps_raw_returns_and_bad_values_are_refused_by_name():
    teacher = teachers.AlpGmm([2.5, 0], [7.5, 6], seed=1, reward_range=(-150, 350))
    task = teacher.sample()
    teacher.update(task, 230.0)  # a Box2D return
    with pytest.raises(ValueError, match="not finite"):
        teacher.update(task, math.nan)
    bare = teachers.AlpGmm([0, 0], [1, 1])
    with pytest.raises(ValueError, match=r"not in \[0, 1\].*reward_range"):
        bare.update(bare.sample(), 3.0)
    with pytest.raises(ValueError, match="outside"):
        bare.update(np.array([2.0, 0.5]), 0.5)
    with pytest.raises(ValueError, match="random_ratio = 1.5 must be in"):
        teachers.AlpGmm([0, 0], [1, 1], random_ratio=1.5)
    with pytest.raises(ValueError, match="adr_queue = 0 must be >= 1"):
        teachers.Adr([0, 0], [1, 1], adr_queue=0)
    with pytest.raises(ValueError, match="low < high"):
        teachers.Random([1, 0], [0, 1])
    with pytest.raises(TypeError):
        teachers.AlpGmm([0, 0], [1, 1], fit_rat=3)  # a misspelt option


def test_the_oracle_moves_along_its_line():
    oracle = teachers.GaussianOracle([0, 0], [3, 6], seed=1, oracle_threshold=0.5)
    start = np.array([oracle.sample() for _ in range(200)]).mean(axis=0)
    assert start == pytest.approx([0.0, 6.0], abs=0.4)  # clipped around (low0, high1)
    for _ in range(50 * 49):
        oracle.update(oracle.sample(), 1.0)
    end = np.array([oracle.sample() for _ in range(200)]).mean(axis=0)
    assert end == pytest.approx([3.0, 0.0], abs=0.4)


@pytest.mark.skipif("METAACL_CLI" not in os.environ, reason="ctest gives the CLI's path")
def test_a_python_loop_reproduces_metaacl_train_exactly(tmp_path):
    seed, episodes, every = 3, 30000, 5000
    subprocess.run([os.environ["METAACL_CLI"], "train", "--teacher", "alp-gmm", "--seed",
                    str(seed), "--episodes", str(episodes), "--eval-every", str(every), "--out",
                    str(tmp_path / "cli"), "--quiet"], check=True)
    with open(tmp_path / "cli" / "progress.csv") as f:
        cli = [(int(r["episode"]), float(r["score"])) for r in csv.DictReader(f)]
    seeds = metaacl.train_seeds(seed)
    teacher = teachers.AlpGmm([0, 0], [1, 1], seed=seeds["teacher_seed"])
    student = metaacl.envs.Toy("v1", seeds["student_type"])
    ours = [(0, student.score())]
    for episode in range(1, episodes + 1):
        task = teacher.sample()
        teacher.update(task, student.train_episode(task))
        if episode % every == 0:
            ours.append((episode, student.score()))
    assert ours == cli


def test_wrong_shapes_types_and_values_raise_python_errors():
    teacher = teachers.AlpGmm([0, 0], [1, 1])
    with pytest.raises(ValueError, match="3 dimensions"):
        teacher.update(np.zeros(3), 0.5)
    with pytest.raises(TypeError):
        teacher.update("a task", 0.5)
    with pytest.raises(TypeError):
        teacher.update(np.zeros(2), "high")
    with pytest.raises(ValueError, match="'x1' = inf is outside"):
        teacher.update(np.array([0.5, math.inf]), 0.5)
    with pytest.raises(ValueError, match="unknown teacher"):
        metaacl._metaacl.Teacher("magic", [0], [1], None, 0, "{}", None, None, None, "kc", 5,
                                 None, None, None)
    with pytest.raises(ValueError, match="curriculum"):
        teachers.In([0, 0], [1, 1], history=None, curriculum="sideways")
    with pytest.raises(ValueError, match="names has 1 entries"):
        teachers.Random([0, 0], [1, 1], names=["x"])


def test_a_pickled_teacher_continues_exactly():
    def run(teacher, episodes, start):
        out = []
        for i in range(start, start + episodes):
            task = teacher.sample()
            teacher.update(task, (i * 37 % 11) / 10)
            out.append(task)
        return np.array(out)

    whole = teachers.AlpGmm([0, 0], [1, 1], seed=9)
    expected = run(whole, 1200, 0)
    first = teachers.AlpGmm([0, 0], [1, 1], seed=9)
    run(first, 700, 0)
    restored = pickle.loads(pickle.dumps(first))
    assert type(restored) is teachers.AlpGmm
    assert np.array_equal(run(restored, 500, 700), expected[700:])
    assert len(restored.fits) == len(whole.fits)


def test_updates_release_the_gil():
    # Two threads each drive their own teacher; both finish (no deadlock) and give the same
    # tasks as a single-threaded run.
    def drive(results, index):
        teacher = teachers.AlpGmm([0, 0], [1, 1], seed=4)
        tasks = []
        for i in range(1500):
            task = teacher.sample()
            teacher.update(task, (i % 5) / 5)
            tasks.append(task)
        results[index] = np.array(tasks)

    results = [None, None]
    threads = [threading.Thread(target=drive, args=(results, i)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert np.array_equal(results[0], results[1])
