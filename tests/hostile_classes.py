"""More hostile classes for tests/hostile_inputs.py (issue 30, round two; docs/reliability.md).

Refused, as hostile_inputs.check runs every case (exit 1 or 2, the fragment, no raw text, the
watched folders unchanged):
- `special file:` the files hostile_files.py leaves out: the experiment file itself, the
  database of `history:` and of `train --history` (a file, or a folder's experiment.db), the
  experiment.db of report/history/collect, METAACL_DRL_LIBRARY (a folder, a FIFO, /dev/zero,
  a dangling link, truncated, foreign bytes, text, an executable);
- `yaml type:` every key of the experiment file, every section and every condition option
  (from docs/teacher_options.md) given a value of a type it cannot be;
- `train flag:` every number flag of `metaacl train --help` given nan, inf, -inf, -1, 1e400,
  2^64, '' and '1x';
- `python file:` and `python argument:` History.load and HistoryBuilder.save given files and
  paths that are not what they should be, and arguments of the wrong type (pybind11's list of
  signatures is raw library text).
Accepted, and checked (a case is (name, function): the function returns None or why it failed):
- `script string:` --out and the experiment's name holding quotes, '#', '%', '$(...)',
  backticks and spaces: the job script's #SBATCH words, split as sbatch splits them, say what
  was given, and its body, run by bash, computes the run in that very folder;
- `python threads:` each Python entry point called from two threads on one object: no crash,
  and the single-threaded answer (distinct ids, one file saved, the same selections).
"""
import os
import re
import shutil
import subprocess
import sys
import textwrap

from hostile_files import make_special

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TIMEOUT = 20 * float(os.environ.get("METAACL_TEST_SLOWDOWN", "1"))

# --- special files -------------------------------------------------------------------------


def special(path, kind, original=b""):
    """Makes `path` a file of `kind`: hostile_files.make_special's kinds, plus a link to a
    folder, text and an executable."""
    if kind not in ("a link to a folder", "text", "an executable"):
        make_special(path, kind, original)
        return path
    os.makedirs(os.path.dirname(path), exist_ok=True)
    if kind == "a link to a folder":
        os.makedirs(path + ".folder")
        os.symlink(path + ".folder", path)
    elif kind == "text":
        open(path, "w").write("hello\n")
    else:
        shutil.copyfile(sys.executable if os.path.isfile(sys.executable) else "/bin/sh", path)
    return path


SPECIAL = ["a FIFO", "/dev/zero", "a dangling link", "a link to a folder"]


def special_file_cases(metaacl, work, cfg, finished):
    cases = []
    tiny = open(cfg, "rb").read()
    db = open(os.path.join(finished, "experiment.db"), "rb").read()
    for kind in SPECIAL + ["truncated", "foreign bytes"]:
        path = special(os.path.join(work, f"sp_yaml_{len(cases)}", "x.yaml"), kind, tiny)
        out = os.path.join(work, f"sp_out_{len(cases)}")
        cases.append((f"special file: the experiment file is {kind}", ["run", path, "--out", out],
                      "x.yaml", [out]))
    body = tiny.decode().replace("classroom: {students: 2, types: each}\n", "")
    for kind in SPECIAL + ["truncated", "foreign bytes", "text"]:
        for inside in (False, True):
            folder = os.path.join(work, f"sp_hist_{len(cases)}")
            target = os.path.join(folder, "experiment.db") if inside else folder + ".db"
            special(target, kind, db)
            given = folder if inside else target
            yaml = os.path.join(work, f"sp_hist_{len(cases)}.yaml")
            open(yaml, "w").write(body + f"history: {given}\n")
            out = os.path.join(work, f"sp_out_{len(cases)}")
            where = "a folder's experiment.db" if inside else "the file"
            cases.append((f"special file: history: ({where}) is {kind}",
                          ["run", yaml, "--out", out], os.path.basename(target), [out, folder]))
            train_out = os.path.join(work, f"sp_out_{len(cases)}")
            cases.append((f"special file: train --history ({where}) is {kind}",
                          ["train", "--teacher", "again", "--history", given, "--out",
                           train_out, "--episodes", "3000"], os.path.basename(target),
                          [train_out, folder]))
    for kind in SPECIAL:
        for command in ("report", "history", "collect"):
            folder = os.path.join(work, f"sp_db_{len(cases)}")
            shutil.copytree(finished, folder, symlinks=True)
            os.remove(os.path.join(folder, "experiment.db"))
            special(os.path.join(folder, "experiment.db"), kind)
            cases.append((f"special file: {command}'s experiment.db is {kind}",
                          [command, folder], "experiment.db", [folder]))
    library = os.path.join(os.path.dirname(metaacl), "libmetaacl_drl.so")
    original = open(library, "rb").read() if os.path.isfile(library) else b"\x7fELF" + b"\0" * 60
    walker = os.path.join(REPO, "configs", "bipedal_walker.yaml")
    for kind in SPECIAL[:3] + ["truncated", "foreign bytes", "text", "an executable"]:
        path = special(os.path.join(work, f"sp_lib_{len(cases)}", "libmetaacl_drl.so"), kind,
                       original)
        out = os.path.join(work, f"sp_out_{len(cases)}")
        cases.append((f"special file: METAACL_DRL_LIBRARY is {kind}", ["run", walker, "--out", out],
                      "Box2D students need libmetaacl_drl.so", [out],
                      {"METAACL_DRL_LIBRARY": path}))
    return cases


