"""The paper's whole protocol with students trained in Python: a classroom taught by ALP-GMM
makes H, a new student's KC pre-test chooses an earlier student, AGAIN follows its curriculum."""
import os
import sqlite3
import struct
import subprocess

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
