"""metaacl.tensorboard: an experiment folder exported as TensorBoard event files (read back with
tensorboard's own EventAccumulator and checked against the database, `metaacl report --json`
and `metaacl history --json`), the refusals that leave nothing written, and the SB3 callback
TeacherLogger in a short PPO run through metaacl.gym."""
import json
import os
import sqlite3
import struct
import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("tensorboard")
from tensorboard.backend.event_processing import event_accumulator as ea  # noqa: E402

import metaacl  # noqa: E402
from metaacl import teachers  # noqa: E402
from metaacl import tensorboard as tb  # noqa: E402

CLI = os.environ.get("METAACL_CLI",
                     str(Path(__file__).resolve().parents[2] / "build" / "metaacl"))
PACKAGE = str(Path(metaacl.__file__).resolve().parent.parent)  # what PYTHONPATH gives

TINY = """\
name: tiny
budget: 12000
eval_every: 3000
pretest_at: 3000
classroom: {students: 4, types: each}
test: {students: 3}
conditions:
  - {name: AGAIN-R, teacher: again}
  - {name: ALP-GMM, teacher: alp-gmm}
  - {name: Random, teacher: random}
"""
CONDITIONS = ["AGAIN-R", "ALP-GMM", "Random"]
STUDENTS = 3
IMAGE_SHAPE = (tb.IMAGE_PLOT_SIZE + 2 * 12 + 8 + 12, tb.IMAGE_PLOT_SIZE + 2 * 12, 3)

needs_cli = pytest.mark.skipif(not os.access(CLI, os.X_OK), reason="no metaacl CLI at " + CLI)


def run_module(*args, **kwargs):
    env = dict(os.environ, PYTHONPATH=PACKAGE, METAACL_CLI=CLI)
    return subprocess.run([sys.executable, "-m", "metaacl.tensorboard", *map(str, args)],
                          env=env, capture_output=True, text=True, **kwargs)


def accumulate(logdir):
    accumulator = ea.EventAccumulator(str(logdir), size_guidance={
        ea.SCALARS: 0, ea.IMAGES: 0, ea.HISTOGRAMS: 0, ea.TENSORS: 0})
    accumulator.Reload()
    return accumulator


def by_step(accumulator, tag):
    return {e.step: e.value for e in accumulator.Scalars(tag)}


def decode_png(data):
    """(H, W, C) uint8 from PNG bytes: Pillow when installed, else zlib (8-bit, no filter)."""
    try:
        import io

        from PIL import Image
        return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"))
    except ImportError:
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
        pos, idat = 8, b""
        while pos < len(data):
            (length,), kind = struct.unpack(">I", data[pos:pos + 4]), data[pos + 4:pos + 8]
            body = data[pos + 8:pos + 8 + length]
            if kind == b"IHDR":
                width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            elif kind == b"IDAT":
                idat += body
            pos += 12 + length
        assert depth == 8 and colour == 2
        rows = np.frombuffer(zlib.decompress(idat), np.uint8).reshape(height, 1 + 3 * width)
        assert not rows[:, 0].any()
        return rows[:, 1:].reshape(height, width, 3)


@pytest.fixture(scope="module")
def experiment(tmp_path_factory):
    if not os.access(CLI, os.X_OK):
        pytest.skip("no metaacl CLI at " + CLI)
    work = tmp_path_factory.mktemp("experiment")
    (work / "tiny.yaml").write_text(TINY)
    subprocess.run([CLI, "run", str(work / "tiny.yaml"), "--out", str(work / "tiny"), "--jobs",
                    "2", "--quiet", "--no-plots"], check=True, stdout=subprocess.DEVNULL)
    return work / "tiny"


@pytest.fixture(scope="module")
def exported(experiment, tmp_path_factory):
    logdir = tmp_path_factory.mktemp("logs") / "tiny"
    result = run_module(experiment, "--logdir", logdir)
    assert result.returncode == 0, result.stderr
    assert "wrote %s" % logdir in result.stderr  # progress on stderr
    return logdir, accumulate(logdir)


