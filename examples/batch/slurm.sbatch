#!/bin/bash
# zeroset batch as a Slurm job array: array task I of N renders shard I/N of the scenes into
# $OUT/shard-I; `zeroset batch merge` then makes one report and one JUnit file of them.
#
#   jobid=$(sbatch --parsable --array=0-3 examples/batch/slurm.sbatch)
#   sbatch --dependency=afterany:$jobid --wrap \
#       'zeroset batch merge batch-out/shard-* -o batch-out/merged'
#
# The array must be 0-(N-1): the task id is the shard index and the task count N. A task exits
# with zeroset batch's own code (3: differences, 4: errors), so Slurm shows which shards did not
# pass; merge with afterany so that the report is made either way. Settings come from the
# environment (sbatch passes it on): ZEROSET, SCENES, REFERENCES, OUT.
#SBATCH --job-name=zeroset-batch
#SBATCH --array=0-3
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=zeroset-batch-%A_%a.out
set -euo pipefail

zeroset="${ZEROSET:-zeroset}"
scenes="${SCENES:-tests/scenes}"
references="${REFERENCES:-tests/references}"
out="${OUT:-batch-out}"

index="${SLURM_ARRAY_TASK_ID:?submit as a job array: sbatch --array=0-(N-1) $0}"
count="${SLURM_ARRAY_TASK_COUNT:?submit as a job array: sbatch --array=0-(N-1) $0}"
if [ "${SLURM_ARRAY_TASK_MIN:-0}" != 0 ] || [ "${SLURM_ARRAY_TASK_MAX:-$((count - 1))}" != $((count - 1)) ]; then
  echo "slurm.sbatch: the array must be 0-$((count - 1)) (one task per shard, no step)" >&2
  exit 2
fi

# Render on the CPUs Slurm gave this task, not on every core of the node.
threads="${SLURM_CPUS_PER_TASK:-${SLURM_CPUS_ON_NODE:-1}}"
exec "$zeroset" batch "$scenes" --references "$references" -o "$out/shard-$index" \
  --shard "$index/$count" --threads "$threads"
