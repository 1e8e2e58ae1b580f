#!/usr/bin/python3
"""What scripts/evidence reads from its experiment folders (docs/drl_evidence.md).

  evidence_records.py status ROOT            one block per run: steps, steps/s, requeues, score
  evidence_records.py compare DIR_A DIR_B    the records of two experiment folders, table by table
  evidence_records.py plot ROOT OUT_DIR      CSV + PNG per experiment, beside the paper's numbers

A run in progress is read from its latest checkpoint's tape.bin (tape_file.cpp: magic
"MACLCKT1", version, fingerprint, steps, wall time, then the tape: what the student answered,
so its kScore entries are the test-set scores so far); a finished one from experiment.db
(`metaacl status DIR` imports the record files first). The requeues are counted in the Slurm
logs (DIR/slurm/logs/test-*.out, appended across requeues): each "checkpoint written at step N"
line is one interruption, and the next start must say "resuming from the checkpoint at step N".
status and compare need only the standard library; plot needs matplotlib.
"""
import argparse
import csv
import glob
import json
import os
import re
import sqlite3
import struct
import sys

# The three experiments of issue 31: folder name under ROOT/runs, its config, its budget.
EXPERIMENTS = [
    ("parkour_walker", "configs/evidence/parkour_walker.yaml"),
    ("parkour_climber", "configs/evidence/parkour_climber.yaml"),
    ("bipedal_walker", "configs/evidence/bipedal_walker.yaml"),
]
RUN = ("test", "ALP-GMM", 0)  # the only run of each experiment

# The paper's ALP-GMM numbers (docs/drl_evidence.md says where each comes from). The figures'
# images are not in /work/shared/paper (only meta-acl.tex, whose \includegraphics are empty),
# so only the numbers its text and tables state are drawn.
PARKOUR = "paper §4.2 text (Fig. 5 right): ALP-GMM 31 % at 10.5M, mean of 64 walkers and climbers"
PAPER = {
    "parkour_walker": [(10_500_000, 31.0, None, PARKOUR)],
    "parkour_climber": [(10_500_000, 31.0, None, PARKOUR)],
    "bipedal_walker": [
        (20_000_000, 38.6, 3.5,
         "paper Table 2 (results-table): ALP-GMM 38.6 ± 3.5 (std) at 20M, 30 default walkers")],
}

TAPE_MAGIC = 0x31544B434C43414D
TAPE_VERSION, TAPE_VERSION_SEALED = 1, 2
TRAIN, SCORE, KC = 1, 2, 3


def read_tape(path):
    """{steps, wall_time_s, curve: [(step, score)], episodes} of one checkpoint's tape.bin.

    Version 2 (tape_file.cpp) is sealed (store/sealed_file.hpp: "MACLSEAL", u32 version, u32
    kind, u64 identity, u64 payload size, payload, checksum) and lists the student's files after
    the entries; version 1 is the bare payload. The seal's checksum is not verified here: this is
    a progress report, the run itself refuses a damaged tape.
    """
    data = open(path, "rb").read()
    at = 0
    sealed = data[:8] == b"MACLSEAL"
    if sealed:
        size = struct.unpack_from("<Q", data, 24)[0]
        data = data[32:32 + size]
    expected = TAPE_VERSION_SEALED if sealed else TAPE_VERSION

    def get(fmt):
        nonlocal at
        values = struct.unpack_from("<" + fmt, data, at)
        at += struct.calcsize("<" + fmt)
        return values[0] if len(values) == 1 else values

    def skip(size):
        nonlocal at
        at += size

    def skip_vector():
        skip(8 * get("I"))

    if get("Q") != TAPE_MAGIC:
        raise ValueError(f"{path}: not a metaacl checkpoint tape")
    version = get("I")
    if version != expected:
        raise ValueError(f"{path}: tape version {version}; this reader knows 1 (bare) and 2 "
                         "(sealed): update scripts/evidence_records.py from tape_file.cpp")
    skip(get("I"))  # the fingerprint
    steps, wall = get("q"), get("d")
    count = get("Q")
    curve, episodes, last_steps = [], 0, 0
    for _ in range(count):
        call = get("B")
        if call == TRAIN:
            skip_vector()
            get("d")
            last_steps = get("q")
            episodes += 1
        elif call == SCORE:
            curve.append((last_steps, get("d")))
        elif call == KC:
            skip_vector()
        else:
            raise ValueError(f"{path}: unknown tape entry {call}")
    if last_steps != steps:
        raise ValueError(f"{path}: the header says {steps} steps, the tape {last_steps}")
    return {"steps": steps, "wall_time_s": wall, "curve": curve, "episodes": episodes}


def latest_checkpoint(folder):
    """(steps, path) of the latest complete checkpoint of the run, or None."""
    phase, condition, student = RUN
    found = []
    for path in glob.glob(os.path.join(folder, "checkpoints", phase, condition, str(student),
                                       "step-*")):
        name = os.path.basename(path)
        if name.endswith(".tmp"):
            continue
        try:
            found.append((int(name[len("step-"):]), path))
        except ValueError:
            pass
    return max(found) if found else None