def test_tags(exported):
    _, acc = exported
    tags = acc.Tags()
    scalars = set(tags["scalars"])
    for c in CONDITIONS:
        for name in ("mean", "mean_plus_sem", "mean_minus_sem"):
            assert "curve/%s/%s" % (c, name) in scalars
        for i in range(STUDENTS):
            assert "student/%s/%d" % (c, i) in scalars
        for name in ("mean", "std", "sem", "n"):
            assert "final_score/%s/%s" % (c, name) in scalars
        assert "final_scores/%s" % c in tags["histograms"]
        assert "task_sampling/%s" % c in tags["images"]
        assert "task_sampling_legend/%s" % c in tags["tensors"]
    assert {"classroom/curve/mean", "classroom/student/0", "classroom/final_score/mean"} <= scalars
    for s in range(4):
        for name in ("max_lp", "mean_lp", "gaussians", "reward_mean", "gaussian_0"):
            assert "alp/classroom/%d/%s" % (s, name) in scalars
    assert "experiment/config" in tags["tensors"]
    # The Custom Scalars layout: a margin chart of mean ± sem per condition.
    from tensorboard.plugins.custom_scalar import layout_pb2
    layout = layout_pb2.Layout.FromString(
        acc.Tensors("custom_scalars__config__")[0].tensor_proto.string_val[0])
    margins = {chart.title: chart.margin.series[0] for category in layout.category
               for chart in category.chart if chart.HasField("margin")}
    assert set(margins) == set(CONDITIONS)
    assert margins["Random"].upper == "curve/Random/mean_plus_sem"


def test_curves_are_the_students_mean(exported, experiment):
    _, acc = exported
    db = sqlite3.connect(str(experiment / "experiment.db"))
    for c in CONDITIONS:
        mean = by_step(acc, "curve/%s/mean" % c)
        plus, minus = by_step(acc, "curve/%s/mean_plus_sem" % c), by_step(
            acc, "curve/%s/mean_minus_sem" % c)
        students = [by_step(acc, "student/%s/%d" % (c, i)) for i in range(STUDENTS)]
        assert sorted(mean) == [0, 3000, 6000, 9000, 12000]
        for step in mean:
            scores = np.array([s[step] for s in students], dtype=np.float64)
            sem = scores.std(ddof=1) / np.sqrt(scores.size)
            assert mean[step] == pytest.approx(scores.mean(), rel=1e-6, abs=1e-5)
            assert plus[step] == pytest.approx(scores.mean() + sem, rel=1e-6, abs=1e-5)
            assert minus[step] == pytest.approx(scores.mean() - sem, rel=1e-6, abs=1e-5)
        # Each student's curve is the database's.
        for i in range(STUDENTS):
            stored = dict(db.execute("SELECT step, score FROM curves WHERE phase = 'test' AND "
                                     "condition = ? AND student = ?", (c, i)).fetchall())
            assert students[i] == pytest.approx(stored, abs=1e-5)
    # Some learning happened, so the comparison is not of zeros only.
    assert max(by_step(acc, "curve/ALP-GMM/mean").values()) > 0


def test_final_scores_match_the_report(exported, experiment):
    _, acc = exported
    report = json.loads(subprocess.run([CLI, "report", str(experiment), "--json", "--no-plots"],
                                       check=True, capture_output=True, text=True).stdout)
    for c in CONDITIONS:
        expected = report["conditions"][c]
        (mean,) = acc.Scalars("final_score/%s/mean" % c)
        assert mean.step == 12000
        assert mean.value == pytest.approx(expected["mean"], rel=1e-6, abs=1e-5)
        assert acc.Scalars("final_score/%s/std" % c)[0].value == pytest.approx(
            expected["std"], rel=1e-5, abs=1e-5)
        assert acc.Scalars("final_score/%s/n" % c)[0].value == expected["n"] == STUDENTS
        (histogram,) = acc.Histograms("final_scores/%s" % c)
        assert histogram.histogram_value.num == STUDENTS
        assert histogram.histogram_value.sum == pytest.approx(expected["mean"] * STUDENTS)
        assert sum(histogram.histogram_value.bucket) == STUDENTS


