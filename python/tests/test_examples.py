"""The deep-RL examples of examples/python run at their quickest settings, each in a subprocess of
this interpreter: CleanRL-style SAC under CurriculumVectorWrapper (its CSV, the same numbers with
SyncVectorEnv as with AsyncVectorEnv) and the Meta-ACL protocol with SB3 students (the table,
AGAIN's choice, the history it saved)."""
import csv
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("gymnasium")
pytest.importorskip("torch")

import metaacl  # noqa: E402

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "python"

if "asan" in os.environ.get("LD_PRELOAD", ""):
    pytest.skip("PyTorch under the sanitizers' LD_PRELOAD takes minutes; the other tests run "
                "metaacl's code under them", allow_module_level=True)


def run_example(name, *arguments, cwd):
    """Runs examples/python/NAME with this interpreter; its stdout (it must exit with 0)."""
    environment = dict(os.environ)
    # The metaacl this test imported first: the example runs against the same build.
    here = str(Path(metaacl.__file__).resolve().parent.parent)
    paths = [here] + [p for p in environment.get("PYTHONPATH", "").split(os.pathsep) if p]
    environment["PYTHONPATH"] = os.pathsep.join(paths)
    result = subprocess.run([sys.executable, str(EXAMPLES / name), *arguments], cwd=cwd,
                            env=environment, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, "%s failed:\n%s\n%s" % (name, result.stdout, result.stderr)
    return result.stdout


def test_cleanrl_sac_writes_its_evaluations_the_same_with_sync_and_async_envs(tmp_path):
    quickest = ["--quick", "--num-envs", "2", "--total-timesteps", "1600", "--learning-starts",
                "400", "--eval-every", "800", "--eval-tasks", "2"]
    tables = {}
    for vector in ("sync", "async"):
        path = tmp_path / ("%s.csv" % vector)
        out = run_example("cleanrl_sac_curriculum.py", *quickest, "--vector", vector,
                          "--csv", str(path), cwd=tmp_path)
        assert "2 %s sub-envs" % vector in out
        assert out.count("test score") == 2 and "done: 1600 steps" in out
        with open(path, newline="") as file:
            tables[vector] = list(csv.DictReader(file))
    rows = tables["sync"]
    assert [int(row["global_step"]) for row in rows] == [800, 1600]
    for row in rows:
        assert math.isfinite(float(row["test_return"])) and math.isfinite(float(row["qf_loss"]))
        assert 0.0 <= float(row["test_score"]) <= 100.0
    assert 0 < int(rows[0]["episodes"]) < int(rows[1]["episodes"])  # the teacher heard them
    assert int(rows[1]["teacher_fits"]) >= 1
    # Every teacher call is made in this process, in sub-env order: the same run either way.
    assert tables["async"] == rows


def test_sb3_meta_acl_builds_h_and_again_chooses_an_earlier_student(tmp_path):
    pytest.importorskip("stable_baselines3")
    saved = tmp_path / "classroom.db"
    out = run_example("sb3_meta_acl.py", "--tiny", "--save-history", str(saved), cwd=tmp_path)
    kept = re.search(r"H: 3 students, (\d+) kept by the classroom filter \[([\d, ]*)\]", out)
    assert kept and int(kept.group(1)) >= 1, out
    eligible = [int(i) for i in kept.group(2).split(",")]
    assert "| student | body | teacher | AGAIN's choice |" in out
    table = [line.split("|")[1:-1] for line in out.splitlines() if line.startswith("| ")]
    rows = [[cell.strip() for cell in row] for row in table[1:]]
    assert [row[0] for row in rows] == ["classroom 0", "classroom 1", "classroom 2", "new 0",
                                        "new 0"]
    assert [row[1] for row in rows] == ["walker", "short-walker", "walker", "walker", "walker"]
    again = next(row for row in rows if row[2] == "AGAIN")
    assert int(again[3]) in eligible  # the choice, made at K_pre, among the students H kept
    assert re.search(r"chose classroom student %s of neighbours" % again[3], out)
    followed = re.search(r"(\d+) % of its (\d+) tasks after K_pre from that student", out)
    assert followed and int(followed.group(1)) > 0  # it switched to that curriculum
    for row in rows:
        assert 0.0 <= float(row[6]) <= 100.0 and math.isfinite(float(row[7]))
    assert "AGAIN    mean test return" in out and "ALP-GMM  mean test return" in out
    # The saved H loads back, with the classroom and its pre-test step.
    history = metaacl.History.load(str(saved))
    assert len(history) == 3 and history.pretest_at == 600
    assert list(history.eligible_ids) == eligible