def finished_run(folder):
    """{curve, wall_time_s, final_score} of the run from experiment.db, or None."""
    db_path = os.path.join(folder, "experiment.db")
    if not os.path.exists(db_path):
        return None
    db = sqlite3.connect(f"file:{db_path}?mode=ro", uri=True)
    try:
        row = db.execute("SELECT final_score, wall_time_s FROM runs WHERE phase=? AND "
                         "condition=? AND student=?", RUN).fetchone()
        if row is None:
            return None
        curve = db.execute("SELECT step, score FROM curves WHERE phase=? AND condition=? AND "
                           "student=? ORDER BY step", RUN).fetchall()
    finally:
        db.close()
    return {"final_score": row[0], "wall_time_s": row[1], "curve": curve}


def budget_of(folder):
    try:
        text = open(os.path.join(folder, "config.resolved.yaml")).read()
    except OSError:
        return None
    match = re.search(r"^budget: (\d+)", text, re.M)
    return int(match.group(1)) if match else None


def log_events(folder):
    """The run-task lines of the Slurm logs, in submission order: (file, kind, step)."""
    def order(path):
        match = re.search(r"test-(\d+)-(\d+)_(\d+)\.out$", path)
        return tuple(int(g) for g in match.groups()) if match else (0, 0, 0)

    events = []
    for path in sorted(glob.glob(os.path.join(folder, "slurm", "logs", "test-*.out")), key=order):
        for line in open(path, errors="replace"):
            if line.startswith("metaacl run-task: finished"):
                events.append((path, "finished", None))
            elif line.startswith("metaacl run-task: "):
                match = re.search(r"resuming from the checkpoint at step (\d+)", line)
                events.append((path, "start", int(match.group(1)) if match else 0))
            elif "checkpoint written at step" in line:
                step = int(re.search(r"checkpoint written at step (\d+)", line).group(1))
                events.append((path, "interrupted", step))
            elif line.startswith("error:"):
                events.append((path, "error", line.strip()))
    return events


def requeue_summary(events):
    """Interruptions (SIGTERM → checkpoint), and whether each resume started where it stopped."""
    interrupts = [step for _, kind, step in events if kind == "interrupted"]
    starts = [step for _, kind, step in events if kind == "start"]
    # Each start after the first continues from the step of the checkpoint before it: the
    # interruption's own (a requeue) or a periodic one (the daemons went away with the session).
    continuity, checkpoint = [], 0
    for _, kind, step in events:
        if kind == "interrupted":
            checkpoint = step
        elif kind == "start":
            continuity.append((checkpoint, step))
    lost = [(stopped, resumed) for stopped, resumed in continuity[1:] if resumed < stopped]
    return {"interruptions": len(interrupts), "interrupted_at": interrupts, "starts": len(starts),
            "resumed_at": starts[1:], "resumed_behind": lost,
            "errors": [step for _, kind, step in events if kind == "error"]}


def stop_signals(root, name):
    """How many interruptions `scripts/evidence stop` caused (not a time limit)."""
    try:
        lines = open(os.path.join(root, "events.log")).read().splitlines()
    except OSError:
        return 0
    return sum(1 for line in lines if f"stop: signalled {name} " in line)


def run_state(root, name):
    folder = os.path.join(root, "runs", name)
    state = {"name": name, "folder": folder, "budget": budget_of(folder)}
    done = finished_run(folder)
    latest = latest_checkpoint(folder)
    if done:
        state.update(status="finished", steps=done["curve"][-1][0] if done["curve"] else None,
                     wall_time_s=done["wall_time_s"], curve=done["curve"])
    elif latest:
        tape = read_tape(os.path.join(latest[1], "tape.bin"))
        state.update(status="in progress", steps=tape["steps"], wall_time_s=tape["wall_time_s"],
                     curve=tape["curve"], episodes=tape["episodes"])
    else:
        state.update(status="not started" if not os.path.isdir(folder) else "no checkpoint yet",
                     steps=0, wall_time_s=0.0, curve=[])
    state["logs"] = requeue_summary(log_events(folder))
    state["stop_signals"] = stop_signals(root, name)
    return state


