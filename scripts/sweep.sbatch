#!/bin/bash
# A sweep as a Slurm job array, one shard per array task (README, "On a cluster"). From the
# repository's root, on a cluster whose nodes see this folder:
#   jobid=$(sbatch --parsable scripts/sweep.sbatch)
#   sbatch --dependency=afterany:$jobid --wrap "$PWD/build/src/experiments/cera sweep --merge $PWD/results/sweep-sonar_noise"
# A task that was cut off (cancelled, preempted, out of time) is finished by submitting it again,
# with its own number: sbatch --array=3 scripts/sweep.sbatch (--resume reruns only its episodes
# without a complete result). CERA, SWEEP and OUT in the environment override the defaults below
# (sbatch passes the environment on).
#SBATCH --job-name=cera-sweep
#SBATCH --array=1-4
#SBATCH --cpus-per-task=2
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
shards=4  # the size of --array above: a task resubmitted alone keeps its shard of the four
cera="${CERA:-$PWD/build/src/experiments/cera}"
sweep="${SWEEP:-scenarios/sweeps/sonar_noise.xml}"
out="${OUT:-$PWD/results/sweep-$(basename "$sweep" .xml)}"
# exec: scancel's SIGTERM reaches the sweep itself, which stops its episodes cleanly
exec "$cera" sweep "$sweep" --out "$out" --shard "$SLURM_ARRAY_TASK_ID/$shards" -j "${SLURM_CPUS_PER_TASK:-1}" --resume