# --- YAML values of the wrong type ---------------------------------------------------------

WRONG = {  # a kind of value: values it cannot be
    "int": ["{a: 1}", "[1, 2]", "abc", "1.5", "true"],
    "float": ["{a: 1}", "[1, 2]", "abc", "true"],
    "str": ["{a: 1}", "[1, 2]"],
    "bool": ["{a: 1}", "[1, 2]", "maybe", "2"],
    "list": ["{a: 1}", "abc", "5"],
    "section": ["5", "[1, 2]", "abc"],
}
KEYS = {  # section ("" at the top): {key: kind}
    "": {"name": "str", "seed": "int", "budget": "int", "eval_every": "int",
         "pretest_at": "int", "jobs": "int", "checkpoint_every": "int", "scale": "float",
         "history": "str"},
    "env": {"name": "str", "variant": "str", "bodies": "list", "leg_scale": "float"},
    "classroom": {"students": "int", "types": "str", "random_ratio": "float", "budget": "int",
                  "paired": "bool"},
    "test": {"students": "int", "types": "str", "wave": "int"},
    "report": {"baseline": "str"},
    "sac": {"hidden_sizes": "list", "batch_size": "int", "learning_rate": "float",
            "entropy_coefficient": "float", "discount": "float", "polyak": "float",
            "replay_capacity": "int", "start_steps": "int", "threads": "int",
            "train_frequency": "int", "precision": "str"},
    "meta": {"lp_threshold": "float", "knn": "int"},
    "alp_gmm": {},
}
CONDITION = {"name": "str", "teacher": "str", "budget": "int", "fine_tune": "bool",
             "selection": "str", "history_portion": "float"}
HEAD = "budget: 6000\neval_every: 2000\npretest_at: 2000\n"


def teacher_options():
    """{option: (kind, teacher, section)} from docs/teacher_options.md (made from the option
    table): section "" for an option given in each condition."""
    options = {}
    teachers = {}
    for line in open(os.path.join(REPO, "docs", "teacher_options.md")):
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line.strip().strip("|"))]
        if len(cells) < 6 or not cells[0].startswith("`"):
            continue
        name, default, where = cells[0].strip("`"), cells[2].strip("`"), cells[4]
        teacher = re.search(r"\(`([a-z-]+)`\)", cells[1]).group(1)
        if where.startswith("not in files"):
            continue
        section = re.match(r"`(\w+):`", where).group(1) if where.startswith("`") else ""
        if default.startswith("("):
            kind = "list"
        elif re.fullmatch(r"-?\d+", default):
            kind = "int"
        elif re.fullmatch(r"-?[\d.e+-]+", default):
            kind = "float"
        else:
            kind = "str"
        options[name] = (kind, teacher, section)
        teachers.setdefault(teacher, name)
    return options


