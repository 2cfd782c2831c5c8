#!/usr/bin/env bash
# A sweep as a Slurm job array: one array task per shard, each on its own node (or core set),
# each writing its own folder; a dependent job merges them.
#
#   sbatch --array=1-8 docs/sweep/slurm_array.sh                 # the shards
#   sbatch --dependency=afterok:<array job id> --wrap \
#     'chassis-sim merge out/paper-sweep/shard-* --out out/paper-sweep/merged'
#
# Each task runs cases id ≡ K-1 (mod N), so the shards take equal shares of the fast and slow
# corners of the grid. A task killed at its time limit is resumed by submitting the same array
# again: finished cases are skipped (`--max-cases` keeps a task inside a known time instead).
#
#SBATCH --job-name=chassis-sweep
#SBATCH --cpus-per-task=2          # one physics world per thread (--jobs below)
#SBATCH --mem-per-cpu=500M         # a world and its run folder take well under 100 MB
#SBATCH --time=01:00:00
#SBATCH --output=logs/sweep-%A_%a.out
set -euo pipefail

SWEEP=scenarios/sweeps/paper_speed_articulation.sweep.toml
OUT=out/paper-sweep
SHARDS=${SLURM_ARRAY_TASK_COUNT:?run as an array job: sbatch --array=1-N}
K=${SLURM_ARRAY_TASK_ID:?}          # 1-based, as --array=1-N gives it

# Not a terminal: progress comes as one plain line per finished case, in the job's log.
chassis-sim sweep "$SWEEP" --out "$OUT/shard-$K" --shard "$K/$SHARDS" --jobs "${SLURM_CPUS_PER_TASK:-1}"
