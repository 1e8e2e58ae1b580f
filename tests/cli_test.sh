#!/usr/bin/env bash
# End-to-end checks of the metaacl command line: help, errors, determinism, outputs.
#   tests/cli_test.sh path/to/metaacl
set -euo pipefail
metaacl=$(realpath "$1")
repo=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$metaacl" --help | grep "train" > /dev/null || fail "--help does not list train"
"$metaacl" train --help | grep -- "--teacher" > /dev/null || fail "train --help does not list --teacher"

# A wrong value gets a one-line error naming the flag, and a non-zero exit.
if "$metaacl" train --teacher nope --out "$work/x" 2> "$work/err"; then fail "unknown teacher accepted"; fi
grep -q -- "--teacher" "$work/err" || fail "error does not name --teacher: $(cat "$work/err")"
if "$metaacl" train --teacher random --episodes 0 --out "$work/x" 2> "$work/err"; then fail "0 episodes accepted"; fi
grep -q -- "--episodes" "$work/err" || fail "error does not name --episodes"
if "$metaacl" train --teacher random --student-type 9 --out "$work/x" 2> "$work/err"; then fail "type 9 accepted"; fi
grep -q "student-type" "$work/err" || fail "error does not name --student-type"
# The teacher's own checks against the task space name the flag, before anything is written.
if "$metaacl" train --teacher adr --adr-steps 0.1,2 --out "$work/x" 2> "$work/err"; then
  fail "an ADR step wider than the space accepted"; fi
grep -qF -- "--adr-steps: adr_steps[1] = 2 must be in (0, 1) (the width of y)" "$work/err" \
  || fail "wrong message for a wide ADR step: $(cat "$work/err")"
if "$metaacl" train --teacher adr --initial-task 0.5,-1 --out "$work/x" 2> "$work/err"; then
  fail "an initial task outside the space accepted"; fi
grep -qF -- "--initial-task: initial_task[1] = -1 must be in [0, 1] (the range of y)" "$work/err" \
  || fail "wrong message for an initial task outside: $(cat "$work/err")"
[ ! -e "$work/x/summary.json" ] || fail "a failed run wrote a summary"

# The same seed gives an identical progress.csv, whatever the thread count.
"$metaacl" train --teacher alp-gmm --episodes 6000 --eval-every 1000 --seed 5 --threads 1 --out "$work/a" --quiet
"$metaacl" train --teacher alp-gmm --episodes 6000 --eval-every 1000 --seed 5 --threads 2 --out "$work/b" --quiet
cmp "$work/a/progress.csv" "$work/b/progress.csv" || fail "same seed, different progress.csv"
[ "$(head -1 "$work/a/progress.csv")" = "episode,score" ] || fail "progress.csv header"
[ "$(wc -l < "$work/a/progress.csv")" -eq 8 ] || fail "progress.csv should hold episodes 0..6000 by 1000"
grep -q '"gmm_fits": 24' "$work/a/summary.json" || fail "6000 episodes should give 24 GMM fits"

# A finished run is not overwritten by accident.
if "$metaacl" train --teacher random --episodes 10 --out "$work/a" 2> "$work/err"; then fail "overwrote a run"; fi
grep -q -- "--overwrite" "$work/err" || fail "error does not mention --overwrite"
# Experiments: a malformed file is refused before anything is written.
printf 'budget: 100\nbudgett: 3\nconditions:\n  - {name: ALP-GMM, teacher: alp-gmm}\n' > "$work/bad.yaml"
if "$metaacl" run "$work/bad.yaml" --out "$work/bad" 2> "$work/err"; then fail "malformed experiment accepted"; fi
grep -q "budgett is not a known key" "$work/err" || fail "error does not name the key: $(cat "$work/err")"
[ ! -e "$work/bad" ] || fail "a refused experiment created its folder"

# A tiny experiment end to end: run, report (Markdown and JSON), plots.
cat > "$work/tiny.yaml" <<'YAML'
name: tiny
budget: 12000
eval_every: 3000
pretest_at: 3000
classroom: {students: 4, types: each}
test: {students: 2}
conditions:
  - {name: AGAIN-R, teacher: again}
  - {name: ALP-GMM, teacher: alp-gmm}
  - {name: Random, teacher: random}