def test_task_sampling_images(exported, experiment):
    _, acc = exported
    db = sqlite3.connect(str(experiment / "experiment.db"))
    for c in CONDITIONS:
        (image,) = acc.Images("task_sampling/%s" % c)
        pixels = decode_png(image.encoded_image_string)
        assert pixels.shape == IMAGE_SHAPE
        assert (image.height, image.width) == IMAGE_SHAPE[:2]
        # The tasks are drawn: many coloured (not white or grey) pixels in the plotting area.
        area = pixels[12:12 + tb.IMAGE_PLOT_SIZE, 12:12 + tb.IMAGE_PLOT_SIZE].astype(int)
        coloured = (area.max(axis=2) - area.min(axis=2)) > 40
        (blob,) = db.execute("SELECT data FROM samples WHERE condition = ?", (c,)).fetchone()
        (count,) = struct.unpack_from("<I", blob)
        assert count == 1200  # every 10th of 12000 episodes
        assert coloured.sum() > count


def test_task_sampling_image_places_tasks():
    # One task in each corner, of episodes 0 and 10: purple bottom left, yellow top right.
    image = tb.task_sampling_image([0.0, 1.0], [0.0, 1.0], [0, 10], [1, 1], [0, 0], [1, 1],
                                   size=64)
    assert image.shape == (64 + 44, 64 + 24, 3)
    assert tuple(image[12 + 63 - 1, 12 + 1]) == (68, 1, 84)
    assert tuple(image[12 + 1, 12 + 63 - 1]) == (253, 231, 37)
    assert decode_png(tb.encode_png(image)).tolist() == image.tolist()


def test_alp_per_gaussian_is_the_historys(exported, experiment):
    _, acc = exported
    history = json.loads(subprocess.run([CLI, "history", str(experiment), "--json"], check=True,
                                        capture_output=True, text=True).stdout)
    for trajectory in history["trajectories"]:
        prefix = "alp/classroom/%d" % trajectory["student"]
        fits = trajectory["fits"]
        assert fits
        gaussians, max_lp = by_step(acc, prefix + "/gaussians"), by_step(acc, prefix + "/max_lp")
        mean_lp, first = by_step(acc, prefix + "/mean_lp"), by_step(acc, prefix + "/gaussian_0")
        assert sorted(gaussians) == [fit["episode"] for fit in fits]
        for fit in fits:
            lps = [g["mean"][-1] for g in fit["gaussians"]]
            step = fit["episode"]
            assert gaussians[step] == len(lps) >= 2
            assert max_lp[step] == pytest.approx(max(lps), rel=1e-6, abs=1e-7)
            assert mean_lp[step] == pytest.approx(np.mean(lps), rel=1e-6, abs=1e-7)
            assert first[step] == pytest.approx(lps[0], rel=1e-6, abs=1e-7)
            assert max_lp[step] >= mean_lp[step]


def test_help():
    result = run_module("--help")
    assert result.returncode == 0
    assert "--logdir" in result.stdout and "--overwrite" in result.stdout


def leftovers(parent):
    return sorted(p.name for p in parent.iterdir()) if parent.exists() else []


