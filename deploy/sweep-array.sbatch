#!/usr/bin/env bash
# A campaign as a Slurm job array: task I runs shard I of N (hil reads SLURM_ARRAY_TASK_ID,
# less SLURM_ARRAY_TASK_MIN). Submit with `sbatch deploy/sweep-array.sbatch`, then merge:
#   hil sweep merge results/shard-* --out results/merged
#SBATCH --job-name=hil-sweep
#SBATCH --array=0-7
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --output=results/slurm-%A_%a.log
set -euo pipefail
mkdir -p results
# `{shard}` in --out becomes this task's index; --jobs follows the CPUs Slurm gave the task.
exec hil sweep random-encounters --shards 8 --jobs "${SLURM_CPUS_PER_TASK:-1}" --resume \
    --out "results/shard-{shard}"
