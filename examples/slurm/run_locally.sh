#!/bin/bash
# Runs the job array of sweep.sbatch on this machine, one task after the
# other, with the variables SLURM sets, then merges and checks the result
# against one unsharded run (a steady map, so that it takes seconds).
set -euo pipefail
TWOTAIL=${TWOTAIL:-./target/release/twotail}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
grid=(--ratio 1:2:101 --freq 1:20:400 --chunk-size 4096)
for id in 0 1 2 3; do
    SLURM_ARRAY_TASK_ID=$id SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_COUNT=4 \
        "$TWOTAIL" sweep "${grid[@]}" --out "$work/map.csv" --parts "$work/map.csv.parts" --shard slurm
done
"$TWOTAIL" merge --parts "$work/map.csv.parts" --out "$work/map.csv"
"$TWOTAIL" sweep "${grid[@]}" --out "$work/one.csv"
cmp "$work/map.csv" "$work/one.csv" && echo "merged shards = one run, byte for byte"