@needs_cli
def test_bad_dirs_are_refused_naming_them(tmp_path, experiment):
    out = tmp_path / "out"
    out.mkdir()
    not_experiment = tmp_path / "plain"
    not_experiment.mkdir()
    damaged = tmp_path / "damaged"
    damaged.mkdir()
    (damaged / "experiment.db").write_bytes(b"this is not a database" * 100)
    other = tmp_path / "other"  # a SQLite database, not metaacl's
    other.mkdir()
    sqlite3.connect(str(other / "experiment.db")).execute("CREATE TABLE t (x)").connection.close()
    # A real experiment whose database was cut in half.
    cut = tmp_path / "cut"
    cut.mkdir()
    data = (experiment / "experiment.db").read_bytes()
    (cut / "experiment.db").write_bytes(data[:len(data) // 2])
    cases = [(tmp_path / "missing", "does not exist"), (not_experiment, "no experiment.db"),
             (damaged, "damaged"), (other, "not an experiment folder"), (cut, "damaged")]
    for folder, words in cases:
        result = run_module(folder, "--logdir", out / "logs")
        assert result.returncode == 1, (folder, result.stderr)
        assert str(folder) in result.stderr and words in result.stderr, result.stderr
        assert "Traceback" not in result.stderr
        assert leftovers(out) == [], (folder, leftovers(out))
        with pytest.raises(tb.ExportError, match=str(folder)):
            tb.write_experiment(folder, out / "logs")
        assert leftovers(out) == []


def test_existing_logdir_and_overwrite(tmp_path, experiment):
    logdir = tmp_path / "logs"
    logdir.mkdir()
    (logdir / "old.txt").write_text("old")
    result = run_module(experiment, "--logdir", logdir, "--no-fits", "--quiet")
    assert result.returncode == 1
    assert "--overwrite" in result.stderr and str(logdir) in result.stderr
    assert leftovers(logdir) == ["old.txt"]
    # What an export killed with SIGKILL left beside it: removed by the next one.
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True).stdout.strip()
    (tmp_path / (".logs.metaacl-tensorboard-%s-0a1b2c3d" % dead)).mkdir()
    counts = tb.write_experiment(experiment, logdir, overwrite=True, fits=False)
    assert counts["fits"] == 0 and counts["images"] == len(CONDITIONS)
    assert [p.name.startswith("events.out.tfevents.") for p in logdir.iterdir()] == [True]
    assert leftovers(tmp_path) == ["logs"]  # no staging folder left beside it
    # The experiment folder itself is never replaced.
    with pytest.raises(tb.ExportError, match="another folder"):
        tb.write_experiment(experiment, experiment.parent, overwrite=True)


def test_an_interrupted_export_leaves_nothing(tmp_path, experiment, monkeypatch):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(tb, "_write_fits", interrupted)  # after the curves and images
    with pytest.raises(KeyboardInterrupt):
        tb.write_experiment(experiment, tmp_path / "logs", cli=CLI)
    assert leftovers(tmp_path) == []


def test_import_needs_neither_sb3_nor_torch():
    code = ("import sys; sys.modules['stable_baselines3'] = None\n"
            "import metaacl.tensorboard as t\n"
            "assert 'torch' not in sys.modules and 'tensorboard' not in sys.modules\n"
            "try:\n    t.TeacherLogger\nexcept ImportError:\n    print('lazy')\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            env=dict(os.environ, PYTHONPATH=PACKAGE))
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "lazy"


# --- TeacherLogger ---------------------------------------------------------------------------

def test_teacher_logger_in_ppo(tmp_path):
    gym = pytest.importorskip("gymnasium")
    pytest.importorskip("stable_baselines3")
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv

    from metaacl.gym import CurriculumVecEnv, TaskSlot

    teacher = teachers.AlpGmm([0, 0], [1, 1], seed=1, fit_rate=40, bootstrap=40)
    venv = CurriculumVecEnv(DummyVecEnv([lambda: TaskSlot(gym.make("metaacl/Toy-v0"))] * 2),
                            teacher)
    model = PPO("MlpPolicy", venv, n_steps=32, batch_size=32, n_epochs=1, seed=1, device="cpu",
                policy_kwargs=dict(net_arch=[8]), tensorboard_log=str(tmp_path))
    logger = tb.TeacherLogger(venv, log_every=64)
    assert logger.teacher is teacher
    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # tiny networks: faster, and steady on a busy machine
    try:
        model.learn(total_timesteps=256, callback=logger, tb_log_name="ppo")
    finally:
        torch.set_num_threads(threads)
    (run,) = tmp_path.iterdir()
    acc = accumulate(run)
    scalars = set(acc.Tags()["scalars"])
    expected = {"teacher/tasks_sampled", "teacher/episodes", "teacher/task_mean/x0",
                "teacher/task_mean/x1", "teacher/last_return", "teacher/fits",
                "teacher/gaussians", "teacher/alp_mean", "teacher/alp_max",
                "teacher/origin/uniform", "teacher/origin/alp_gmm"}
    assert expected <= scalars, expected - scalars
    assert "time/fps" in scalars  # SB3's own values beside them
    last = {tag: acc.Scalars(tag)[-1] for tag in expected}
    assert {event.step for event in last.values()} == {256}
    # Toy-v0 episodes are one step: 256 episodes heard; the reset sampled each sub-env's first
    # task and its next one (SB3 resets a sub-env inside the step that ends its episode).
    tasks, rewards = teacher._updates()
    assert last["teacher/episodes"].value == len(rewards) == 256
    assert last["teacher/tasks_sampled"].value == len(teacher.origins) == 256 + 2 * 2
    assert last["teacher/last_return"].value == pytest.approx(rewards[-1], abs=1e-6)
    recent = tasks[-100:].mean(axis=0)
    assert last["teacher/task_mean/x0"].value == pytest.approx(recent[0], abs=1e-5)
    assert last["teacher/task_mean/x1"].value == pytest.approx(recent[1], abs=1e-5)
    final_alps = teacher.fits[-1]["mean_alps"]
    assert last["teacher/fits"].value == len(teacher.fits) == (256 - 40) // 40 + 1
    assert last["teacher/gaussians"].value == len(final_alps) >= 2
    assert last["teacher/alp_max"].value == pytest.approx(max(final_alps), rel=1e-5, abs=1e-7)
    assert last["teacher/alp_max"].value >= last["teacher/alp_mean"].value >= 0
    # Logged along the way too, every 64 timesteps.
    steps = [e.step for e in acc.Scalars("teacher/tasks_sampled")]
    assert steps[:4] == [64, 128, 192, 256]


def test_teacher_logger_finds_the_teacher_and_its_updates():
    gym = pytest.importorskip("gymnasium")
    pytest.importorskip("stable_baselines3")
    from metaacl.gym import CurriculumWrapper

    teacher = teachers.AlpGmm([0, 0], [1, 1], names=["a", "b"], seed=2, fit_rate=50, bootstrap=50)
    wrapped = gym.wrappers.RecordEpisodeStatistics(
        CurriculumWrapper(gym.make("metaacl/Toy-v0"), teacher))
    assert tb.TeacherLogger(wrapped).teacher is teacher
    assert tb.TeacherLogger(teacher).teacher is teacher
    with pytest.raises(TypeError, match="metaacl teacher"):
        tb.TeacherLogger(object())
    with pytest.raises(ValueError, match="log_every"):
        tb.TeacherLogger(teacher, log_every=0)
    # Driven outside SB3's infos: the values come from the teacher's own record.
    student = metaacl.envs.Toy("v1", student_type=1)
    heard = []
    for _ in range(230):
        task = teacher.sample()
        heard.append((task, student.train_episode(task)))
        teacher.update(*heard[-1])
    values = tb.TeacherLogger(teacher, window=20).values()
    assert values["teacher/tasks_sampled"] == values["teacher/episodes"] == 230
    assert values["teacher/last_return"] == pytest.approx(heard[-1][1])
    recent = np.mean([task for task, _ in heard[-20:]], axis=0)
    assert values["teacher/task_mean/a"] == pytest.approx(recent[0])
    assert values["teacher/task_mean/b"] == pytest.approx(recent[1])
    assert values["teacher/fits"] == 4
    assert values["teacher/gaussians"] == len(teacher.fits[-1]["mean_alps"])
    shares = [values["teacher/origin/%s" % o] for o in ("uniform", "alp_gmm", "niche")]
    assert sum(shares) == pytest.approx(1.0) and shares[2] == 0
    # A teacher without GMM fits logs no Gaussians.
    random = teachers.Random([0, 0], [1, 1])
    random.update(random.sample(), 0.5)
    values = tb.TeacherLogger(random).values()
    assert values["teacher/episodes"] == 1 and "teacher/gaussians" not in values
