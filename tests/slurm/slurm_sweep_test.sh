#!/usr/bin/env bash
# The README's Slurm job array on a real one-node cluster (label "slurm"): Debian's slurm-wlm and
# munge, slurmctld and slurmd on this machine with a generated slurm.conf, scripts/sweep.sbatch
# submitted as a 4-task array over an 8-episode sweep, one task cancelled midway with scancel
# and resubmitted (--resume), then the README's --merge job. Passes when every episode is
# complete exactly once and the merge exits 0; the cluster is always stopped, and nothing of it
# may be left running. Where the cluster cannot be started (not root, no packages, daemons that
# do not come up) it says why and exits 77, which CTest reports as skipped, never as passed.
#   tests/slurm/slurm_sweep_test.sh CERA_BINARY SOURCE_DIR WORK_DIR
set -uo pipefail
cera="$1" source_dir="$2" work="$3"
skip() { echo "SKIPPED: $*"; exit 77; }
fail() { echo "FAILED: $*"; exit 1; }

[[ "$(id -u)" == 0 ]] || skip "the Slurm test starts slurmctld, slurmd and munged, which needs root (uid $(id -u))"
for tool in munged mungekey slurmctld slurmd sbatch squeue scancel sinfo scontrol runuser; do
  command -v "$tool" > /dev/null || skip "no '$tool' (scripts/setup.sh installs slurm-wlm and munge)"
done
id munge > /dev/null 2>&1 || skip "no munge user (the munge package makes it)"

scratch="$work/slurm-test"
rm -rf "$scratch"
mkdir -p "$scratch"/{state,spool,log,run,munge}
chmod 755 "$scratch" "$scratch/munge"
export SLURM_CONF="$scratch/slurm.conf"

stop_cluster() {
  scancel --quiet --user=root > /dev/null 2>&1  # jobs of this cluster only (SLURM_CONF)
  for pidfile in "$scratch/slurmd.pid" "$scratch/slurmctld.pid" "$scratch/munge/munged.pid"; do
    [[ -s "$pidfile" ]] || continue
    local pid
    pid="$(cat "$pidfile")"
    kill "$pid" 2> /dev/null || continue
    for _ in $(seq 100); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    if kill -0 "$pid" 2> /dev/null; then
      echo "slurm test: $pidfile: pid $pid ignored SIGTERM for 10 s; killing it"
      kill -KILL "$pid" 2> /dev/null
    fi
  done
}
left_running() {  # processes of this test's cluster or sweep still alive (their arguments name the scratch folder)
  ps -eo pid=,args= | grep -F "$scratch" | grep -v -e grep -e "$0" || true
}
finish() {
  local code=$?
  stop_cluster
  sleep 0.5
  local left
  left="$(left_running)"
  if [[ -n "$left" ]]; then
    echo "FAILED: still running after the cluster stopped:"
    echo "$left"
    code=1
  fi
  exit "$code"
}
trap finish EXIT

# --- the cluster ------------------------------------------------------------------------
host="$(hostname -s)"
free_port() {  # a port nothing listens on, from the pid so that runs side by side differ
  local p=$((30000 + ($$ * 7 + $1) % 20000))
  while (echo > "/dev/tcp/127.0.0.1/$p") 2> /dev/null; do p=$((p + 1)); done
  echo "$p"
}
ctld_port="$(free_port 0)"
slurmd_port="$(free_port 1)"
[[ "$slurmd_port" == "$ctld_port" ]] && slurmd_port=$((ctld_port + 1))

chown munge:munge "$scratch/munge"
mungekey --create --keyfile="$scratch/munge/munge.key" > /dev/null 2>&1 || skip "mungekey could not make a key"
chown munge:munge "$scratch/munge/munge.key"
chmod 600 "$scratch/munge/munge.key"
runuser -u munge -- munged --socket="$scratch/munge/munge.socket" --pid-file="$scratch/munge/munged.pid" \
  --log-file="$scratch/munge/munged.log" --seed-file="$scratch/munge/munged.seed" \
  --key-file="$scratch/munge/munge.key" \
  || skip "munged did not start: $(tail -3 "$scratch/munge/munged.log" 2> /dev/null)"

cat > "$SLURM_CONF" <<EOF
# a one-node cluster for the Slurm test (platform-notes.md: what made it start on this machine kind)
ClusterName=ceratest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$scratch/munge/munge.socket
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/pgid
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
StateSaveLocation=$scratch/state
SlurmdSpoolDir=$scratch/spool
SlurmctldPidFile=$scratch/slurmctld.pid
SlurmdPidFile=$scratch/slurmd.pid
SlurmctldLogFile=$scratch/log/slurmctld.log
SlurmdLogFile=$scratch/log/slurmd.log
ReturnToService=2
KillWait=10
MinJobAge=600
SchedulerParameters=sched_interval=1
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -f "$SLURM_CONF" || skip "slurmctld did not start: $(tail -3 "$scratch/log/slurmctld.log" 2> /dev/null)"
slurmd -f "$SLURM_CONF" || skip "slurmd did not start: $(tail -3 "$scratch/log/slurmd.log" 2> /dev/null)"
for _ in $(seq 60); do
  [[ "$(sinfo -h -o %t 2> /dev/null)" == idle ]] && break
  sleep 0.5
done
[[ "$(sinfo -h -o %t 2> /dev/null)" == idle ]] \
  || skip "the node did not come up idle within 30 s: $(sinfo -h 2>&1); $(tail -3 "$scratch/log/slurmd.log")"
echo "slurm test: one-node cluster up ($host, ports $ctld_port/$slurmd_port)"

