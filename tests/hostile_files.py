"""Hostile files and script strings for tests/hostile_inputs.py (docs/reliability.md).

Every file metaacl reads may be a folder, a FIFO, /dev/zero, a dangling link, truncated,
foreign or tampered; every string that reaches a Slurm job script may hold a newline, a quote
or a '#'. Each case is (name, argv, expected fragment, watched folders[, env]); the watched
folders must be unchanged by the refused command.
"""
import os
import shutil
import signal
import struct
import subprocess
import time

MASK = (1 << 64) - 1


def checksum64(data):
    """store/sealed_file.cpp's checksum64, restated."""
    def mix(h, word):
        h = ((h ^ word) * 0x100000001B3) & MASK
        return h ^ (h >> 32)
    h = 0xCBF29CE484222325
    full = len(data) // 8 * 8
    for (word,) in struct.iter_unpack("<Q", data[:full]):
        h = mix(h, word)
    h = mix(h, int.from_bytes(data[full:], "little"))
    return mix(h, len(data))


def reseal(sealed, payload):
    """A sealed file with another payload, its seal recomputed (what a forger would write)."""
    header = sealed[:24] + struct.pack("<Q", len(payload))
    body = header + payload
    return body + struct.pack("<Q", checksum64(body))


def with_wall_time(sealed_record, wall):
    """A sealed .run record with its wall time replaced (codec: record_codec.cpp)."""
    payload = bytearray(sealed_record[32:-8])
    at = 12
    for _ in range(2):  # phase, condition
        at += 4 + struct.unpack_from("<I", payload, at)[0]
    at += 4 + 4 + 8 + 8 + 8  # student, type, seed, final score, episodes
    struct.pack_into("<d", payload, at, wall)
    return reseal(sealed_record, bytes(payload))


def run(metaacl, *argv):
    subprocess.run([metaacl, *argv], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)


