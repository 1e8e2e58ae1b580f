#!/usr/bin/env bash
# The Slurm executor against a real Slurm: a private single-node cluster (munged, slurmctld,
# slurmd with their own configuration, state and ports in a temporary folder) is started,
# and every daemon it started is stopped by pid on exit, whatever the outcome.
#   Scenario 1: a small toy experiment through --executor slurm gives the report of a local run.
#   Scenario 2: a tiny Box2D experiment with frequent checkpoints; one running array task is
#               requeued mid-run (scontrol requeue), resumes from its checkpoint, and the
#               results equal those of an uninterrupted local run.
# Needs root and Debian's slurmctld, slurmd, slurm-client, munge (scripts/install-deps);
# without them it fails and says why.
set -euo pipefail
metaacl=$(realpath "$1")
repo=$(cd "$(dirname "$0")/.." && pwd)
fail() { echo "slurm_test: FAILED: $*" >&2; exit 1; }

[[ $(id -u) -eq 0 ]] || fail "must run as root (the private slurmd and munged run as root)"
for tool in munged slurmctld slurmd sbatch squeue scontrol sinfo; do
  command -v "$tool" >/dev/null || fail "$tool is missing: run scripts/install-deps"
done

tmp=$(mktemp -d /tmp/metaacl_slurm.XXXXXX)
pids=()
cleanup() {
  for pidfile in "$tmp/d.pid" "$tmp/ctld.pid" "$tmp/munged.pid"; do
    [[ -s $pidfile ]] && kill "$(cat "$pidfile")" 2>/dev/null || true
  done
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  sleep 1
  for pidfile in "$tmp/d.pid" "$tmp/ctld.pid" "$tmp/munged.pid"; do
    [[ -s $pidfile ]] && kill -9 "$(cat "$pidfile")" 2>/dev/null || true
  done
  rm -rf "$tmp"
}
trap cleanup EXIT
# A signal (ctest's timeout, Ctrl-C) exits through the EXIT trap too, so the daemons still go.
trap 'exit 1' TERM INT HUP

# Two free ports in a block nobody else here uses.
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
base=$((20000 + RANDOM % 20000))
while ! port_free "$base" || ! port_free $((base + 1)); do base=$((base + 2)); done

# munge: a private daemon on its own socket, with the machine's key or a fresh one.
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool"
key=/etc/munge/munge.key
if [[ ! -r $key ]]; then key=$tmp/munge/munge.key; mungekey -c -k "$key"; fi
cp "$key" "$tmp/munge/key" && chmod 600 "$tmp/munge/key"
munged --force --socket="$tmp/munge/socket" --key-file="$tmp/munge/key" \
  --pid-file="$tmp/munged.pid" --log-file="$tmp/munge/log" --seed-file="$tmp/munge/seed" \
  || fail "munged did not start: $(cat "$tmp/munge/log" 2>/dev/null)"