# --- the sweep: 8 episodes, 4 shards ----------------------------------------------------
# realtime at 10x: each episode takes 2 s of wall time however fast the build, long enough to be
# caught running and cancelled
mkdir -p "$scratch/job"
cat > "$scratch/job/short.xml" <<EOF
<scenario name="short">
  <world mjcf="$source_dir/models/mjcf/worlds/office.xml"/>
  <run duration_s="20" mode="realtime" realtime_factor="10"/>
  <video enabled="false"/>
  <trace level="none"/>
</scenario>
EOF
cat > "$scratch/job/sweep.xml" <<EOF
<sweep name="slurm">
  <scenario file="short.xml"/>
  <seeds values="1-4"/>
  <vary path="noise.sonar.range_sd_m" values="0, 0.02"/>
</sweep>
EOF
out="$scratch/job/results"
export CERA="$cera" SWEEP="$scratch/job/sweep.xml" OUT="$out"
cd "$scratch/job" || fail "no job folder"

# the README's job array and merge, as it gives them
grep -qF 'jobid=$(sbatch --parsable scripts/sweep.sbatch)' "$source_dir/README.md" \
  || fail "README.md no longer submits scripts/sweep.sbatch as this test does"
while IFS= read -r line; do  # the README shows the script: every line but its comments
  [[ "$line" == "#!"* || "$line" == "#SBATCH"* || ( "$line" != "#"* && -n "$line" ) ]] || continue
  grep -qxF "    $line" "$source_dir/README.md" || fail "README.md's job array lacks this line of scripts/sweep.sbatch: $line"
done < "$source_dir/scripts/sweep.sbatch"
wait_for() {  # wait_for JOB... : until no job of these is queued or running (at most 10 min)
  for _ in $(seq 1200); do
    [[ -z "$(squeue -h -j "$(IFS=,; echo "$*")" 2> /dev/null)" ]] && return 0
    sleep 0.5
  done
  fail "jobs $* still queued or running after 10 minutes: $(squeue)"
}
array="$(sbatch --parsable "$source_dir/scripts/sweep.sbatch")" || fail "sbatch refused the job array"
echo "slurm test: job array $array submitted"

# shard 1 of 4 holds episodes 0 and 4; cancel its task once both run and neither is done
shard1=("$out/0_noise.sonar.range_sd_m=0_seed1" "$out/4_noise.sonar.range_sd_m=0.02_seed1")
for _ in $(seq 1200); do
  [[ -e "${shard1[0]}/scenario.xml" && -e "${shard1[1]}/scenario.xml" ]] && break
  sleep 0.05
done
[[ -e "${shard1[0]}/metrics.json" || -e "${shard1[1]}/metrics.json" ]] && fail "shard 1 ended before it could be cancelled midway"
[[ -e "${shard1[0]}/scenario.xml" ]] || fail "shard 1 never started: $(cat slurm-"${array}"_1.out 2> /dev/null)"
sleep 0.5
scancel "${array}_1"
echo "slurm test: task ${array}_1 cancelled midway"
wait_for "$array"
for e in "${shard1[@]}"; do
  status="$(grep -o '"status": "[a-z_]*"' "$e/metrics.json" "$e/exit.json" 2> /dev/null | head -1)"
  [[ "$status" == *interrupted* ]] || fail "$e: expected the cancelled task's episode to be interrupted, got '${status:-no record}'"
done

# resubmitted alone with its own number; the README's merge after it
again="$(sbatch --parsable --array=1 "$source_dir/scripts/sweep.sbatch")" || fail "sbatch refused the resubmission"
merge="$(sbatch --parsable --dependency="afterany:$array:$again" --wrap "$cera sweep --merge $out")" || fail "sbatch refused the merge"
wait_for "$again" "$merge"

# --- what must hold ---------------------------------------------------------------------
grep -q "shard 1/4: 2 episodes: 2 completed, 0 complete already" "slurm-${again}_1.out" \
  || fail "the resubmitted shard did not run exactly its 2 episodes: $(cat "slurm-${again}_1.out")"
for k in 2 3 4; do
  grep -q "shard $k/4: 2 episodes: 2 completed, 0 complete already, 0 failed, 0 interrupted" "slurm-${array}_$k.out" \
    || fail "shard $k: $(cat "slurm-${array}_$k.out")"
done
merge_job="$(scontrol -o show job "$merge")"
merge_state="$(grep -o 'JobState=[A-Z_]*' <<< "$merge_job") $(grep -o ' ExitCode=[0-9:]*' <<< "$merge_job")"
[[ "$merge_state" == "JobState=COMPLETED  ExitCode=0:0" ]] || fail "the merge job: $merge_state; $(cat "slurm-$merge.out")"
grep -q "merged 8 episodes: 8 complete, 0 failed or interrupted, 0 missing" "slurm-$merge.out" || fail "merge: $(cat "slurm-$merge.out")"
folders=("$out"/[0-9]_*)
[[ "${#folders[@]}" == 8 ]] || fail "expected 8 episode folders, found ${#folders[@]}"
for e in "${folders[@]}"; do
  grep -q '"status": "completed"' "$e/metrics.json" || fail "$e: not completed"
done
rows="$(tail -n +2 "$out/summary.csv" | wc -l)"
completed="$(grep -c ',completed,' "$out/summary.csv")"
[[ "$rows" == 8 && "$completed" == 8 ]] || fail "summary.csv: $rows rows, $completed completed (expected 8 and 8)"
echo "slurm test: passed (array $array, resubmitted $again, merge $merge)"