def yaml_type_cases(work):
    documents = []  # (name, text, fragment)
    base = HEAD + "conditions:\n  - {name: A, teacher: alp-gmm}\nreport: {baseline: A}\n"
    keys = {section: dict(entries) for section, entries in KEYS.items()}
    condition = dict(CONDITION)
    teacher_of = {}
    for name, (kind, teacher, section) in teacher_options().items():
        if section:
            keys.setdefault(section, {})[name] = kind
        else:
            condition[name] = kind
            teacher_of[name] = teacher
    for section, entries in keys.items():
        for key, kind in entries.items():
            for value in WRONG[kind]:
                path = f"{section}.{key}" if section else key
                line = f"{section}: {{{key}: {value}}}\n" if section else f"{key}: {value}\n"
                text = "".join(l + "\n" for l in base.splitlines()
                               if not l.startswith((section or key) + ":"))
                documents.append((f"yaml type: {path}: {value}", line + text, path))
        if section:
            for value in WRONG["section"]:
                documents.append((f"yaml type: {section}: {value}", f"{section}: {value}\n" + "".join(
                    l + "\n" for l in base.splitlines() if not l.startswith(section + ":")),
                                  section))
    for key, kind in condition.items():
        teacher = teacher_of.get(key, "again" if key in ("selection", "history_portion")
                                 else "alp-gmm")
        for value in WRONG[kind]:
            fields = f"name: A, teacher: {teacher}, {key}: {value}"
            if key in ("name", "teacher"):
                fields = "name: A, teacher: alp-gmm".replace(f"{key}: " + ("A" if key == "name"
                                                             else "alp-gmm"), f"{key}: {value}")
            text = HEAD + f"conditions:\n  - {{{fields}}}\nreport: {{baseline: A}}\n"
            documents.append((f"yaml type: conditions[0].{key}: {value}", text,
                              f"conditions[0].{key}"))
    cases = []
    for name, text, fragment in documents:
        path = os.path.join(work, f"yt_{len(cases)}.yaml")
        open(path, "w").write(text)
        out = os.path.join(work, f"yt_out_{len(cases)}")
        cases.append((name, ["run", path, "--out", out], fragment, [out]))
    return cases


# --- metaacl train flags -------------------------------------------------------------------

BAD_NUMBERS = ["nan", "inf", "-inf", "-1", "1e400", "18446744073709551616", "", "1x"]


def train_flag_cases(metaacl, work, finished):
    """Every flag of `metaacl train --help` that takes a number, with values it cannot take.
    A flag of some teachers only is given to the first of them (AGAIN and IN with --history)."""
    text = subprocess.run([metaacl, "train", "--help"], capture_output=True, text=True).stdout
    out = os.path.join(work, "tf_out")
    cases = []
    teacher_names = "random|alp-gmm|adr|oracle|again|in"
    blocks = re.split(r"\n(?=  -)", text)  # one option per block, its help may wrap
    for block in blocks:
        option = re.match(r"\s+(--[a-z-]+) (INT|UINT|REAL)\S*\s+(.*)", block, flags=re.S)
        if not option:
            continue
        flag, description = option.group(1), " ".join(option.group(3).split())
        teachers = re.match(rf"((?:{teacher_names})(?:, (?:{teacher_names}))*):", description)
        teacher = teachers.group(1).split(", ")[0] if teachers else "alp-gmm"
        if teacher == "oracle":  # bipedal-walker only: train has the toy env
            continue
        extra = ["--history", finished] if teacher in ("again", "in") else []
        for value in BAD_NUMBERS:
            if flag in ("--adr-steps", "--initial-task"):  # one number per task dimension
                value = f"{value},0.1"
            argv = ["train", "--teacher", teacher, "--out", out, "--episodes", "3000", *extra,
                    f"{flag}={value}"]
            # ADR checks the values of its lists itself, naming the option (adr_steps).
            fragment = (flag, flag[2:].replace("-", "_"))
            cases.append((f"train flag: {flag}={value!r}", argv, fragment, [out, finished]))
    return cases


# --- strings in job scripts and paths --------------------------------------------------------