YAML
"$metaacl" run "$work/tiny.yaml" --out "$work/tiny" --jobs 2 --quiet > "$work/table.md"
grep -q "| AGAIN-R |" "$work/table.md" || fail "run did not print the table"
for plot in learning_curves final_scores kc_pca task_sampling; do
  [ -s "$work/tiny/plots/$plot.png" ] || fail "missing plot $plot.png"
done
[ -s "$work/tiny/config.resolved.yaml" ] || fail "missing config.resolved.yaml"
[ ! -e "$work/tiny/plots/scores_by_student.png" ] || fail "scores_by_student.png without an online history"
# An online history: its plot beside the fixed protocol, its trajectories per condition.
cat > "$work/online.yaml" <<'YAML'
budget: 12000
eval_every: 3000
pretest_at: 3000
history: online
test: {students: 4, wave: 2}
conditions:
  - {name: AGAIN-R, teacher: again}
  - {name: ALP-GMM, teacher: alp-gmm}
YAML
"$metaacl" run "$work/online.yaml" --out "$work/online" --quiet --no-plots > /dev/null
"$metaacl" report "$work/online" --beside "$work/tiny" --pair AGAIN-R=AGAIN-R > /dev/null 2>&1 \
  || fail "report --beside failed"
[ -s "$work/online/plots/scores_by_student.png" ] || fail "missing plot scores_by_student.png"
"$metaacl" history "$work/online" --condition AGAIN-R | grep -q "(4 students" \
  || fail "history --condition did not list the online trajectories"
set +e
"$metaacl" report "$work/online" --beside "$work/tiny" --pair AGAIN-R > /dev/null 2> "$work/err"
[ $? -eq 2 ] && grep -q "give ONLINE=FIXED" "$work/err" || fail "a bad --pair was not refused"
"$metaacl" run "$work/online.yaml" --out "$work/online_slurm" --executor slurm > /dev/null 2> "$work/err"
[ $? -eq 2 ] && grep -q "does not chain waves" "$work/err" || fail "slurm took an online history"
set -e
"$metaacl" report "$work/tiny" --json --no-plots > "$work/report.json"
grep -q '"p_vs_baseline"' "$work/report.json" || fail "report --json lacks p_vs_baseline"
# A database in WAL mode without its -wal file (a crash, then the log lost): read, with a warning.
mkdir "$work/lost_log"
cp "$work/tiny/experiment.db" "$work/lost_log/"
sqlite3 "$work/lost_log/experiment.db" "PRAGMA journal_mode=WAL" > /dev/null  # the log goes at close
"$metaacl" report "$work/lost_log" --no-plots > "$work/lost.md" 2> "$work/err" || fail "report of a db without its log failed"
grep -q "experiment.db-wal is not beside it" "$work/err" || fail "no warning about the lost log: $(cat "$work/err")"
cmp -s <(grep '^|' "$work/lost.md") <(grep '^|' "$work/table.md") || fail "the table changed without the log"
grep -q '"Random"' "$work/report.json" || fail "report --json lacks a condition"
# The classroom's history H: a table, JSON for other programs, a clear error for a bad student.
"$metaacl" history "$work/tiny" > "$work/history.md"
grep -q "of 4 trajectories can be selected" "$work/history.md" || fail "history table: $(cat "$work/history.md")"
"$metaacl" history "$work/tiny" --json --student 1,3 > "$work/history.json"
grep -q '"reward_mean"' "$work/history.json" || fail "history --json lacks reward_mean"
if "$metaacl" history "$work/tiny" --student 9 2> "$work/err"; then fail "student 9 accepted"; fi
grep -q "no classroom student 9" "$work/err" || fail "history error: $(cat "$work/err")"
# Running again finds everything done.
"$metaacl" run "$work/tiny.yaml" --out "$work/tiny" --no-plots 2> "$work/err" > /dev/null
grep -q "0 runs computed, 10 found finished" "$work/err" || fail "resume did not skip finished runs: $(cat "$work/err")"

