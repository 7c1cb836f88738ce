#!/bin/bash
# A time-domain map of the mean velocity over ratio x frequency (the paper's
# Figure 2a with the geometrically nonlinear model), spread over a SLURM job
# array. Task K computes every 16th chunk of the map from chunk K on (shard
# K/16) into one shared parts folder; merge.sbatch joins them when all are
# done.
#
#   sbatch examples/slurm/sweep.sbatch            # prints the array job id
#   sbatch --dependency=afterok:<id> examples/slurm/merge.sbatch
#
# A task that is killed (time limit, node loss) loses at most the chunks it
# had in flight: resubmit the same array, or just the failed indices (e.g.
# --array=3,7), and it skips the chunks already in the parts folder. The
# share count is SHARDS, not SLURM_ARRAY_TASK_COUNT (--shard slurm), because
# a resubmission of some indices is an array of its own: --array=3,7 has a
# task count of 2. For another array size set both: SHARDS=8 sbatch --array=0-7 ...
#
# --cpus-per-task must fit the partition's nodes: a task asking for more
# CPUs than a node has stays pending for ever, with reason PartitionConfig
# (squeue). `sinfo -o '%P %c'` lists the CPUs of each partition's nodes;
# override it on the command line, e.g. sbatch --cpus-per-task=2 ...
# The grid is the paper's unless RATIO and FREQ are set (sbatch passes the
# environment on): RATIO=1:2:11 FREQ=1:20:24 sbatch ... for a quick one.
#SBATCH --job-name=twotail-sweep
#SBATCH --array=0-15
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=twotail-sweep-%A_%a.out
set -euo pipefail

TWOTAIL=${TWOTAIL:-./target/release/twotail}
shard=${SLURM_ARRAY_TASK_ID:?sweep.sbatch runs as a job array (sbatch)}/${SHARDS:-16}
# The same command in every task; only the shard differs.
"$TWOTAIL" sweep --model nonlinear --ratio "${RATIO:-1:2:41}" --freq "${FREQ:-1:20:96}" \
    --out map.csv --parts map.csv.parts --shard "$shard" \
    --threads "${SLURM_CPUS_PER_TASK:-1}"