def sbatch_words(line):
    """The words sbatch reads from an #SBATCH line (Slurm 22.05 opt.c, _get_argument): quotes
    group, a backslash escapes the next character, an unquoted '#' ends the line."""
    words, word, quote, escaped, started = [], "", None, False, False
    for c in line[len("#SBATCH"):]:
        if escaped:
            word, escaped, started = word + c, False, True
        elif c == "\\":
            escaped = True
        elif quote:
            if c == quote:
                quote = None
            else:
                word += c
        elif c in "\"'":
            quote, started = c, True
        elif c == "#":
            break
        elif c.isspace():
            if started:
                words.append(word)
            word, started = "", False
        else:
            word, started = word + c, True
    if started:
        words.append(word)
    return words


def script_string_cases(metaacl, work, cfg):
    cases = []
    tiny = open(cfg).read()
    strings = ["it's", 'say "hi"', "no #1", "100% %A", "$(touch owned)", "`id`", "a b  c",
               "-dash", "semi;colon", "star*[x]"]
    for value in strings:
        for where in ("--out", "name"):
            cases.append((f"script string: {where} {value!r}",
                          lambda value=value, where=where: check_script(metaacl, work, tiny,
                                                                        value, where)))
    return cases


def check_script(metaacl, work, tiny, value, where):
    folder = os.path.join(work, "ss " + re.sub(r"\W", "_", value) + " " + where.strip("-"))
    out = os.path.join(folder, value) if where == "--out" else os.path.join(folder, "out")
    os.makedirs(folder)
    name = value if where == "name" else "tiny"
    cfg = os.path.join(folder, "c.yaml")
    open(cfg, "w").write(tiny.replace("name: tiny", "name: '%s'" % name.replace("'", "''")))
    result = subprocess.run([metaacl, "run", cfg, "--out", out, "--executor", "slurm",
                             "--dry-run"], capture_output=True, text=True, timeout=TIMEOUT)
    if result.returncode != 0:
        return f"refused (exit {result.returncode}): {result.stderr.strip()[:200]}"
    script = open(os.path.join(out, "slurm", "classroom-1.sh")).read()
    options = dict(w.split("=", 1) for line in script.splitlines() if line.startswith("#SBATCH")
                   for w in sbatch_words(line) if "=" in w)
    if options.get("--job-name") != f"metaacl-{name}-classroom":
        return f"--job-name reads {options.get('--job-name')!r}"
    logs = os.path.join(os.path.abspath(out), "slurm", "logs").replace("%", "%%")
    if not options.get("--output", "").startswith(logs + "/"):
        return f"--output reads {options.get('--output')!r}, not under {logs!r}"
    body = "\n".join(l for l in script.splitlines() if not l.startswith("#SBATCH"))
    env = dict(os.environ, SLURM_ARRAY_TASK_ID="0", SLURM_ARRAY_JOB_ID="1")
    ran = subprocess.run(["bash", "-c", body], capture_output=True, text=True, env=env, cwd=folder,
                         timeout=4 * TIMEOUT)
    if ran.returncode != 0:
        return f"the job script failed (exit {ran.returncode}): {ran.stderr.strip()[:200]}"
    if not os.path.isfile(os.path.join(out, "records", "classroom", "ALP-GMM", "0.run")):
        return "the job script ran, but its record is not in the folder given"
    if os.path.exists(os.path.join(folder, "owned")) or os.path.exists("owned"):
        return "a command in the string was run"
    return None


# --- Python entry points ---------------------------------------------------------------------


def python_env(metaacl):
    """(interpreter, environment) under which `import metaacl` finds the package built beside
    `metaacl` (build/python; METAACL_PYTHON_PACKAGE names another folder), or None when there is
    none."""
    package = os.environ.get("METAACL_PYTHON_PACKAGE") or os.path.join(os.path.dirname(metaacl),
                                                                        "python")
    venv = os.path.join(REPO, ".venv", "bin", "python")
    python = os.environ.get("METAACL_PYTHON") or (venv if os.path.exists(venv) else
                                                  sys.executable)
    env = dict(os.environ, PYTHONPATH=package, PYTHONDONTWRITEBYTECODE="1")
    try:
        subprocess.run([python, "-c", "import metaacl"], env=env, check=True, timeout=60,
                       capture_output=True)
    except (subprocess.SubprocessError, OSError):
        return None
    return python, env


