#!/usr/bin/env bash
# A sweep as a Slurm job array: one array task per shard, each on its own node (or core set),
# each writing its own folder; a dependent job merges them.
#
#   mkdir -p logs                                                # Slurm does not create it
#   sbatch --array=1-8 docs/sweep/slurm_array.sh                 # the shards
#   sbatch --dependency=afterok:<array job id> --wrap \
#     'chassis-sim merge out/paper-sweep/shard-* --out out/paper-sweep/merged'
#
# The sweep file, the output folder and the binary can be given in the environment at
# submission (sbatch passes it on to the tasks); by default the paper's sweep, out/paper-sweep
# and the chassis-sim on the PATH, relative paths from the submission folder:
#
#   SWEEP=scenarios/sweeps/smoke_short_turns.sweep.toml OUT=out/smoke \
#   CHASSIS_SIM=$PWD/target/release/chassis-sim sbatch --array=1-3 docs/sweep/slurm_array.sh
#
# slurm_local.sh in this folder runs a small sweep this way on a one-node Slurm of its own.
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

SWEEP=${SWEEP:-scenarios/sweeps/paper_speed_articulation.sweep.toml}
OUT=${OUT:-out/paper-sweep}
CHASSIS_SIM=${CHASSIS_SIM:-chassis-sim}
SHARDS=${SLURM_ARRAY_TASK_COUNT:?run as an array job: sbatch --array=1-N}
K=${SLURM_ARRAY_TASK_ID:?}          # 1-based, as --array=1-N gives it

# Not a terminal: progress comes as one plain line per finished case, in the job's log.
"$CHASSIS_SIM" sweep "$SWEEP" --out "$OUT/shard-$K" --shard "$K/$SHARDS" --jobs "${SLURM_CPUS_PER_TASK:-1}"
