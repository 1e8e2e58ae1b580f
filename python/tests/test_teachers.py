"""The teachers from Python: the same C++ objects as the CLI's, with the experiment files'
option names and checks."""
import csv
import math
import os
import pickle
import subprocess
import threading
import time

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
        metaacl._metaacl.Teacher("magic", [0], [1], None, 0, "{}", None, None, "kc", 5, None,
                                 None, None)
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


def test_a_pickle_is_refused_when_its_log_was_changed_or_is_another_teachers():
    teacher = teachers.AlpGmm([0, 0], [1, 1], seed=9)
    for i in range(300):
        teacher.update(teacher.sample(), (i % 7) / 7)
    log = teacher._log()
    damaged = bytearray(log)
    damaged[len(log) // 2] ^= 1  # a bit of a task or a return
    fresh = teachers.AlpGmm([0, 0], [1, 1], seed=9)
    with pytest.raises(ValueError, match="its log is refused: checksum mismatch"):
        fresh._replay(bytes(damaged))
    assert len(fresh.origins) == 0  # nothing replayed
    for other in (teachers.AlpGmm([0, 0], [1, 1], seed=10),
                  teachers.AlpGmm([0, 0], [1, 1], seed=9, random_ratio=0.2),
                  teachers.AlpGmm([0, 0], [2, 1], seed=9), teachers.CovarGmm([0, 0], [1, 1], seed=9)):
        with pytest.raises(ValueError, match="the log of a teacher built otherwise"):
            other._replay(log)
    fresh._replay(log)
    assert np.array_equal(fresh.sample(), teacher.sample())


def test_a_teacher_pickled_before_logs_were_sealed_still_loads_to_the_same_state():
    # The log of December 2026 and before: (calls 0 sample / 1 update / 2 observe_kc, the
    # updates' tasks flattened, their returns, the KC vectors).
    teacher = teachers.AlpGmm([0, 0], [1, 1], seed=5)
    calls, tasks, rewards = [], [], []
    for i in range(400):
        task = teacher.sample()
        calls.append(0)
        if i % 3:  # some samples are never answered
            teacher.update(task, (i % 9) / 9)
            calls.append(1)
            tasks.extend(task)
            rewards.append((i % 9) / 9)
    arguments = dict(teacher._arguments, history=None)
    restored = teachers._rebuild(teachers.AlpGmm, arguments,
                                 (np.array(calls, np.int8), tasks, rewards, []))
    assert len(restored.fits) == len(teacher.fits) > 0
    assert np.array_equal(restored.sample(), teacher.sample())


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


def test_adr_refuses_steps_that_never_grow_or_jump_across_the_space():
    # 0 or less never grows the box, a step as wide as the space jumps to its bounds at once
    # (ADR then acts as Random): refused as the experiment files refuse them.
    for steps, bad in [((0, 0.1), "adr_steps\\[0\\] = 0 "), ((0.05, -0.1), "adr_steps\\[1\\] = -0.1 "),
                       ((0.05, 1.0), "adr_steps\\[1\\] = 1 "), ((2.5, 0.1), "adr_steps\\[0\\] = 2.5 ")]:
        with pytest.raises(ValueError, match=bad + r"must be in \(0, 1\)"):
            teachers.Adr([0, 0], [1, 1], adr_steps=steps)
    with pytest.raises(ValueError, match=r"adr_steps\[1\] = 3 must be in \(0, 2\)"):
        teachers.Adr([0, -1], [1, 1], adr_steps=(0.5, 3))
    with pytest.raises(ValueError, match="adr_steps = .* 3 entries.* per task dimension \\(2\\)"):
        teachers.Adr([0, 0], [1, 1], adr_steps=(0.1, 0.1, 0.1))
    # One step per dimension, of any dimension.
    adr = teachers.Adr([0, 0, 0], [1, 1, 1], seed=1, adr_steps=(0.1, 0.1, 0.1), adr_queue=2,
                       adr_threshold=0.5)
    for _ in range(300):
        adr.update(adr.sample(), 1.0)
    assert np.ptp(np.array([adr.sample() for _ in range(300)]), axis=0).min() > 0.3


def test_errors_name_the_python_keywords_not_the_experiment_files_keys():
    def message(call):
        with pytest.raises(ValueError) as error:
            call()
        return str(error.value)

    text = message(lambda: teachers.AlpGmm([0, 0], [1, 1], fit_rate=0))
    assert "fit_rate = 0 must be >= 2" in text and "alp_gmm." not in text
    text = message(lambda: teachers.AlpGmm([0, 0], [1, 1], bootstrap=0))
    assert "bootstrap = 0 must be >= 1" in text and "alp_gmm." not in text
    for keyword in ("time_period", "reward_window"):
        text = message(lambda: teachers.In([0, 0], [1, 1], history=None, **{keyword: 0}))
        assert "%s = 0 must be >= 1" % keyword in text and "meta." not in text
        assert text.startswith("metaacl.teachers.In: ")  # the class, not "(in)"
    # The unknown-option error lists every option of that teacher.
    alp_gmm = teachers.AlpGmm.__new__(teachers.AlpGmm)
    text = message(lambda: teachers.Teacher.__init__(alp_gmm, [0, 0], [1, 1],
                                                     options={"fit_rat": 3}))
    assert "fit_rat is not an option" in text
    for keyword in ("random_ratio=", "fit_rate=", "bootstrap=", "k_max=", "criterion=",
                    "threads="):
        assert keyword in text
    again = teachers.Again.__new__(teachers.Again)
    text = message(lambda: teachers.Teacher.__init__(again, [0, 0], [1, 1], options={"x": 1}))
    for keyword in ("curriculum=", "random_ratio_low=", "reward_window=", "time_period=",
                    "relay_after=", "end_pool="):
        assert keyword in text
    random = teachers.Random.__new__(teachers.Random)
    assert "its options: none" in message(
        lambda: teachers.Teacher.__init__(random, [0, 0], [1, 1], options={"fit_rate": 10}))
    with pytest.raises(TypeError, match="base class"):
        teachers.Teacher([0, 0], [1, 1])


def test_a_wrong_argument_type_is_a_type_error_naming_the_argument():
    cases = [
        (lambda: teachers.AlpGmm([0, 0], [1, 1], fit_rate="250"), "fit_rate=.*str '250'"),
        (lambda: teachers.AlpGmm([0, 0], [1, 1], fit_rate=2.5), "fit_rate=.*float 2.5"),
        (lambda: teachers.AlpGmm([0, 0], [1, 1], random_ratio="0.1"), "random_ratio="),
        (lambda: teachers.AlpGmm([0, 0], [1, 1], criterion=1), "criterion="),
        (lambda: teachers.AlpGmm([0, 0], [1, 1], reward_range=(1,)), "reward_range="),
        (lambda: teachers.AlpGmm([0, 0], [1, 1], reward_range="ab"), "reward_range="),
        (lambda: teachers.AlpGmm("ab", [1, 1]), "low="),
        (lambda: teachers.AlpGmm([0, "a"], [1, 1]), r"low\[1\]"),
        (lambda: teachers.AlpGmm(None, [1, 1]), "low="),
        (lambda: teachers.AlpGmm([0, 0], [1, 1], names="ab"), "names="),
        (lambda: teachers.AlpGmm([0, 0], [1, 1], names=["a", 2]), r"names\[1\]"),
        (lambda: teachers.Adr([0, 0], [1, 1], adr_steps=0.1), "adr_steps="),
        (lambda: teachers.Adr([0, 0], [1, 1], initial_task="ab"), "initial_task="),
        (lambda: teachers.In([0, 0], [1, 1], history="classroom.db"), "history=.*metaacl.History"),
        (lambda: teachers.In([0, 0], [1, 1], history=None, knn=2.0), "knn="),
        (lambda: teachers.In([0, 0], [1, 1], history=None, trajectory="3"), "trajectory="),
        (lambda: teachers.AlpGmm([0, 0], [1, 1]).update("a task", 0.5), "task .*str 'a task'"),
        (lambda: teachers.AlpGmm([0, 0], [1, 1]).update([0.5, 0.5], None), "reward .*None"),
        (lambda: teachers.AlpGmm([0, 0], [1, 1]).update([0.5, 0.5], "1"), "reward .*str"),
        (lambda: teachers.AlpGmm([0, 0], [1, 1]).observe_kc({}), "kc must be"),
    ]
    for call, expected in cases:
        with pytest.raises(TypeError, match=expected) as error:
            call()
        assert "incompatible" not in str(error.value)  # not pybind11's signature dump


def test_seeds_names_and_reward_ranges_are_checked():
    with pytest.raises(TypeError, match="seed=.*float 1.7"):
        teachers.AlpGmm([0, 0], [1, 1], seed=1.7)  # was silently seed 1
    with pytest.raises(TypeError, match="seed="):
        teachers.Random([0, 0], [1, 1], seed="1")
    with pytest.raises(ValueError, match=r"seed = -1 must be an integer in \[0, 2\*\*64\)"):
        teachers.Random([0, 0], [1, 1], seed=-1)
    assert np.array_equal(teachers.Random([0], [1], seed=np.uint64(2 ** 64 - 1)).sample(),
                          teachers.Random([0], [1], seed=2 ** 64 - 1).sample())
    with pytest.raises(ValueError, match="names = .*'a' to dimensions 0 and 2"):
        teachers.Random([0, 0, 0], [1, 1, 1], names=["a", "b", "a"])
    with pytest.raises(ValueError, match=r"reward_range = \(1, 1\) must be \(low, high\)"):
        teachers.AlpGmm([0, 0], [1, 1], reward_range=(1, 1))
    # numpy scalars and arrays are numbers and sequences
    teacher = teachers.AlpGmm(np.zeros(2), np.ones(2, dtype=np.float32), seed=np.int64(3),
                              fit_rate=np.int32(100), random_ratio=np.float32(0.2))
    teacher.update(teacher.sample(), np.float32(0.5))


def test_k_max_criterion_and_threads_as_metaacl_train_has_them():
    def run(**options):
        teacher = teachers.AlpGmm([0, 0], [1, 1], seed=5, fit_rate=100, bootstrap=100, **options)
        rng = np.random.default_rng(1)
        tasks = []
        for _ in range(1200):
            task = teacher.sample()
            teacher.update(task, float(rng.uniform()) * task[0])
            tasks.append(task)
        return teacher, np.array(tasks)

    default, default_tasks = run()
    assert max(len(f["weights"]) for f in default.fits) > 3  # AIC over 2..10 picks more here
    small, _ = run(k_max=3)
    assert {len(f["weights"]) for f in small.fits} <= {2, 3}
    bic, _ = run(criterion="bic")
    assert [len(f["weights"]) for f in bic.fits] != [len(f["weights"]) for f in default.fits]
    # The CLI's defaults, and threads do not change the results.
    assert np.array_equal(run(k_max=10, criterion="aic", threads=1)[1], default_tasks)
    assert np.array_equal(run(threads=3)[1], default_tasks)
    with pytest.raises(ValueError, match=r"k_max = 1 must be in \[2, 50\]"):
        teachers.AlpGmm([0, 0], [1, 1], k_max=1)
    with pytest.raises(ValueError, match="criterion = aicc must be aic or bic"):
        teachers.AlpGmm([0, 0], [1, 1], criterion="aicc")
    with pytest.raises(ValueError, match="threads = -1 must be >= 0"):
        teachers.AlpGmm([0, 0], [1, 1], threads=-1)
    # AGAIN's and IN's ALP-GMM take them too.
    for kind in (teachers.Again, teachers.In):
        with pytest.raises(ValueError, match="k_max = 60"):
            kind([0, 0], [1, 1], history=None, k_max=60)


def test_origins_and_fits_cost_little_per_access():
    # A log of origins[-1] or fits[-1] every episode used to copy every record at each access.
    random = teachers.Random([0, 0], [1, 1], seed=1)
    for _ in range(50_000):
        random.sample()
    start = time.perf_counter()
    for _ in range(20_000):
        last = random.origins[-1]
    origins_seconds = time.perf_counter() - start
    assert last == teachers.ORIGIN_UNIFORM and len(random.origins) == 50_000
    teacher = teachers.AlpGmm([0, 0], [1, 1], seed=2, fit_rate=40, bootstrap=40)
    rng = np.random.default_rng(0)
    for _ in range(8000):
        task = teacher.sample()
        teacher.update(task, float(rng.uniform()))
    assert len(teacher.fits) == 200
    start = time.perf_counter()
    for _ in range(2000):
        episode = teacher.fits[-1]["episode"]
    fits_seconds = time.perf_counter() - start
    assert episode == 8000
    # Copies took 0.7 s and 2.4 s here; a view and cached dicts take about 0.02 s and 0.01 s.
    print("20,000 origins[-1]: %.3f s, 2,000 fits[-1]: %.3f s" % (origins_seconds, fits_seconds))
    assert origins_seconds < 0.25 and fits_seconds < 0.25, (origins_seconds, fits_seconds)


def test_origins_is_a_read_only_view_that_grows():
    teacher = teachers.AlpGmm([0, 0], [1, 1], seed=3, fit_rate=50, bootstrap=50)
    rng = np.random.default_rng(0)
    seen = []
    for i in range(3000):
        task = teacher.sample()
        teacher.update(task, float(rng.uniform()))
        if i % 700 == 0:
            seen.append(teacher.origins)
    origins = teacher.origins
    assert origins.dtype == np.int8 and len(origins) == 3000
    for earlier in seen:  # earlier views keep their values while the records grow
        assert np.array_equal(earlier, origins[:len(earlier)])
    assert set(origins[:50]) == {teachers.ORIGIN_UNIFORM}
    assert not origins.flags.writeable  # a view of the teacher's records
    with pytest.raises(ValueError):
        origins[0] = 2
    fits = teacher.fits
    assert len(fits) == 60 and fits[0] is teacher.fits[0]  # converted once
    assert fits is not teacher.fits  # a new list each time
    assert not fits[0]["means"][0].flags.writeable
    assert [f["episode"] for f in fits] == list(range(50, 3001, 50))
    assert teachers.Random([0], [1]).fits == [] and len(teachers.Random([0], [1]).origins) == 0


def test_toy_does_not_count_a_refused_episode():
    student = metaacl.envs.Toy("v1", 0)
    with pytest.raises(ValueError, match="outside"):
        student.train_episode([5.0, 5.0])
    assert student.episodes == 0


def test_a_teacher_shared_by_two_threads_serialises_their_calls():
    # The calls release the GIL; each takes the teacher's own lock, so two threads that sample
    # and update one ALP-GMM see a consistent teacher (this aborted on an internal check).
    import threading
    teacher = teachers.AlpGmm([0, 0], [1, 1], seed=3, fit_rate=20, bootstrap=20)
    errors = []

    def work():
        try:
            for _ in range(1500):
                teacher.update(teacher.sample(), 0.5)
                _ = teacher.origins[-1], teacher.fits[-1:] if teacher.fits else None
        except Exception as error:  # noqa: BLE001  (reported below)
            errors.append(error)

    threads = [threading.Thread(target=work) for _ in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert errors == []
    assert len(teacher.origins) == 3000
    # The fit schedule counts updates: as many fits as one thread's 3000 updates give.
    alone = teachers.AlpGmm([0, 0], [1, 1], seed=3, fit_rate=20, bootstrap=20)
    for _ in range(3000):
        alone.update(alone.sample(), 0.5)
    assert len(teacher.fits) == len(alone.fits) > 100


def test_infinite_returns_and_overflowing_bounds_are_refused():
    teacher = teachers.AlpGmm([0, 0], [1, 1], reward_range=(-150, 350))
    for reward in (math.inf, -math.inf):
        with pytest.raises(ValueError, match="reward -?inf is not finite"):
            teacher.update(teacher.sample(), reward)
    with pytest.raises(ValueError, match="width overflows a double"):
        teachers.Random([-1e308, 0], [1e308, 1])