# A classroom of two small ALP-GMM students trained in Python, for the Python cases.
CLASSROOM = """
import os, sys, threading
import numpy as np
import metaacl
from metaacl import teachers

def student(seed, episodes=600):
    teacher = teachers.AlpGmm([0, 0], [1, 1], seed=seed, fit_rate=50, bootstrap=50)
    toy = metaacl.envs.Toy("v1", seed % 4)
    for episode in range(1, episodes + 1):
        task = teacher.sample()
        teacher.update(task, toy.train_episode(task))
        if episode == 200:
            pretest = toy.kc()
    return teacher, pretest, toy.kc(), [0.0, toy.score()]

def in_threads(work, *args):
    errors = []
    def run(*a):
        try:
            work(*a)
        except Exception as error:  # reported: a failure of the case
            errors.append(repr(error))
    threads = [threading.Thread(target=run, args=a) for a in (args or [(), ()])]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors

builder = metaacl.HistoryBuilder(pretest_at=200, lp_threshold=0.0)
students = [student(seed) for seed in range(4)]
for t, pre, final, scores in students[:2]:
    builder.add(t, pre, final, scores, final_step=600)
history = builder.build()
"""

THREAD_CASES = {
    "HistoryBuilder.add": """
b = metaacl.HistoryBuilder(pretest_at=200, lp_threshold=0.0)
ids = []
in_threads(lambda part: ids.extend(b.add(*s[:3], s[3], final_step=600) for s in part),
           (students[0::2],), (students[1::2],))
assert sorted(ids) == [0, 1, 2, 3] and len(b) == 4, ids
""",
    "HistoryBuilder.save to one path": """
outcomes = []
def save():
    try:
        builder.save(sys.argv[1] + "/h.db"); outcomes.append("saved")
    except ValueError as error:
        outcomes.append("exists" if "exists" in str(error) else str(error))
in_threads(save)
assert sorted(outcomes) == ["exists", "saved"], outcomes
assert len(metaacl.History.load(sys.argv[1] + "/h.db")) == 2
assert sorted(os.listdir(sys.argv[1])) == ["h.db"], os.listdir(sys.argv[1])
""",
    "History.select": """
alone = [history.select(students[i % 4][1], k=1)["selected"] for i in range(40)]
got = {}
in_threads(lambda n: got.__setitem__(n, [history.select(students[i % 4][1], k=1)["selected"]
                                         for i in range(40)]), (0,), (1,))
assert got[0] == alone and got[1] == alone
""",
    "History.load": """
builder.save(sys.argv[1] + "/h.db")
sizes = []
in_threads(lambda: sizes.extend(len(metaacl.History.load(sys.argv[1] + "/h.db"))
                                for _ in range(20)))
assert sizes == [2] * 40, sizes
""",
    "Toy.train_episode": """
toy, alone = metaacl.envs.Toy("v1", 0), metaacl.envs.Toy("v1", 0)
in_threads(lambda: [toy.train_episode([0.01, 0.01]) for _ in range(500)])
for _ in range(1000):
    alone.train_episode([0.01, 0.01])
assert toy.episodes == 1000 and np.array_equal(toy.kc(), alone.kc())
""",
    "ToyEnv.step": """
env = metaacl.envs.ToyEnv()
def work():
    for _ in range(300):
        env.reset()
        try:
            env.step([0.0])
        except ValueError as error:  # the other thread's reset or step came between
            assert "reset" in str(error), error
in_threads(work)
assert 0 < env.student.episodes <= 600
""",
    "Parkour reset/step/render": """
env = metaacl.envs.Parkour(render_mode="rgb_array")
env.reset(seed=1)
def work(seed):
    rng = np.random.default_rng(seed)
    for n in range(200):
        try:
            if n % 40 == 0:
                env.reset()
            env.step(rng.uniform(-1, 1, 4))
            if n % 10 == 0:
                assert env.render().shape == (430, 600, 3)
        except ValueError as error:
            assert "after the episode ended" in str(error), error
in_threads(work, (0,), (1,))
""",
    "BipedalWalker reset/step/render": """
env = metaacl.envs.BipedalWalker(render_mode="rgb_array")
env.reset(seed=1)
def work(seed):
    rng = np.random.default_rng(seed)
    for n in range(200):
        try:
            if n % 40 == 0:
                env.reset(seed=seed)
            env.step(rng.uniform(-1, 1, 4))
            if n % 25 == 0:
                env.render()
        except ValueError as error:
            assert "after the episode ended" in str(error), error
in_threads(work, (0,), (1,))
""",
    "a teacher taught while HistoryBuilder.add reads it": """
teacher, pre, final, scores = student(9)
b = metaacl.HistoryBuilder(pretest_at=200, lp_threshold=0.0)
def teach():
    for _ in range(300):
        teacher.update(teacher.sample(), 0.5)
def add():
    for _ in range(5):
        try:
            b.add(teacher, pre, final, scores, final_step=600)
        except ValueError as error:
            assert "KC vectors" in str(error) or "task space" in str(error), error
in_threads(lambda which: teach() if which else add(), (0,), (1,))
assert len(b) == 5
""",
    "again and select from one history": """
again = teachers.Again([0, 0], [1, 1], history=history, seed=1, bootstrap=20, fit_rate=20)
def teach():
    for i in range(300):
        again.update(again.sample(), 0.3)
        if i == 100 and again.awaits_pretest:
            again.observe_kc(students[0][1])
def select():
    for _ in range(50):
        history.select(students[1][1], k=1)
in_threads(lambda which: teach() if which else select(), (0,), (1,))
""",
}