# Box2D envs: info, rollout (deterministic for a seed), render, and clear errors.
"$metaacl" env info --env parkour --body climber > "$work/info.json"
grep -q '"obs_dim": 34' "$work/info.json" || fail "climber obs_dim"
grep -q '"action_dim": 8' "$work/info.json" || fail "climber action_dim"
grep -q '"gate_y"' "$work/info.json" || fail "env info lacks the task dimensions"
"$metaacl" env rollout --env bipedal-walker --body short-walker --task 1,2 --episodes 2 --seed 4 > "$work/r1.json"
"$metaacl" env rollout --env bipedal-walker --body short-walker --task 1,2 --episodes 2 --seed 4 > "$work/r2.json"
grep -v steps_per_second "$work/r1.json" > "$work/r1"; grep -v steps_per_second "$work/r2.json" > "$work/r2"
cmp "$work/r1" "$work/r2" || fail "same seed, different rollout"
grep -q '"outcome"' "$work/r1.json" || fail "rollout lacks outcomes"
if "$metaacl" env rollout --env parkour --task 9,1 2> "$work/err"; then fail "gate_y 9 accepted"; fi
grep -q "gate_y" "$work/err" || fail "error does not name gate_y: $(cat "$work/err")"
if "$metaacl" env info --env parkour --body short-walker 2> "$work/err"; then fail "short-walker in parkour accepted"; fi
"$metaacl" render --env parkour --body climber --task 6,2 --steps 5 --lidar --out "$work/c.png" > /dev/null
"$metaacl" render --env bipedal-walker --sheet --count 4 --columns 2 --out "$work/s.png" > /dev/null
[ "$(head -c 4 "$work/c.png" | od -An -c | tr -d ' ')" = "211PNG" ] || fail "render did not write a PNG"
[ -s "$work/s.png" ] || fail "render --sheet wrote nothing"
# render replaces its PNG whole (a temporary file renamed into place), as report does its plots:
# a hard link to the old file keeps the old inode and the old picture.
ln "$work/c.png" "$work/old_c.png"; ln "$work/s.png" "$work/old_s.png"
"$metaacl" render --env parkour --task 3,2 --out "$work/c.png" > /dev/null
"$metaacl" render --env parkour --sheet --count 2 --out "$work/s.png" > /dev/null
[ "$(stat -c %i "$work/c.png")" != "$(stat -c %i "$work/old_c.png")" ] || fail "render rewrote c.png in place"
[ "$(stat -c %i "$work/s.png")" != "$(stat -c %i "$work/old_s.png")" ] || fail "render --sheet rewrote s.png in place"
! cmp -s "$work/c.png" "$work/old_c.png" || fail "render wrote the same picture for another task"
# SIGTERM: the run checkpoints, exits with 75 and says how to resume; resuming gives the
# uninterrupted run's progress.csv.
"$metaacl" train --teacher alp-gmm --episodes 60000 --eval-every 5000 --seed 3 --out "$work/whole" --quiet
"$metaacl" train --teacher alp-gmm --episodes 60000 --eval-every 5000 --seed 3 --out "$work/cut" \
  --checkpoint-every 2000 --quiet 2> "$work/err" & pid=$!
for _ in $(seq 100); do ls "$work/cut/checkpoint" 2>/dev/null | grep -q '^step-' && break; sleep 0.05; done
kill -TERM "$pid"; status=0; wait "$pid" || status=$?
if [ "$status" -eq 0 ]; then
  echo "note: the run finished before SIGTERM reached it"
else
  [ "$status" -eq 75 ] || fail "SIGTERM exit code $status, expected 75: $(cat "$work/err")"
  grep -q "run the same command again to resume" "$work/err" || fail "no resume hint: $(cat "$work/err")"
  [ ! -e "$work/cut/summary.json" ] || fail "an interrupted run wrote its summary"
  "$metaacl" train --teacher alp-gmm --episodes 60000 --eval-every 5000 --seed 3 --out "$work/cut" \
    --checkpoint-every 2000 --quiet
fi
cmp "$work/whole/progress.csv" "$work/cut/progress.csv" || fail "resumed run differs"
[ ! -e "$work/cut/checkpoint" ] || fail "checkpoints left after the run finished"

