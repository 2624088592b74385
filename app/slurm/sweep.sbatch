#!/bin/bash
# One shard of an `evacsim trials` sweep per task of a Slurm job array; task I
# of N writes OUT/shardI. submit.sh submits it with merge.sbatch after it.
#   sbatch --array=0-15 [--cpus-per-task=C] app/slurm/sweep.sbatch OUT SCENE... [-- TRIALS OPTIONS]
# OUT and the scenes are relative to the submit folder (the job's working
# folder). The script sets --jobs (the task's CPUs), --shard and --out.
# EVACSIM is the binary; by default build/evacsim in the submit folder (not
# beside this script: Slurm runs a copy of it from its spool folder).
#SBATCH --job-name=evacsim-sweep
set -euo pipefail

fail() {
  echo "sweep.sbatch: $*" >&2
  exit 2
}

[[ -n "${SLURM_ARRAY_TASK_ID:-}" && -n "${SLURM_ARRAY_TASK_COUNT:-}" ]] ||
  fail "not a job array task: submit it with sbatch --array=0-15 for 16 shards, or with app/slurm/submit.sh"
task=$SLURM_ARRAY_TASK_ID
count=$SLURM_ARRAY_TASK_COUNT
((task < count)) ||
  fail "task $task of an array of $count: the task ids must be 0..$((count - 1)) (--array=0-$((count - 1)))"

(($# >= 2)) || fail "usage: sbatch --array=0-15 sweep.sbatch OUT SCENE... [-- TRIALS OPTIONS]"
out=$1
shift
scenes=()
while (($#)) && [[ "$1" != -- ]]; do
  scenes+=("$1")
  shift
done
(($#)) && shift  # the --
((${#scenes[@]})) || fail "no scene given (usage: sweep.sbatch OUT SCENE... [-- TRIALS OPTIONS])"

evacsim=${EVACSIM:-${SLURM_SUBMIT_DIR:-.}/build/evacsim}
[[ -x "$evacsim" ]] || fail "no evacsim binary at $evacsim (build it, or set EVACSIM)"

exec "$evacsim" trials "${scenes[@]}" "$@" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "$task/$count" --out "$out/shard$task"
