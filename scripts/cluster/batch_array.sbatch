#!/usr/bin/env bash
# One shard of a crashlab batch per task of a Slurm job array (docs/cluster.md).
#
#   sbatch --array=1-N scripts/cluster/batch_array.sbatch CRASHLAB INPUT OUTROOT [batch flags...]
#
# Task K of N runs `crashlab batch INPUT --shard K/N --out OUTROOT/shard-K`
# on the cores Slurm gave it; `crashlab merge OUTROOT/shard-* --out DIR` then
# joins the N folders into exactly what one machine writes. A task run again
# (requeued, or the array resubmitted) reuses the inputs its shard finished.
#SBATCH --job-name=crashlab-batch
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
if [ $# -lt 3 ] || [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "usage: sbatch --array=1-N $0 CRASHLAB INPUT OUTROOT [crashlab batch flags...]" >&2
  exit 2
fi
crashlab=$1 input=$2 root=$3
shift 3
k=$SLURM_ARRAY_TASK_ID
n=${SLURM_ARRAY_TASK_COUNT:-$SLURM_ARRAY_TASK_MAX}
command=${CRASHLAB_COMMAND:-batch}
echo "crashlab batch: task $k/$n on $(hostname -s), ${SLURM_CPUS_PER_TASK:-1} core(s): $command"
"$crashlab" "$command" "$input" --out "$root/shard-$k" --shard "$k/$n" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" "$@"
echo "crashlab batch: task $k/$n done: $root/shard-$k"
