#!/usr/bin/env bash
# One experiment split over a Slurm job array: each array task runs one deterministic shard
# (docs/experiments.md), then a final step imports every shard into the lab database.
#   sbatch --array=0-15 docker/slurm-array.sh spec.json results/
#   mpbench import results/shard-*.jsonl --db /lab/mpbench.db     # after the array finishes
#SBATCH --job-name=mpbench
#SBATCH --cpus-per-task=2
#SBATCH --time=02:00:00
set -euo pipefail
spec=${1:?usage: slurm-array.sh SPEC.json OUT_DIR}
out=${2:?usage: slurm-array.sh SPEC.json OUT_DIR}
mkdir -p "$out"
k=$((SLURM_ARRAY_TASK_ID + 1))
n=${SLURM_ARRAY_TASK_COUNT:?run under sbatch --array}
exec "${MPBENCH:-mpbench}" run "$spec" --shard "$k/$n" --threads "${SLURM_CPUS_PER_TASK:-2}" \
  --quiet --out "$out/shard-$SLURM_ARRAY_TASK_ID.jsonl"
