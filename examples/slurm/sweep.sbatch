#!/bin/bash
# A time-domain map of the mean velocity over ratio x frequency (the paper's
# Figure 2a with the geometrically nonlinear model), spread over a SLURM job
# array. Each task computes every N-th chunk of the map (N = the array size)
# into one shared parts folder; merge.sbatch joins them when all are done.
#
#   sbatch examples/slurm/sweep.sbatch            # prints the array job id
#   sbatch --dependency=afterok:<id> examples/slurm/merge.sbatch
#
# A task that is killed (time limit, node loss) loses at most the chunks it
# had in flight: resubmit the same array (or just the failed indices, e.g.
# --array=3,7) and it skips the chunks already in the parts folder.
#SBATCH --job-name=twotail-sweep
#SBATCH --array=0-15
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=twotail-sweep-%A_%a.out
set -euo pipefail

TWOTAIL=${TWOTAIL:-./target/release/twotail}
# The same command in every task; only the shard differs (from SLURM_ARRAY_TASK_ID).
"$TWOTAIL" sweep --model nonlinear --ratio 1:2:41 --freq 1:20:96 \
    --out map.csv --parts map.csv.parts --shard slurm \
    --threads "${SLURM_CPUS_PER_TASK:-1}"
