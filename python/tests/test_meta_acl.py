"""The paper's whole protocol with students trained in Python: a classroom taught by ALP-GMM
makes H, a new student's KC pre-test chooses an earlier student, AGAIN follows its curriculum."""
import math
import os
import pickle
import sqlite3
import struct
import subprocess
import sys

import numpy as np
import pytest

import metaacl
from metaacl import teachers

BUDGET, PRETEST = 20000, 4000


def train(teacher, student_type):
    """A toy student trained by `teacher` for BUDGET episodes (the pre-test at PRETEST goes to
    a teacher that awaits it): the teacher, the KC vectors at PRETEST and at the end, scores."""
    student = metaacl.envs.Toy("v1", student_type)
    scores, pretest_kc = [student.score()], None
    for episode in range(1, BUDGET + 1):
        task = teacher.sample()
        teacher.update(task, student.train_episode(task))
        if episode % PRETEST == 0:
            scores.append(student.score())
        if episode == PRETEST:
            pretest_kc = student.kc()
            if teacher.awaits_pretest:
                teacher.observe_kc(pretest_kc)
    return teacher, pretest_kc, student.kc(), scores


def train_classroom_student(student_type, seed):
    return train(teachers.AlpGmm([0, 0], [1, 1], seed=seed), student_type)


@pytest.fixture(scope="module")
def classroom():
    builder = metaacl.HistoryBuilder(pretest_at=PRETEST)
    for i in range(4):
        teacher, pretest_kc, final_kc, scores = train_classroom_student(i % 4, seed=10 + i)
        assert builder.add(teacher, pretest_kc, final_kc, scores, student_type=i % 4,
                           final_step=BUDGET) == i
    return builder


def test_history_selection_by_kc_random_and_ground_truth(classroom):
    history = classroom.build()
    assert len(history) == 4 and history.pretest_at == PRETEST
    assert len(history.eligible_ids) >= 2
    own = train_classroom_student(2, seed=99)[1]  # a type-2 student's KC at the pre-test
    chosen = history.select(own, k=1, method="kc")
    assert chosen["neighbours"] == [chosen["selected"]]
    assert history.select(own, method="ground-truth", student_type=2)["selected"] in (2,)
    assert history.select(own, method="random", seed=3)["selected"] in history.eligible_ids
    with pytest.raises(ValueError, match="student_type"):
        history.select(own, method="ground-truth")


def test_again_pretrains_selects_at_the_pretest_and_follows_the_niches(classroom):
    history = classroom.build()
    teacher = teachers.Again([0, 0], [1, 1], history=history, seed=5)
    student = metaacl.envs.Toy("v1", 1)
    assert teacher.awaits_pretest and teacher.choice["selected"] == -1
    for episode in range(1, BUDGET + 1):
        task = teacher.sample()
        teacher.update(task, student.train_episode(task))
        if episode == PRETEST:
            teacher.observe_kc(student.kc())
    assert not teacher.awaits_pretest
    assert teacher.choice["selected"] in history.eligible_ids
    origins = teacher.origins
    assert set(origins[:PRETEST]) <= {teachers.ORIGIN_UNIFORM, teachers.ORIGIN_ALP_GMM}
    assert (origins[PRETEST:] == teachers.ORIGIN_NICHE).mean() > 0.1  # IN's niches, after it
    assert student.score() > 0.0
    assert teacher.fits and teacher.fits[-1]["episode"] == BUDGET  # AGAIN's ALP-GMM fits
    follow = teachers.In([0, 0], [1, 1], history=history, trajectory=history.eligible_ids[0])
    assert not follow.awaits_pretest and follow.choice["selected"] == history.eligible_ids[0]
    follow.sample()
    assert follow.origins[-1] == teachers.ORIGIN_NICHE  # no pre-training


def test_a_stalled_in_r_student_relays_to_the_other_candidates(classroom):
    history = classroom.build()
    kc = train_classroom_student(1, seed=98)[1]

    def taught(relay_after):
        teacher = teachers.In([0, 0], [1, 1], history=history, seed=4, relay_after=relay_after)
        teacher.observe_kc(kc) if teacher.awaits_pretest else None
        for _ in range(3000):
            teacher.update(teacher.sample(), 0.0)  # never reaches a reward threshold
        return teacher.choice

    stalled = taught(100)
    others = set(history.eligible_ids) - {stalled["selected"]}
    assert stalled["relayed"] and set(stalled["relayed"]) == others  # every other one, once
    assert len(stalled["relayed"]) == len(others)
    assert taught(0)["relayed"] == []
    with pytest.raises(ValueError, match="relay_after"):
        teachers.In([0, 0], [1, 1], history=history, relay_after=100, curriculum="time")


