#!/bin/bash
# Joins the parts of sweep.sbatch into map.csv (and map.svg): byte for byte
# the file one uninterrupted run writes. Refuses an incomplete set (it names
# the missing chunks) or parts of a different run (another config, grid,
# model or version).
#SBATCH --job-name=twotail-merge
#SBATCH --cpus-per-task=4
#SBATCH --time=00:30:00
#SBATCH --output=twotail-merge-%j.out
set -euo pipefail

TWOTAIL=${TWOTAIL:-./target/release/twotail}
"$TWOTAIL" merge --parts map.parts --out map.csv