def flip(path, at=None):
    data = bytearray(open(path, "rb").read())
    data[len(data) // 2 if at is None else at] ^= 0x01
    open(path, "wb").write(bytes(data))


def make_special(path, kind, original):
    """Replaces `path` by a file of `kind`; `original` is its good content (or None)."""
    if os.path.isdir(path) and not os.path.islink(path):
        shutil.rmtree(path)
    elif os.path.lexists(path):
        os.remove(path)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    if kind == "a folder":
        os.makedirs(path)
    elif kind == "a FIFO":
        os.mkfifo(path)
    elif kind == "/dev/zero":
        os.symlink("/dev/zero", path)
    elif kind == "a dangling link":
        os.symlink(path + ".nowhere", path)
    elif kind == "truncated":
        open(path, "wb").write(original[: len(original) // 2])
    elif kind == "foreign bytes":
        open(path, "wb").write(bytes((i * 37 + 11) % 256 for i in range(4096)))
    elif kind == "tampered":
        open(path, "wb").write(original)
        flip(path)


KINDS = ["a folder", "a FIFO", "/dev/zero", "a dangling link", "truncated", "foreign bytes",
         "tampered"]


def slurm_folder(metaacl, cfg, out, sets=()):
    """A dry-run Slurm folder of `cfg` with its two classroom runs computed by run-task."""
    run(metaacl, "run", cfg, "--out", out, "--executor", "slurm", "--dry-run", *sets)
    for index in ("0", "1"):
        run(metaacl, "run-task", out, "--tasks", os.path.join(out, "slurm", "classroom-1.tasks"),
            "--index", index)
    run(metaacl, "status", out)  # imports the records: a case's status has nothing to write
    return out


def train_checkpoint(metaacl, out):
    """A `train` folder holding a mid-run checkpoint (SIGTERM after the first one)."""
    argv = [metaacl, "train", "--teacher", "alp-gmm", "--episodes", "400000", "--eval-every",
            "5000", "--seed", "3", "--out", out, "--checkpoint-every", "2000", "--quiet"]
    process = subprocess.Popen(argv, stderr=subprocess.DEVNULL)
    folder = os.path.join(out, "checkpoint")
    for _ in range(600):
        if os.path.isdir(folder) and any(n.startswith("step-") and not n.endswith(".tmp")
                                         for n in os.listdir(folder)):
            break
        time.sleep(0.05)
    process.send_signal(signal.SIGTERM)
    if process.wait() != 75:
        raise RuntimeError("train did not stop at SIGTERM with a checkpoint")
    step = sorted(n for n in os.listdir(folder) if n.startswith("step-"))[-1]
    return argv[1:], os.path.join(folder, step)


def special_file_cases(metaacl, work, cfg):
    base = slurm_folder(metaacl, cfg, os.path.join(work, "sl_base"))
    other = slurm_folder(metaacl, cfg, os.path.join(work, "sl_other"),
                         ["--set", "budget=8000"])
    train_argv, step = train_checkpoint(metaacl, os.path.join(work, "ck_base"))
    tasks = lambda d, phase="test": os.path.join(d, "slurm", f"{phase}-1.tasks")
    targets = [  # (what, path in the folder, argv for folder d, fragment, kinds)
        ("slurm/history.bin", "slurm/history.bin",
         lambda d: ["run-task", d, "--tasks", tasks(d), "--index", "0"], "history.bin", KINDS),
        ("run-task --tasks", "slurm/test-1.tasks",
         lambda d: ["run-task", d, "--tasks", tasks(d), "--index", "0"], "test-1.tasks",
         KINDS[:4]),
        ("a .run record", "records/classroom/ALP-GMM/0.run", lambda d: ["status", d], "0.run",
         KINDS),
        ("experiment.db", "experiment.db", lambda d: ["status", d], "experiment.db", KINDS[:4]),
        ("slurm/submissions.json", "slurm/submissions.json", lambda d: ["status", d],
         "submissions.json", KINDS[:6]),
        ("slurm/config.bin", "slurm/config.bin",
         lambda d: ["run-task", d, "--tasks", tasks(d), "--index", "0"], "config.bin", KINDS),
        ("an error file", "errors/test/AGAIN-R/0.txt", lambda d: ["status", d], "0.txt",
         KINDS[:4]),
    ]
    cases = []
    for what, relative, argv, fragment, kinds in targets:
        for kind in kinds:
            folder = os.path.join(work, f"special_{len(cases)}")
            shutil.copytree(base, folder, symlinks=True)
            path = os.path.join(folder, relative)
            original = open(path, "rb").read() if os.path.isfile(path) else b"[]"
            make_special(path, kind, original)
            cases.append((f"special file: {what} is {kind}", argv(folder), fragment, [folder]))
    for relative, fragment, kinds in [("tape.bin", "tape.bin", KINDS),
                                      ("student/toy_student.bin", "are not those it was", KINDS[4:])]:
        for kind in kinds:
            folder = os.path.join(work, f"special_{len(cases)}")
            shutil.copytree(os.path.dirname(os.path.dirname(step)), folder, symlinks=True)
            path = os.path.join(folder, "checkpoint", os.path.basename(step), relative)
            make_special(path, kind, open(os.path.join(step, relative), "rb").read())
            argv = [a if a != os.path.join(work, "ck_base") else folder for a in train_argv]
            cases.append((f"special file: checkpoint {relative} is {kind}", argv, fragment,
                          [folder]))
    return cases + foreign_cases(base, other, tasks)


def foreign_cases(base, other, tasks):
    """Files copied in from another experiment (same seed and runs, another budget), a
    missing snapshot, wall times that are not times."""
    cases = []

    def copy(name, change):
        folder = base + "_" + name
        shutil.copytree(base, folder, symlinks=True)
        change(folder)
        return folder

    def replace(relative):
        return lambda d: shutil.copyfile(os.path.join(other, relative), os.path.join(d, relative))

    d = copy("foreign_history", replace("slurm/history.bin"))
    cases.append(("foreign: history.bin of another experiment",
                  ["run-task", d, "--tasks", tasks(d), "--index", "0"], "another experiment", [d]))
    d = copy("foreign_record", replace("records/classroom/ALP-GMM/1.run"))
    cases.append(("foreign: a .run record of another experiment", ["status", d],
                  "is the record of another experiment", [d]))
    d = copy("foreign_record_collect", replace("records/classroom/ALP-GMM/0.run"))
    cases.append(("foreign: collect with a record of another experiment", ["collect", d],
                  "is the record of another experiment", [d]))
    d = copy("no_history", lambda f: os.remove(os.path.join(f, "slurm", "history.bin")))
    cases.append(("foreign: run-task without slurm/history.bin (no error file written)",
                  ["run-task", d, "--tasks", tasks(d), "--index", "0"],
                  "history.bin does not exist: --executor slurm writes it", [d]))
    record = "records/classroom/ALP-GMM/0.run"
    for wall, label in [(float("nan"), "NaN"), (-1e300, "-1e300")]:
        def set_wall(f, wall=wall):
            path = os.path.join(f, record)
            changed = with_wall_time(open(path, "rb").read(), wall)
            open(path, "wb").write(changed)
        d = copy("wall_" + label.replace("-", "m"), set_wall)
        cases.append((f"foreign: a resealed record with wall time {label}", ["status", d],
                      "is not a time >= 0", [d]))
    return cases


def slurm_string_cases(cfg, work):
    """Strings that would reach an #SBATCH line: each refused by flag before the folder exists."""
    out = os.path.join(work, "sbatch_out")
    bad = [("--slurm-partition", "short\ntouch /tmp/owned"), ("--slurm-partition", "a b"),
           ("--slurm-partition", 'x"y'), ("--slurm-partition", "p#1"),
           ("--slurm-partition", "tab\there"), ("--slurm-account", "lab #1"),
           ("--slurm-account", "a\nb"), ("--slurm-mem", "4G\necho owned"),
           ("--slurm-mem", "4G #x"), ("--slurm-time", "01:00:00\nid"),
           ("--slurm-arg", "--qos=long\nrm -rf ~"), ("--slurm-arg", "--comment=a\rb"),
           ("--slurm-arg", "qos=long")]
    cases = [(f"slurm string: {flag} {value!r}",
              ["run", cfg, "--out", out, "--executor", "slurm", "--dry-run", f"{flag}={value}"],
              flag, [out]) for flag, value in bad]
    for value, fragment in [("new\nline", "--out"), ("back\\slash", "backslash")]:
        folder = os.path.join(work, value.replace("\n", "_").replace("\\", "_"))
        cases.append((f"slurm string: --out {value!r}",
                      ["run", cfg, "--out", os.path.join(work, value), "--executor", "slurm",
                       "--dry-run"], fragment, [os.path.join(work, value), folder]))
    return cases


def lock_cases(cfg, work):
    """A .metaacl.lock that is not metaacl's: never followed, never written through."""
    cases = []
    target_dir = os.path.join(work, "lock_target")
    os.makedirs(target_dir, exist_ok=True)
    open(os.path.join(target_dir, "precious.txt"), "w").write("keep me\n")
    for kind, fragment in [("a symlink to a file", "is a symlink"),
                           ("a dangling symlink", "is a symlink"),
                           ("a FIFO", "not a regular file"), ("a folder", ".metaacl.lock")]:
        out = os.path.join(work, f"lock_{len(cases)}")
        os.makedirs(out)
        lock = os.path.join(out, ".metaacl.lock")
        if kind == "a symlink to a file":
            os.symlink(os.path.join(target_dir, "precious.txt"), lock)
        elif kind == "a dangling symlink":
            os.symlink(os.path.join(target_dir, "created.txt"), lock)
        elif kind == "a FIFO":
            os.mkfifo(lock)
        else:
            os.makedirs(lock)
        cases.append((f"lock: .metaacl.lock is {kind}", ["run", cfg, "--out", out], fragment,
                      [out, target_dir]))
    return cases