# Reliability (docs/reliability.md): a second train into the same --out is refused by name while
# the first one checkpoints; removing a checkpoint's tape.bin (as an old error said) no longer
# leaves the run stuck: it starts over and gives the uninterrupted run's progress.csv.
"$metaacl" train --teacher alp-gmm --episodes 60000 --eval-every 5000 --seed 3 --out "$work/dup" \
  --checkpoint-every 2000 --quiet 2> /dev/null & pid=$!
for _ in $(seq 200); do ls "$work/dup/checkpoint" 2>/dev/null | grep -q '^step-[0-9]*$' && break; sleep 0.05; done
set +e
"$metaacl" train --teacher alp-gmm --episodes 60000 --eval-every 5000 --seed 3 --out "$work/dup" \
  --checkpoint-every 2000 --quiet 2> "$work/err"; second=$?
kill -TERM "$pid"; wait "$pid"; first=$?
set -e
if [ "$first" -eq 75 ]; then
  [ "$second" -ne 0 ] && grep -q "is being written by process $pid" "$work/err" ||
    fail "a second train into one --out: $(cat "$work/err")"
  rm "$work/dup/checkpoint"/step-*/tape.bin
  "$metaacl" train --teacher alp-gmm --episodes 60000 --eval-every 5000 --seed 3 --out "$work/dup" \
    --checkpoint-every 2000 --quiet 2> "$work/err" || fail "stuck after tape.bin was removed: $(cat "$work/err")"
  cmp "$work/whole/progress.csv" "$work/dup/progress.csv" || fail "restarted run differs"
else
  echo "note: the first train finished before the second started"
fi

# A `run` interrupted mid-run says, when run again, which runs continue from their checkpoint
# (as run-task does), and finishes with the uninterrupted experiment's runs.
cat > "$work/cut.yaml" <<'YAML'
name: cut
budget: 60000
eval_every: 5000
pretest_at: 5000
checkpoint_every: 2000
classroom: {students: 1}
test: {students: 1}
conditions:
  - {name: ALP-GMM, teacher: alp-gmm}
YAML
"$metaacl" run "$work/cut.yaml" --out "$work/run_cut" --jobs 1 --no-plots 2> "$work/err" > /dev/null & pid=$!
for _ in $(seq 200); do
  find "$work/run_cut/checkpoints" -name 'step-*' 2>/dev/null | grep -q . && break; sleep 0.05
done
kill -TERM "$pid"; status=0; wait "$pid" || status=$?
if [ "$status" -eq 0 ]; then
  echo "note: the experiment finished before SIGTERM reached it"
else
  [ "$status" -eq 75 ] || fail "run: SIGTERM exit code $status, expected 75: $(cat "$work/err")"
  "$metaacl" run "$work/cut.yaml" --out "$work/run_cut" --jobs 1 --no-plots 2> "$work/err" > /dev/null
  grep -Eq "^classroom/ALP-GMM/0: resuming from the checkpoint at step [0-9]+$" "$work/err" ||
    fail "a resumed run did not say so: $(cat "$work/err")"
fi
"$metaacl" run "$work/cut.yaml" --out "$work/run_whole" --jobs 1 --no-plots --quiet > /dev/null
"$metaacl" report "$work/run_cut" --json --no-plots > "$work/cut.json"
"$metaacl" report "$work/run_whole" --json --no-plots > "$work/whole.json"
cmp "$work/cut.json" "$work/whole.json" || fail "the resumed experiment's report differs"

# --executor slurm --dry-run: the scripts and sbatch lines, nothing submitted; bad options refused.
"$metaacl" run "$repo/configs/quickstart.yaml" --out "$work/sl" --executor slurm --dry-run \
  --slurm-time 02:00:00 --slurm-partition short --slurm-arg=--qos=long > "$work/lines" 2> /dev/null