def python_thread_cases(python, env, work):
    cases = []
    for name, code in THREAD_CASES.items():
        def run(name=name, code=code):
            folder = os.path.join(work, "py_threads_" + re.sub(r"\W", "_", name))
            os.makedirs(folder)
            try:
                result = subprocess.run([python, "-c", CLASSROOM + textwrap.dedent(code), folder],
                                        capture_output=True, text=True, env=env,
                                        timeout=6 * TIMEOUT)
            except subprocess.TimeoutExpired:
                return f"hung (no answer in {6 * TIMEOUT:.0f} s)"
            if result.returncode != 0:
                return f"exit status {result.returncode}: {result.stderr.strip()[-300:]}"
            return None
        cases.append((f"python threads: {name} from two threads", run))
    return cases


REFUSED = """
import sys
import numpy as np
import metaacl
{setup}
try:
    result = {call}
except Exception as error:
    print(type(error).__name__ + ":", error)
    sys.exit(1)
print("accepted:", repr(result)[:200])
"""


# One student in a HistoryBuilder, for the cases of save().
BUILDER = """
teacher = metaacl.teachers.AlpGmm([0, 0], [1, 1], seed=1, fit_rate=50, bootstrap=50)
toy = metaacl.envs.Toy("v1", 0)
for _ in range(300):
    task = teacher.sample()
    teacher.update(task, toy.train_episode(task))
builder = metaacl.HistoryBuilder(pretest_at=100)
builder.add(teacher, toy.kc(), toy.kc(), [0.0, toy.score()], final_step=300)
"""


