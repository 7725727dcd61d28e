#!/usr/bin/env bash
# A Slurm job array for an snet sweep: each array task runs one shard, the last step merges.
#   sbatch --array=1-4 scripts/slurm-sweep.sh SCENARIO OUT [sweep options…]
#   (after the array)  snet merge OUT/shard-* --out OUT/all
# Outside Slurm, set SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT by hand (the tests do).
#SBATCH --job-name=snet-sweep
#SBATCH --cpus-per-task=4
set -euo pipefail
scenario=$1
out=$2
shift 2
snet=${SNET:-snet}
k=${SLURM_ARRAY_TASK_ID:?set by Slurm: the index of this task, from 1}
n=${SLURM_ARRAY_TASK_COUNT:?set by Slurm: the number of tasks}
exec "$snet" sweep "$scenario" "$@" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
    --shard "$k/$n" --out "$out/shard-$k"
