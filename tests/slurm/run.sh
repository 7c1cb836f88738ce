#!/usr/bin/env bash
# Submits examples/slurm/sweep.sbatch and merge.sbatch to a SLURM cluster as
# a user would, and checks what they make: a 4-task array of a small
# time-domain map (1 CPU a task, so that it fits any node), one task
# cancelled while it runs and resubmitted by its index, the merge submitted
# with --dependency=afterok on the tasks, then the same map in one unsharded
# run compared byte for byte with the merged files. Each task's log must
# speak of its own share (its points and its chunks). CI runs it on the
# single-node cluster of .ci/slurm-up; it takes about a minute on 2 cores.
#
# TWOTAIL is the binary (default target/release/twotail of this clone), TIMEOUT the most
# seconds it may take (default 600). The work folder is made in TMPDIR
# (default /tmp), which on a cluster of several nodes must be shared.
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
TWOTAIL=$(realpath "${TWOTAIL:-$root/target/release/twotail}")
export TWOTAIL
started=$(date +%s)
deadline=$(( started + ${TIMEOUT:-600} ))
# A line of progress, after the seconds since the start.
say() { echo "[$(( $(date +%s) - started )) s] $*"; }

# The map: 17 x 56 = 952 points, 238 chunks of 4, about 240 points a shard
# (enough for the long-run note, which starts above 200).
export RATIO=1:2:17 FREQ=1:20:56 SHARDS=4
points=952 chunks=238 cancel=1

fail() {
  echo "slurm test: FAILED: $*" >&2
  squeue >&2 || true
  for log in "$work"/*.out; do
    [ -e "$log" ] && { echo "--- $log" >&2; cat "$log" >&2; }
  done
  exit 1
}
for tool in sbatch squeue scancel scontrol sinfo; do
  command -v "$tool" >/dev/null || { echo "slurm test: $tool not found (start a cluster with .ci/slurm-up)" >&2; exit 1; }
done
[ -x "$TWOTAIL" ] || { echo "slurm test: no twotail binary at $TWOTAIL" >&2; exit 1; }

work=$(mktemp -d "${TMPDIR:-/tmp}/twotail-slurm.XXXXXX")
jobs=()
cleanup() {
  if [ ${#jobs[@]} -gt 0 ]; then scancel "${jobs[@]}" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
cd "$work"

# The state of a job (or array task, ID_K), as long as slurmctld keeps it.
state() { scontrol show job -o "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -1 | cut -d= -f2; }
# Waits until no job of the list is pending or running.
wait_done() {
  while [ -n "$(squeue -h -j "$(IFS=,; echo "$*")" 2>/dev/null)" ]; do
    [ "$(date +%s)" -lt "$deadline" ] || fail "timed out waiting for jobs $*"
    sleep 1
  done
}

array=$(sbatch --parsable --array=0-$((SHARDS - 1)) --cpus-per-task=1 "$root/examples/slurm/sweep.sbatch")
jobs+=("$array")
say "submitted the array: job $array, tasks 0-$((SHARDS - 1)) of the map $RATIO x $FREQ"

# Cancel task $cancel once it has written a few chunks of its own.
while :; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "timed out waiting for task ${array}_$cancel to run"
  mine=$( (find map.csv.parts -name 'chunk-*.part' 2>/dev/null || true) \
    | sed 's/.*chunk-0*\([0-9]\)/\1/; s/\.part$//' \
    | awk -v k="$cancel" -v n="$SHARDS" '$1 % n == k' | wc -l)
  [ "$mine" -ge 3 ] && break
  sleep 0.2
done
scancel "${array}_$cancel"
while :; do
  s=$(state "${array}_$cancel")
  case $s in
    CANCELLED) break ;;
    PENDING | CONFIGURING | RUNNING | COMPLETING) ;;
    *) fail "task ${array}_$cancel ended $s, not CANCELLED" ;;
  esac
  [ "$(date +%s)" -lt "$deadline" ] || fail "task ${array}_$cancel is still $s after scancel"
  sleep 0.5
done
say "cancelled task ${array}_$cancel after $mine of its chunks"

again=$(sbatch --parsable --array=$cancel --cpus-per-task=1 "$root/examples/slurm/sweep.sbatch")
jobs+=("$again")
say "resubmitted task $cancel: job $again"

after=$again
for k in $(seq 0 $((SHARDS - 1))); do
  [ "$k" = "$cancel" ] || after="$after:${array}_$k"
done
cpus=$(sinfo -h -o '%c' | sort -n | head -1)
merge=$(sbatch --parsable --dependency="afterok:$after" --kill-on-invalid-dep=yes \
  --cpus-per-task="$cpus" "$root/examples/slurm/merge.sbatch")
jobs+=("$merge")
say "submitted the merge: job $merge, after $after"
wait_done "$array" "$again" "$merge"
for job in ${after//:/ } "$merge"; do
  s=$(state "$job")
  [ "$s" = COMPLETED ] || fail "job $job ended $s, not COMPLETED"
done
jobs=()
say "all tasks and the merge completed"

# Each task's log speaks of its own share: the points of its chunks in the
# long-run note, its chunks in the last line.
for k in $(seq 0 $((SHARDS - 1))); do
  log=twotail-sweep-${array}_$k.out
  [ "$k" = "$cancel" ] && log=twotail-sweep-${again}_$k.out
  [ -s "$log" ] || fail "no log $log"
  owned=$(( (chunks - k + SHARDS - 1) / SHARDS ))
  grep -q "^twotail: $((owned * 4)) time-domain points take roughly" "$log" \
    || fail "$log does not give its share's $((owned * 4)) points in the long-run note"
  grep -Eq "^shard $k/$SHARDS: [0-9]+ chunks computed, [0-9]+ already there, $owned of $chunks in map.csv.parts$" "$log" \
    || fail "$log does not end with shard $k/$SHARDS's $owned of $chunks chunks"
  read -r computed there < <(sed -n "s/^shard $k\/$SHARDS: \([0-9]*\) chunks computed, \([0-9]*\) already there.*/\1 \2/p" "$log")
  [ $((computed + there)) = "$owned" ] || fail "$log: $computed computed + $there already there is not $owned"
  if [ "$k" = "$cancel" ] && [ "$there" -lt 3 ]; then
    fail "$log: the resubmitted task found $there of its chunks done, not the 3 or more before the cancel"
  fi
done
say "every task's log gives its own share; the resubmitted task resumed"

mkdir one
left=$((deadline - $(date +%s)))
[ "$left" -gt 0 ] || fail "timed out before the unsharded run"
(cd one && timeout "$left" "$TWOTAIL" sweep --model nonlinear \
  --ratio "$RATIO" --freq "$FREQ" --out map.csv >../one-run.out 2>&1) \
  || fail "the unsharded run failed or timed out"
for file in map.csv map.svg map.csv.provenance.json; do
  [ -s "one/$file" ] || fail "the unsharded run wrote no $file"
  [ -s "$file" ] || fail "the merge wrote no $file"
  cmp "$file" "one/$file" || fail "merged $file differs from the one of one run"
done
say "slurm test: merged map.csv, map.svg, map.csv.provenance.json = one run, byte for byte ($points points)"
