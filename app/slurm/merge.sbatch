#!/bin/bash
# Joins the N shard folders of a sweep.sbatch array into OUT's results.csv,
# summary.json and table.md. submit.sh submits it to run after the array.
#   sbatch --dependency=afterok:ARRAY_JOB_ID app/slurm/merge.sbatch OUT N
# It names OUT/shard0 .. OUT/shard(N-1), so shards left from a sweep with more
# shards are not taken. EVACSIM as in sweep.sbatch.
#SBATCH --job-name=evacsim-merge
set -euo pipefail

fail() {
  echo "merge.sbatch: $*" >&2
  exit 2
}

(($# == 2)) || fail "usage: sbatch merge.sbatch OUT N (the sweep's folder and its shard count)"
out=$1
count=$2
[[ "$count" =~ ^[1-9][0-9]*$ ]] || fail "the shard count must be a positive integer (got '$count')"

evacsim=${EVACSIM:-${SLURM_SUBMIT_DIR:-.}/build/evacsim}
[[ -x "$evacsim" ]] || fail "no evacsim binary at $evacsim (build it, or set EVACSIM)"

shards=()
for ((i = 0; i < count; ++i)); do shards+=("$out/shard$i"); done
exec "$evacsim" merge "${shards[@]}" --out "$out"