def print_status(root, names):
    for name in names:
        s = run_state(root, name)
        logs = s["logs"]
        rate = s["steps"] / s["wall_time_s"] if s["wall_time_s"] and s["steps"] else None
        budget = f" of {s['budget']:,}" if s["budget"] else ""
        print(f"{name}: {s['status']}")
        print(f"  env steps: {s['steps'] or 0:,}{budget}"
              + (" (at the latest checkpoint)" if s["status"] == "in progress" else ""))
        hours = s["wall_time_s"] / 3600
        print(f"  steps/s: {rate:.0f} (over the run's own wall time, {hours:.2f} h,"
              " evaluations included)" if rate else "  steps/s: —")
        time_limit = logs["interruptions"] - s["stop_signals"]
        print(f"  requeues: {logs['interruptions']} interruptions with a checkpoint"
              f" ({max(time_limit, 0)} by the Slurm time limit, {s['stop_signals']} by"
              f" scripts/evidence stop); {logs['starts']} task starts")
        if logs["resumed_behind"]:
            print(f"  resumed behind the interruption (steps lost): {logs['resumed_behind']}")
        if logs["errors"]:
            print(f"  errors: {logs['errors'][-1]}")
        if s["curve"]:
            step, score = s["curve"][-1]
            print(f"  last test score: {score:.1f} % at step {step:,}"
                  f" ({len(s['curve'])} evaluations)")
        else:
            print("  last test score: —")


# --- compare ---------------------------------------------------------------------------------

TABLES = {
    "runs": "SELECT phase, condition, student, student_type, seed, final_score, episodes, "
            "selected, neighbours, pretest_kc, relayed FROM runs ORDER BY 1, 2, 3",
    "curves": "SELECT * FROM curves ORDER BY 1, 2, 3, 4",
    "trajectories": "SELECT * FROM trajectories ORDER BY 1",
    "test_trajectories": "SELECT * FROM test_trajectories ORDER BY 1, 2",
    "samples": "SELECT * FROM samples ORDER BY 1, 2, 3",
}


def compare(a, b):
    """0 when every record table (all but the wall times) holds the same rows in both."""
    def rows(folder, query):
        db = sqlite3.connect(f"file:{folder}/experiment.db?mode=ro", uri=True)
        try:
            return db.execute(query).fetchall()
        finally:
            db.close()

    differ = 0
    for table, query in TABLES.items():
        left, right = rows(a, query), rows(b, query)
        same = left == right
        differ += not same
        print(f"  {table}: {len(left)} rows vs {len(right)}: {'equal' if same else 'DIFFERENT'}")
    for _, _, _, step, score in rows(a, TABLES["curves"]):
        print(f"    curve point: step {step}, score {score}")
    for folder in (a, b):
        (steps,), (wall,) = (rows(folder, "SELECT max(step) FROM curves")[0],
                             rows(folder, "SELECT sum(wall_time_s) FROM runs")[0])
        print(f"    {folder}: {steps} env steps in {wall:.1f} s of the run's wall time: "
              f"{steps / wall:.0f} steps/s (evaluations included)")
    return 1 if differ else 0


# --- plot ------------------------------------------------------------------------------------

def plot(root, out_dir, names):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(out_dir, exist_ok=True)
    for name in names:
        s = run_state(root, name)
        if not s["curve"]:
            print(f"{name}: no evaluation yet, nothing written")
            continue
        source = ("final record" if s["status"] == "finished"
                  else f"checkpoint at step {s['steps']}")
        csv_path = os.path.join(out_dir, f"drl_evidence_{name}.csv")
        with open(csv_path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["step", "score_percent", "source"])
            for step, score in s["curve"]:
                w.writerow([step, score, source])
            for step, value, std, label in PAPER[name]:
                w.writerow([step, value, label])
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        steps = [p[0] / 1e6 for p in s["curve"]]
        ax.plot(steps, [p[1] for p in s["curve"]], "o-", label=f"ours, 1 student ({source})")
        for step, value, std, label in PAPER[name]:
            ax.axhline(value, color="grey", linestyle="--", label=label)
            if std:
                ax.axhspan(value - std, value + std, color="grey", alpha=0.15)
        ax.set_xlabel("env steps (millions)")
        ax.set_ylabel("% of the test set with return > 230")
        ax.set_title(name.replace("_", " "))
        ax.set_ylim(0, 100)
        ax.legend(fontsize=7, loc="upper left")
        fig.tight_layout()
        png_path = os.path.join(out_dir, f"drl_evidence_{name}.png")
        fig.savefig(png_path, dpi=120)
        plt.close(fig)
        print(f"{name}: {len(s['curve'])} points to step {s['curve'][-1][0]:,} -> {csv_path}, "
              f"{png_path}")


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("status")
    p.add_argument("root")
    p.add_argument("--only", action="append")
    p.add_argument("--json", action="store_true")
    p = sub.add_parser("compare")
    p.add_argument("a")
    p.add_argument("b")
    p = sub.add_parser("plot")
    p.add_argument("root")
    p.add_argument("out_dir")
    p.add_argument("--only", action="append")
    args = parser.parse_args()
    all_names = [name for name, _ in EXPERIMENTS]
    if args.command == "compare":
        sys.exit(compare(args.a, args.b))
    names = args.only or all_names
    if args.command == "status":
        if args.json:
            print(json.dumps([run_state(args.root, n) for n in names], indent=2))
        else:
            print_status(args.root, names)
    else:
        plot(args.root, args.out_dir, names)


if __name__ == "__main__":
    main()