grep -q "sbatch --parsable .*classroom-1.sh" "$work/lines" || fail "no classroom sbatch line"
grep -q "dependency=afterok" "$work/lines" || fail "no dependency in: $(cat "$work/lines")"
grep -q "#SBATCH --array=0-47" "$work/sl/slurm/test-1.sh" || fail "test array size"
grep -q "#SBATCH --partition=short" "$work/sl/slurm/test-1.sh" || fail "partition missing"
grep -q "#SBATCH --qos=long" "$work/sl/slurm/test-1.sh" || fail "--slurm-arg missing"
grep -q "#SBATCH --signal=B:TERM@120" "$work/sl/slurm/test-1.sh" || fail "no pre-timeout signal"
[ "$(wc -l < "$work/sl/slurm/classroom-1.tasks")" -eq 24 ] || fail "classroom task list"
[ ! -e "$work/sl/slurm/submissions.json" ] || fail "a dry run recorded a submission"
# run-task reads the configuration the folder saved (slurm/config.bin), not config.resolved.yaml,
# which is for people: a broken copy changes nothing, and the record is the folder's.
cp -r "$work/sl" "$work/sl_edited"
echo 'budget: [not yaml' > "$work/sl_edited/config.resolved.yaml"
"$metaacl" run-task "$work/sl_edited" --tasks "$work/sl_edited/slurm/classroom-1.tasks" --index 0 \
  2> "$work/err" || fail "run-task read config.resolved.yaml: $(cat "$work/err")"
"$metaacl" status "$work/sl_edited" | grep -q "| classroom | ALP-GMM | 1 of 24 |" ||
  fail "the record run-task wrote is not the folder's: $("$metaacl" status "$work/sl_edited" 2>&1)"
if "$metaacl" run "$repo/configs/quickstart.yaml" --out "$work/sl" --executor slurm --dry-run \
  --slurm-time soon 2> "$work/err"; then fail "--slurm-time soon accepted"; fi
grep -q -- "--slurm-time" "$work/err" || fail "error does not name --slurm-time: $(cat "$work/err")"
"$metaacl" status "$work/sl" | grep -q "| test | AGAIN-R | 0 of 12 | 0 | 12 | 0 |" || fail "status of a new folder"
"$metaacl" status "$work/sl" --json | grep -q '"pending": 12' || fail "status --json"
# A plot is replaced whole (a temporary file renamed into place), never rewritten in place: a
# hard link to the old file keeps the old inode.
ln "$work/tiny/plots/final_scores.png" "$work/old_plot.png"
"$metaacl" report "$work/tiny" > /dev/null 2>&1 || fail "report failed"
[ "$(stat -c %i "$work/tiny/plots/final_scores.png")" != "$(stat -c %i "$work/old_plot.png")" ] ||
  fail "report rewrote final_scores.png in place"
# status: an squeue that does not answer is stopped; an error text that is not UTF-8 still gives
# JSON.
mkdir -p "$work/bin"
printf '#!/bin/sh\nsleep 600\n' > "$work/bin/squeue"; chmod +x "$work/bin/squeue"
printf '[{"number": 1, "jobs": [{"phase": "classroom", "job_id": "41", "tasks": 24, "script": "",
  "task_list": "%s", "command": ""}]}]\n' "$work/sl/slurm/classroom-1.tasks" > "$work/sl/slurm/submissions.json"
mkdir -p "$work/sl/errors/test/AGAIN-R"
printf 'bad byte \xff\xfe here\n' > "$work/sl/errors/test/AGAIN-R/0.txt"
start=$SECONDS
PATH="$work/bin:$PATH" METAACL_SLURM_TIMEOUT=1 timeout 30 "$metaacl" status "$work/sl" > "$work/st" ||
  fail "status with a hanging squeue: $(cat "$work/st")"
[ $((SECONDS - start)) -lt 15 ] || fail "status waited $((SECONDS - start)) s for squeue"
grep -q "squeue did not answer: .*did not answer within 1 s" "$work/st" || fail "status: $(cat "$work/st")"
PATH="$work/bin:$PATH" METAACL_SLURM_TIMEOUT=1 timeout 30 "$metaacl" status "$work/sl" --json > "$work/st.json" ||
  fail "status --json with a non-UTF-8 error text"
python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); assert d["slurm"]["answered"] is False' \
  "$work/st.json" || fail "status --json is not JSON: $(head -c 300 "$work/st.json")"
echo "cli tests passed"
