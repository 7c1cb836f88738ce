#!/bin/bash
# Joins the parts of sweep.sbatch into map.csv (and map.svg): byte for byte
# the file one uninterrupted run writes. Refuses an incomplete set (it names
# the missing chunks) or parts of a different run (another config, grid,
# model or version). For the picture it refines the reversal frequencies
# (a few time-domain runs for every ratio with a sign change), resumably in
# map.csv.parts/reversals: resubmitted after a time limit, it skips the rows done.
# As in sweep.sbatch, --cpus-per-task must fit the partition's nodes (pending
# with reason PartitionConfig otherwise; `sinfo -o '%P %c'` shows them).
#SBATCH --job-name=twotail-merge
#SBATCH --cpus-per-task=4
#SBATCH --time=00:30:00
#SBATCH --output=twotail-merge-%j.out
set -euo pipefail

TWOTAIL=${TWOTAIL:-./target/release/twotail}
"$TWOTAIL" merge --parts map.csv.parts --out map.csv
