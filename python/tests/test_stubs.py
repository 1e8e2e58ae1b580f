"""The type stubs (.pyi) agree with the module: mypy's stubtest finds no difference, and mypy
finds no error in correct user code."""
import os
import pathlib
import re
import subprocess
import sys
import textwrap

import pytest

import metaacl

pytest.importorskip("mypy")

PACKAGE = pathlib.Path(metaacl.__file__).parent  # build/python/metaacl (PYTHONPATH)


def mypy_config(tmp_path):
    # Third-party packages without stubs or py.typed (tensorboard, ...) are Any. Modules of the
    # package that have no .pyi are their own stubs: stubtest still compares them with the
    # runtime, but a type error inside their bodies (mypy's business, not the stubs') must not
    # stop it from checking every other module. The cache stays in the test's folder.
    no_stub = sorted("metaacl." + p.stem for p in PACKAGE.glob("*.py")
                     if not p.with_suffix(".pyi").exists() and p.stem != "__main__")
    text = "[mypy]\nignore_missing_imports = True\ncache_dir = %s\n" % (tmp_path / "cache")
    if no_stub:
        text += "[mypy-%s]\nignore_errors = True\n" % ",".join(no_stub)
    path = tmp_path / "mypy.ini"
    path.write_text(text)
    return path


def environment():
    # The package from build/python (PYTHONPATH) is shown to mypy through MYPYPATH; an installed
    # one (pip install .) mypy finds in site-packages itself, and refuses that folder in MYPYPATH.
    if PACKAGE.parent.name in ("site-packages", "dist-packages"):
        return dict(os.environ)
    return dict(os.environ, PYTHONPATH=str(PACKAGE.parent), MYPYPATH=str(PACKAGE.parent))


@pytest.fixture(scope="module")
def stubtest_errors(tmp_path_factory):
    """{object path: stubtest's message} over the whole package. No allowlist: pybind11's
    metaclass, the one thing stubtest cannot see in a stub, is declared in _metaacl.pyi."""
    tmp_path = tmp_path_factory.mktemp("stubtest")
    command = [sys.executable, "-m", "mypy.stubtest", "metaacl",
               "--mypy-config-file", str(mypy_config(tmp_path))]
    result = subprocess.run(command, capture_output=True, text=True, env=environment(),
                            cwd=tmp_path, timeout=600)
    output = result.stdout + result.stderr
    assert "not checking stubs due to mypy build errors" not in output, output
    errors = dict(re.findall(r"^error: (\S+) (.*)$", output, flags=re.M))
    assert result.returncode == 0 or errors, output
    return errors


def test_stubs_of_the_core_and_the_teachers_agree_with_the_module(stubtest_errors):
    ours = {name: message for name, message in stubtest_errors.items()
            if name == "metaacl" or name.split(".")[1] in ("__all__", "_metaacl", "teachers")}
    assert ours == {}


def test_every_module_of_the_package_agrees_with_its_stubs(stubtest_errors):
    # envs, gym, tensorboard and whatever else the package holds.
    assert stubtest_errors == {}


USER_CODE = '''
import pathlib

import numpy as np

import metaacl
import metaacl.envs
from metaacl import History, HistoryBuilder, teachers, train_seeds
from metaacl.gym import CurriculumWrapper

seeds = train_seeds(3)
teacher = teachers.AlpGmm([0, 0], [1, 1], seed=seeds["teacher_seed"], fit_rate=20,
                          bootstrap=20, k_max=6, criterion="bic", threads=1)
student = metaacl.envs.Toy("v1", seeds["student_type"])
for episode in range(1, 61):
    task = teacher.sample()
    teacher.update(task, student.train_episode(task))
    if episode == 30:
        pretest_kc = student.kc()
last_origin: int = int(teacher.origins[-1])
fits_so_far: int = len(teacher.fits)
builder = HistoryBuilder(pretest_at=30)
builder.add(teacher, pretest_kc, student.kc(), [0.0, student.score()], student_type=0,
            final_step=60)
path = pathlib.Path("classroom.db")
builder.save(path)
history: History = History.load(path)
print(history.path, history.task_space, history.eligible_ids)
again = teachers.Again(np.zeros(2), np.ones(2), history=history, trajectory=0, seed=1)
follow = teachers.In([0.0, 0.0], [1.0, 1.0], history=builder.build(), trajectory=0)
print(again.sample(), follow.sample(), again.choice)
walker = metaacl.envs.BipedalWalker()
space = walker.task_space
stumps = teachers.AlpGmm(space["low"], space["high"], seed=1, reward_range=walker.reward_range)
env = CurriculumWrapper(metaacl.envs.ToyEnv("v1", 0), teacher)
observation, info = env.reset(seed=0)
'''


def test_correct_user_code_type_checks_and_runs(tmp_path):
    script = tmp_path / "user_code.py"
    script.write_text(textwrap.dedent(USER_CODE))
    result = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict-optional", "--no-error-summary",
         "--config-file", str(mypy_config(tmp_path)), str(script)], capture_output=True, text=True, env=environment(), cwd=tmp_path,
        timeout=600)
    assert result.returncode == 0 and result.stdout == "", result.stdout + result.stderr
    pytest.importorskip("gymnasium")
    ran = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                         env=environment(), cwd=tmp_path, timeout=300)
    assert ran.returncode == 0, ran.stderr