def test_a_saved_history_loads_back_and_an_experiment_file_can_use_it(classroom, tmp_path):
    path = tmp_path / "classroom.db"
    classroom.save(str(path))
    loaded = metaacl.History.load(str(path))
    built = classroom.build()
    assert loaded.ids == built.ids and loaded.eligible_ids == built.eligible_ids
    assert loaded.scores() == pytest.approx(built.scores())
    assert loaded.pretest_at == PRETEST
    with pytest.raises(ValueError, match="exists"):
        classroom.save(str(path))
    with pytest.raises(ValueError, match="history="):
        teachers.Again([0, 0], [1, 1], history=None)
    with pytest.raises(TypeError):
        teachers.In([0, 0], [1, 1])  # history is a required keyword


@pytest.mark.skipif("METAACL_CLI" not in os.environ, reason="ctest gives the CLI's path")
def test_an_experiment_file_takes_the_saved_history(classroom, tmp_path):
    path = tmp_path / "python_classroom.db"
    classroom.save(str(path))
    config = tmp_path / "from_python.yaml"
    config.write_text(
        "name: from_python\nseed: 1\nbudget: %d\neval_every: %d\npretest_at: %d\n"
        "history: %s\ntest: {students: 2}\n"
        "conditions:\n  - {name: AGAIN-R, teacher: again}\n  - {name: ALP-GMM, teacher: alp-gmm}\n"
        % (BUDGET, PRETEST, PRETEST, path))
    result = subprocess.run([os.environ["METAACL_CLI"], "run", str(config), "--out",
                             str(tmp_path / "out")], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert "| AGAIN-R |" in result.stdout and "| ALP-GMM |" in result.stdout
    # The CLI's AGAIN-R chose, for each test student, what History.select chooses from the
    # same KC vector.
    database = sqlite3.connect(str(tmp_path / "out" / "experiment.db"))
    rows = database.execute("SELECT selected, pretest_kc FROM runs WHERE condition = 'AGAIN-R'")
    history = metaacl.History.load(str(path))
    checked = 0
    for selected, blob in rows:
        (size,) = struct.unpack_from("<I", blob)
        kc = np.frombuffer(blob, dtype="<f8", offset=4, count=size)
        assert history.select(kc, k=5)["selected"] == selected
        checked += 1
    assert checked == 2


def test_a_history_grows_with_the_students_again_and_in_teach(classroom):
    """An online history in your own loop: AGAIN's and IN's students join H as ALP-GMM's do,
    their C_raw from the ALP-GMM each runs (docs/beyond.md)."""
    builder = metaacl.HistoryBuilder(pretest_at=PRETEST)
    for i in range(2):
        teacher, pretest_kc, final_kc, scores = train_classroom_student(i, seed=30 + i)
        builder.add(teacher, pretest_kc, final_kc, scores, student_type=i, final_step=BUDGET)
    for i, kind in enumerate([teachers.Again, teachers.In]):
        teacher, pretest_kc, final_kc, scores = train(
            kind([0, 0], [1, 1], history=builder.build(), seed=40 + i), i)
        assert teacher.choice["selected"] in (0, 1)
        assert teacher.fits[-1]["episode"] == BUDGET  # IN's ALP-GMM fitted to the end too
        assert builder.add(teacher, pretest_kc, final_kc, scores, student_type=i,
                           final_step=BUDGET) == 2 + i
    grown = builder.build()
    assert len(grown) == 4
    assert set(grown.eligible_ids) >= {2, 3}
    with pytest.raises(ValueError, match="AlpGmm, Again or In"):
        builder.add(teachers.Random([0, 0], [1, 1]), pretest_kc, final_kc, scores,
                    final_step=BUDGET)


def test_again_and_in_refuse_a_history_of_another_task_space(classroom, tmp_path):
    # Niches recorded over [0, 1]^2 clipped into [0, 10] x [0, 1] would all be in one corner.
    built = classroom.build()
    classroom.save(tmp_path / "classroom.db")
    loaded = metaacl.History.load(tmp_path / "classroom.db")
    for history in (built, loaded):
        for kind in (teachers.Again, teachers.In):
            with pytest.raises(ValueError, match=r"history= .*recorded on the task space "
                               r"x0 in \[0, 1\], x1 in \[0, 1\], not this teacher's "
                               r"x0 in \[0, 10\], x1 in \[0, 1\]"):
                kind([0, 0], [10, 1], history=history)
            with pytest.raises(ValueError, match=r"x2 in \[0, 1\]"):
                kind([0, 0, 0], [1, 1, 1], history=history)
        teachers.Again([0, 0], [1, 1], names=["a", "b"], history=history)  # names may differ
        assert history.task_space["low"].tolist() == [0.0, 0.0]
        assert history.task_space["high"].tolist() == [1.0, 1.0]
        assert history.task_space["names"] == ["x0", "x1"]
    # A database saved before the space was recorded: only its dimension is known (its GMMs').
    older = sqlite3.connect(str(tmp_path / "classroom.db"))
    with older:
        older.execute("DELETE FROM config WHERE key = 'python_task_space'")
    older.close()
    unknown = metaacl.History.load(tmp_path / "classroom.db")
    assert unknown.task_space is None
    teachers.Again([0, 0], [10, 1], history=unknown)
    with pytest.raises(ValueError, match="recorded on a 2-dimensional task space, not this "
                                         "teacher's 3"):
        teachers.Again([0, 0, 0], [1, 1, 1], history=unknown)
    # A classroom holds the students of one task space.
    builder = metaacl.HistoryBuilder(pretest_at=PRETEST)
    teacher, pretest_kc, final_kc, scores = train_classroom_student(0, seed=10)
    builder.add(teacher, pretest_kc, final_kc, scores, final_step=BUDGET)
    with pytest.raises(ValueError, match=r"task space \(x0 in \[0, 2\], x1 in \[0, 1\]\) is not "
                       r"the first student's \(x0 in \[0, 1\], x1 in \[0, 1\]\)"):
        builder.add(teachers.AlpGmm([0, 0], [2, 1]), pretest_kc, final_kc, scores,
                    final_step=BUDGET)
    assert len(builder) == 1


@pytest.mark.skipif("METAACL_CLI" not in os.environ, reason="ctest gives the CLI's path")
def test_a_history_from_an_experiment_knows_its_env_task_space(tmp_path):
    config = tmp_path / "tiny.yaml"
    config.write_text("name: tiny\nseed: 1\nbudget: 3000\neval_every: 1000\npretest_at: 1000\n"
                      "classroom: {students: 2}\ntest: {students: 2}\n"
                      "conditions:\n  - {name: ALP-GMM, teacher: alp-gmm}\n")
    subprocess.run([os.environ["METAACL_CLI"], "run", str(config), "--out", str(tmp_path / "out")],
                   check=True, capture_output=True)
    history = metaacl.History.load(tmp_path / "out")
    with pytest.raises(ValueError, match=r"task space x in \[0, 1\], y in \[0, 1\]"):
        teachers.Again([0, 0], [2, 2], history=history)
    assert history.task_space["names"] == ["x", "y"]  # the toy env's


def test_trajectory_must_be_a_student_of_the_history(classroom):
    history = classroom.build()
    for bad in (999, -1, 4):
        with pytest.raises(ValueError, match="trajectory = %d is not a student of .*: its ids "
                                             "are 0 to 3" % bad):
            teachers.In([0, 0], [1, 1], history=history, trajectory=bad)
    assert teachers.In([0, 0], [1, 1], history=history, trajectory=3).choice["selected"] == 3
    with pytest.raises(ValueError, match="metaacl.teachers.Again: pretest_at = 0 must be >= 1"):
        teachers.Again([0, 0], [1, 1], history=history, pretest_at=0)
    # As in the experiment files: one trajectory leaves no other candidate to relay to or pool.
    for option in ("relay_after", "end_pool"):
        with pytest.raises(ValueError, match="%s = 10 does not apply with trajectory=" % option):
            teachers.Again([0, 0], [1, 1], history=history, trajectory=0, **{option: 10})


def test_history_builder_add_refuses_what_a_database_cannot_hold(classroom, tmp_path):
    builder = metaacl.HistoryBuilder(pretest_at=PRETEST)
    teacher, pretest_kc, final_kc, scores = train_classroom_student(0, seed=10)
    bad_kc = np.array(pretest_kc, dtype=float)
    bad_kc[7] = np.nan
    cases = [
        (dict(scores=[0.0, math.nan, 1.0]), r"scores\[1\] = nan is not finite"),
        (dict(scores=[0.0, math.inf]), r"scores\[1\] = inf is not finite"),
        (dict(pretest_kc=bad_kc), r"pretest_kc\[7\] = nan is not finite"),
        (dict(final_kc=-np.inf * np.ones_like(final_kc)), r"final_kc\[0\] = -inf is not finite"),
    ]
    for change, expected in cases:
        arguments = dict(teacher=teacher, pretest_kc=pretest_kc, final_kc=final_kc,
                         scores=scores, final_step=BUDGET)
        arguments.update(change)
        with pytest.raises(ValueError, match=expected):
            builder.add(**arguments)
    assert len(builder) == 0
    with pytest.raises(TypeError, match="HistoryBuilder.add: teacher must be a metaacl.teachers "
                                        "teacher .*str 'AlpGmm'"):
        builder.add("AlpGmm", pretest_kc, final_kc, scores, final_step=BUDGET)
    with pytest.raises(TypeError, match="HistoryBuilder.add: scores must be a sequence"):
        builder.add(teacher, pretest_kc, final_kc, 3.0, final_step=BUDGET)
    builder.add(teacher, pretest_kc, final_kc, np.array(scores), final_step=BUDGET)
    # save('') wrote nowhere (SQLite's temporary database) and said nothing.
    with pytest.raises(ValueError, match="HistoryBuilder.save: path is empty"):
        builder.save("")
    with pytest.raises(ValueError, match="the folder .*missing.* does not exist"):
        builder.save(tmp_path / "missing" / "h.db")
    assert os.listdir(tmp_path) == []


def test_history_and_builder_arguments_of_the_wrong_type_are_named(classroom, tmp_path):
    # pybind11 answered these with its list of signatures ("incompatible function arguments"),
    # a NaN KC vector was accepted by select(), a seed or student type of 1.7 became 1, and
    # save() over a dangling symlink replaced the link (the file it names never written).
    history = classroom.build()
    kc = train_classroom_student(0, seed=10)[1]
    for call, error, expected in [
        (lambda: metaacl.History.load(5), TypeError,
         "History.load: path must be a str or os.PathLike, not int 5"),
        (lambda: history.select("x"), TypeError, "History.select: kc must be a 1-D array"),
        (lambda: history.select(kc * np.nan), ValueError, r"History.select: kc\[0\] = nan"),
        (lambda: history.select(kc, k=2**40), ValueError, "History.select: k = 1099511627776"),
        (lambda: history.select(kc, seed=-1), ValueError, "History.select: seed = -1"),
        (lambda: history.select(kc, seed=1.7), TypeError, "History.select: seed must be an int"),
        (lambda: history.select(kc, method=3), TypeError, "History.select: method must be a str"),
        (lambda: metaacl.HistoryBuilder(pretest_at=1.5), TypeError,
         "HistoryBuilder\\(\\): pretest_at must be an int, not float 1.5"),
        (lambda: classroom.add(None, kc, kc, [0.0], final_step="x"), TypeError,
         "HistoryBuilder.add: final_step must be an int, not str 'x'"),
        (lambda: classroom.save(None), TypeError, "HistoryBuilder.save: path must be a str"),
        (lambda: metaacl.train_seeds(-1), ValueError, "train_seeds: seed = -1"),
        (lambda: metaacl.envs.Toy("v1", 1.7), TypeError,
         "Toy\\(\\): student_type must be an int, not float 1.7"),
        (lambda: metaacl.envs.Toy("v1", 0).train_episode("ab"), TypeError,
         "train_episode\\(\\): task must be a 1-D array"),
    ]:
        with pytest.raises(error, match=expected) as raised:
            call()
        assert "incompatible" not in str(raised.value)
    assert history.select(kc, k=np.int64(2))["neighbours"]  # numpy integers are ints
    link = tmp_path / "h.db"
    link.symlink_to(tmp_path / "elsewhere.db")
    with pytest.raises(ValueError, match="h.db exists \\(a symlink\\)"):
        classroom.save(link)
    assert sorted(os.listdir(tmp_path)) == ["h.db"] and link.is_symlink()
    with pytest.raises(ValueError, match="HistoryBuilder.save: cannot write /proc/h.db"):
        classroom.save("/proc/h.db")


SAVE_WITH_A_FILE_SIZE_LIMIT = """
import os, resource, signal, sys
import metaacl
from metaacl import teachers
builder = metaacl.HistoryBuilder(pretest_at=100)
for seed in range(3):
    teacher = teachers.AlpGmm([0, 0], [1, 1], seed=seed, fit_rate=20, bootstrap=20)
    student = metaacl.envs.Toy("v1", 0)
    for _ in range(400):
        task = teacher.sample()
        teacher.update(task, student.train_episode(task))
    builder.add(teacher, student.kc(), student.kc(), [0.0, student.score()], final_step=400)
builder.save(sys.argv[1] + "/whole.db")
size = os.path.getsize(sys.argv[1] + "/whole.db")
# Writes past 3/4 of that size fail (EFBIG): the disk fills up in the middle of save().
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
resource.setrlimit(resource.RLIMIT_FSIZE, (size * 3 // 4, resource.RLIM_INFINITY))
try:
    builder.save(sys.argv[1] + "/cut.db")
except Exception as error:
    print("failed:", error)
"""


def test_a_save_that_fails_half_way_leaves_no_file(tmp_path):
    script = tmp_path / "save.py"
    script.write_text(SAVE_WITH_A_FILE_SIZE_LIMIT)
    out = tmp_path / "out"
    out.mkdir()
    result = subprocess.run([sys.executable, str(script), str(out)], capture_output=True,
                            text=True, env=dict(os.environ))
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("failed:"), result.stdout
    assert sorted(os.listdir(out)) == ["whole.db"]  # no cut.db, no temporary file
    assert len(metaacl.History.load(out / "whole.db")) == 3


def test_a_pickled_teacher_finds_its_history_from_another_directory(classroom, tmp_path,
                                                                     monkeypatch):
    classroom.save(tmp_path / "h.db")
    monkeypatch.chdir(tmp_path)
    history = metaacl.History.load("h.db")  # a relative path
    teacher = teachers.In([0, 0], [1, 1], history=history, trajectory=history.eligible_ids[0],
                          seed=2)
    for _ in range(100):
        teacher.update(teacher.sample(), 0.5)
    data = pickle.dumps(teacher)
    (tmp_path / "elsewhere").mkdir()
    monkeypatch.chdir(tmp_path / "elsewhere")
    restored = pickle.loads(data)
    assert np.array_equal(restored.sample(), teacher.sample())
    assert history.path == str(tmp_path / "h.db")  # absolute


def test_history_load_refuses_every_file_that_is_not_a_history_with_a_value_error(tmp_path):
    (tmp_path / "garbage.db").write_bytes(b"x" * 5000)
    (tmp_path / "empty.db").write_bytes(b"")
    os.mkfifo(tmp_path / "fifo.db")
    (tmp_path / "folder").mkdir()
    other = sqlite3.connect(tmp_path / "other.db")
    other.execute("CREATE TABLE t (x)")
    other.commit()
    other.close()
    for name, says in [("missing.db", "does not exist"), ("garbage.db", "not a readable"),
                       ("empty.db", "not a metaacl experiment database"),
                       ("fifo.db", "is a FIFO"), ("folder", "holds no experiment"),
                       ("other.db", "not a metaacl experiment database")]:
        with pytest.raises(ValueError, match=says):
            metaacl.History.load(tmp_path / name)


def test_a_pickled_teacher_refuses_a_history_swapped_since(classroom, tmp_path):
    classroom.save(tmp_path / "h.db")
    history = metaacl.History.load(tmp_path / "h.db")
    teacher = teachers.In([0, 0], [1, 1], history=history, trajectory=history.eligible_ids[0],
                          seed=2)
    for _ in range(50):
        teacher.update(teacher.sample(), 0.5)
    data = pickle.dumps(teacher)
    other = metaacl.HistoryBuilder(pretest_at=PRETEST)  # the same students but one, retrained
    for i in range(4):
        if i != 3:
            other.add(*train_classroom_student(i % 4, seed=10 + i), student_type=i % 4,
                      final_step=BUDGET)
    (tmp_path / "h.db").unlink()
    other.save(tmp_path / "h.db")
    with pytest.raises(ValueError, match="the log of a teacher built otherwise"):
        pickle.loads(data)