host=$(hostname)
# The daemons talk over loopback: the hostname need not resolve (a fresh chroot's does not).
export SLURM_CONF=$tmp/slurm.conf
cat > "$SLURM_CONF" <<CONF
ClusterName=metaacltest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$base
SlurmdPort=$((base + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/ctld.pid
SlurmdPidFile=$tmp/d.pid
SlurmctldLogFile=$tmp/ctld.log
SlurmdLogFile=$tmp/d.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
MinJobAge=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start: $(tail -5 "$tmp/ctld.log" 2>/dev/null)"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start: $(tail -5 "$tmp/d.log" 2>/dev/null)"
for _ in $(seq 60); do
  sinfo -h -o '%T' 2>/dev/null | grep -qE '^idle' && break
  sleep 1
done
sinfo -h -o '%T' | grep -qE '^idle' || fail "the node never became idle: $(tail -5 "$tmp/d.log")"
echo "slurm_test: single-node Slurm up on ports $base-$((base + 1))"

# Waits for a job to leave the queue (up to $2 seconds) and checks it completed.
wait_job() {
  local job=$1 limit=$2
  for _ in $(seq "$limit"); do
    squeue -h -j "$job" 2>/dev/null | grep -q . || return 0
    sleep 1
  done
  squeue; fail "job $job still queued after $limit s"
}

# Scenario 1: the toy, in a folder whose name holds a space, quotes, '#' and '%' (quoted in the
# #SBATCH lines as sbatch parses them, '%' doubled in the log names; docs/reliability.md) (the whole quickstart with METAACL_SLURM_TEST_FULL=1, a reduced one else).
toy_slurm="$tmp/toy slurm #1 'q' 50%"
toy_sets=(--set classroom.students=8 --set test.students=4 --set budget=40000
          --set eval_every=10000 --set pretest_at=10000)
[[ ${METAACL_SLURM_TEST_FULL:-0} == 1 ]] && toy_sets=(--set jobs=0)
"$metaacl" run "$repo/configs/quickstart.yaml" --out "$tmp/toy_local" "${toy_sets[@]}" --quiet --no-plots >/dev/null
"$metaacl" run "$repo/configs/quickstart.yaml" --out "$toy_slurm" "${toy_sets[@]}" \
  --executor slurm --slurm-time 00:10:00 > "$tmp/submit.txt"
cat "$tmp/submit.txt"
collect=$(awk '/submitted collect job/ {print $4}' "$tmp/submit.txt")
[[ -n $collect ]] || fail "no collect job in: $(cat "$tmp/submit.txt")"
wait_job "$collect" 900
[[ -f $toy_slurm/report.json ]] || { cat "$toy_slurm"/slurm/logs/* | tail -20; fail "the collect job wrote no report"; }
"$metaacl" report "$tmp/toy_local" --json --no-plots > "$tmp/local.json"
"$metaacl" report "$toy_slurm" --json --no-plots > "$tmp/slurm.json"
diff "$tmp/local.json" "$tmp/slurm.json" || fail "the Slurm report differs from the local one"
"$metaacl" status "$toy_slurm" | tee "$tmp/status.txt"
grep -qE '\| test \| AGAIN-R \| ([0-9]+) of \1 \|' "$tmp/status.txt" || fail "status does not count the finished runs"
[[ -z ${METAACL_SLURM_TEST_REPORT:-} ]] || cp "$tmp/slurm.json" "$METAACL_SLURM_TEST_REPORT"
echo "slurm_test: scenario 1 passed (identical report)"

# Scenario 2: Box2D, one task requeued in the middle of its run. The budget makes a run last a few
# seconds (60k steps of (32, 32) networks: 3–13 s on one core since the SAC update was written by
# hand; at 4000 steps a run was over in 0.5 s, often before the requeue landed).
cat > "$tmp/box2d.yaml" <<YAML
name: box2d_requeue
seed: 4
env: {name: bipedal-walker, bodies: [short-walker]}
budget: 60000
eval_every: 30000
pretest_at: 30000
classroom: {students: 0}
test: {students: 2}
alp_gmm: {fit_rate: 4, bootstrap: 4}
sac: {hidden_sizes: [32, 32], batch_size: 64, start_steps: 200, replay_capacity: 10000}
report: {baseline: ALP-GMM}
conditions:
  - {name: ALP-GMM, teacher: alp-gmm}
  - {name: Random, teacher: random}
YAML
"$metaacl" run "$tmp/box2d.yaml" --out "$tmp/box2d_local" --quiet --no-plots >/dev/null
"$metaacl" run "$tmp/box2d.yaml" --out "$tmp/box2d_slurm" --set checkpoint_every=2000 \
  --executor slurm > "$tmp/submit2.txt"
test_job=$(awk '/submitted test job/ {print $4}' "$tmp/submit2.txt")
collect=$(awk '/submitted collect job/ {print $4}' "$tmp/submit2.txt")
# The first task with a checkpoint and still running is requeued.
requeued=""
for _ in $(seq 120); do
  for dir in "$tmp"/box2d_slurm/checkpoints/test/*/*; do
    [[ -d $dir ]] || continue
    ls "$dir" | grep -q '^step-' || continue
    line="test	$(basename "$dir")	$(basename "$(dirname "$dir")")"
    index=$(grep -nxF "$line" "$tmp/box2d_slurm/slurm/test-1.tasks" | cut -d: -f1)
    [[ -n $index ]] || continue
    task="${test_job}_$((index - 1))"
    if squeue -h -j "$task" -o '%T' 2>/dev/null | grep -q RUNNING; then
      scontrol requeue "$task" && requeued=$task && break 2
    fi
  done
  sleep 0.5
done
[[ -n $requeued ]] || fail "no running task with a checkpoint to requeue"
echo "slurm_test: requeued $requeued"
wait_job "$collect" 300
if ! grep -h "resuming from the checkpoint" "$tmp"/box2d_slurm/slurm/logs/test-1-*; then
  tail -n 4 "$tmp"/box2d_slurm/slurm/logs/test-1-* >&2  # what each task said, for a diagnosis
  sacct -j "$test_job" -o JobID,State,Start,End -n 2>/dev/null >&2 || true
  fail "the requeued task did not resume from its checkpoint"
fi
"$metaacl" report "$tmp/box2d_local" --json --no-plots > "$tmp/local2.json"
"$metaacl" report "$tmp/box2d_slurm" --json --no-plots > "$tmp/slurm2.json"
diff "$tmp/local2.json" "$tmp/slurm2.json" || fail "the Slurm report differs from the local one"
curves() { sqlite3 "$1/experiment.db" 'SELECT * FROM curves ORDER BY 1,2,3,4'; }
if command -v sqlite3 >/dev/null; then
  diff <(curves "$tmp/box2d_local") <(curves "$tmp/box2d_slurm") || fail "learning curves differ"
fi
[[ ! -d $tmp/box2d_slurm/checkpoints/test/ALP-GMM/0 ]] || fail "checkpoints left after commit"
echo "slurm_test: scenario 2 passed (requeued task resumed; identical results)"
echo "slurm_test: 2 passed, 0 failed"