def python_refusal_cases(python, env, work, finished):
    """History.load and HistoryBuilder.save of special files and paths; wrong argument types."""
    db = open(os.path.join(finished, "experiment.db"), "rb").read()
    cases = []
    for kind in SPECIAL + ["truncated", "foreign bytes", "text"]:
        for inside in (False, True):
            folder = os.path.join(work, f"py_file_{len(cases)}")
            target = os.path.join(folder, "experiment.db") if inside else folder + ".db"
            special(target, kind, db)
            where = "a folder's experiment.db" if inside else "the file"
            call = f"metaacl.History.load({(folder if inside else target)!r})"
            cases.append((f"python file: History.load ({where}) is {kind}",
                          [python, "-c", REFUSED.format(setup="", call=call)],
                          os.path.basename(target), [folder], env))
    for label, make in [("a FIFO", "fifo"), ("a dangling link", "dangling"),
                        ("an existing file", "file"), ("a folder", "folder"),
                        ("in a missing folder", "missing"), ("an empty path", "empty")]:
        folder = os.path.join(work, f"py_save_{len(cases)}")
        os.makedirs(folder)
        path = os.path.join(folder, "h.db")
        if make == "fifo":
            os.mkfifo(path)
        elif make == "dangling":
            os.symlink(os.path.join(folder, "elsewhere.db"), path)
        elif make == "file":
            open(path, "w").write("keep\n")
        elif make == "folder":
            os.makedirs(path)
        elif make == "missing":
            path = os.path.join(folder, "nowhere", "h.db")
        elif make == "empty":
            path = ""
        call = f"builder.save({path!r})"
        fragment = "path is empty" if make == "empty" else \
            ("does not exist" if make == "missing" else "exists")
        cases.append((f"python file: HistoryBuilder.save to {label}",
                      [python, "-c", REFUSED.format(setup=BUILDER, call=call)], fragment, [folder],
                      env))
    for call, fragment in [
            ("metaacl.History.load(5)", "History.load: path must be a str"),
            ("metaacl.History.load(None)", "History.load: path must be a str"),
            ("metaacl.History.load(b'x')", "History.load: path must be a str"),
            (f"metaacl.History.load({finished!r}).select('x')", "History.select: kc"),
            (f"metaacl.History.load({finished!r}).select([float('nan')] * 400)",
             "History.select: kc[0] = nan"),
            (f"metaacl.History.load({finished!r}).select([0.0] * 400, k=1.5)", "History.select: k"),
            (f"metaacl.History.load({finished!r}).select([0.0] * 400, k=2**40)",
             "History.select: k"),
            (f"metaacl.History.load({finished!r}).select([0.0] * 400, seed=-1)",
             "History.select: seed"),
            (f"metaacl.History.load({finished!r}).select([0.0] * 400, method=None)",
             "History.select: method"),
            ("metaacl.HistoryBuilder(pretest_at='a')", "pretest_at must be an int"),
            ("metaacl.HistoryBuilder(pretest_at=2**70)", "pretest_at"),
            ("metaacl.HistoryBuilder(pretest_at=10, lp_threshold='x')", "lp_threshold"),
            ("metaacl.HistoryBuilder(pretest_at=10).save(3)", "HistoryBuilder.save: path"),
            ("metaacl.HistoryBuilder(pretest_at=10).add(1, [0], [0], [0], final_step=20)",
             "HistoryBuilder.add: teacher"),
            ("metaacl.train_seeds(-1)", "train_seeds: seed"),
            ("metaacl.train_seeds(1.5)", "train_seeds: seed"),
            ("metaacl.train_seeds(1, 2)", "train_seeds: variant"),
            ("metaacl.envs.Toy('v1', 1.7)", "student_type must be an int"),
            ("metaacl.envs.Toy(3)", "variant must be a str"),
            ("metaacl.envs.Toy().train_episode('ab')", "train_episode(): task"),
            ("metaacl.envs.Toy().test_episode(None)", "test_episode(): task"),
            ("metaacl.envs.Parkour(render_mode='rgb_array').render()", "before reset"),
            ("metaacl._metaacl.drl_task_sets(1)", "drl_task_sets: world")]:
        cases.append((f"python argument: {call.replace(finished, 'H')[:70]}",
                      [python, "-c", REFUSED.format(setup="", call=call)], fragment, [finished],
                      env))
    return cases


def refusal_cases(metaacl, work, cfg, finished):
    cases = special_file_cases(metaacl, work, cfg, finished)
    cases += yaml_type_cases(work)
    cases += train_flag_cases(metaacl, work, finished)
    python = python_env(metaacl)
    if python:
        cases += python_refusal_cases(*python, work, finished)
    return cases


def acceptance_cases(metaacl, work, cfg):
    cases = script_string_cases(metaacl, work, cfg)
    python = python_env(metaacl)
    if python:
        cases += python_thread_cases(*python, work)
    else:
        print("python classes skipped: `import metaacl` fails beside", metaacl)
    return cases
