#!/bin/bash
# Submits an `evacsim trials` sweep to Slurm: a job array of N shards
# (sweep.sbatch), then a merge job (merge.sbatch) that runs once every shard
# has succeeded and writes OUT/results.csv, summary.json and table.md.
#   app/slurm/submit.sh [--shards N] [--cpus-per-task C] OUT SCENE... [-- TRIALS OPTIONS]
# N defaults to 16, C (each shard's --jobs) to 1. Run it from the folder that
# OUT and the scenes are relative to. EVACSIM is the binary (default: the
# build/evacsim of this checkout). sbatch's own variables (SBATCH_PARTITION,
# SBATCH_TIMELIMIT, SBATCH_ACCOUNT, ...) apply to both jobs. Logs go to OUT/logs.
# Prints the two job ids ("sweep job array A", "merge job M").
set -euo pipefail

fail() {
  echo "submit.sh: $*" >&2
  exit 2
}
usage="usage: app/slurm/submit.sh [--shards N] [--cpus-per-task C] OUT SCENE... [-- TRIALS OPTIONS]"

shards=16
cpus=1
while (($#)); do
  case "$1" in
    --shards) (($# >= 2)) || fail "--shards needs a value"; shards=$2; shift 2 ;;
    --shards=*) shards=${1#*=}; shift ;;
    --cpus-per-task) (($# >= 2)) || fail "--cpus-per-task needs a value"; cpus=$2; shift 2 ;;
    --cpus-per-task=*) cpus=${1#*=}; shift ;;
    -h | --help) echo "$usage"; exit 0 ;;
    --) fail "no OUT before -- ($usage)" ;;
    -*) fail "unknown option $1 ($usage)" ;;
    *) break ;;
  esac
done
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || fail "--shards must be a positive integer (got '$shards')"
[[ "$cpus" =~ ^[1-9][0-9]*$ ]] || fail "--cpus-per-task must be a positive integer (got '$cpus')"
(($# >= 2)) || fail "$usage"
out=$1
shift
scenes=()
while (($#)) && [[ "$1" != -- ]]; do
  [[ -f "$1" ]] || fail "no scene file $1"
  scenes+=("$1")
  shift
done
((${#scenes[@]})) || fail "no scene given ($usage)"
options=()
if (($#)); then
  shift  # the --
  options=(-- "$@")
fi

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
evacsim=${EVACSIM:-$here/../../build/evacsim}
[[ -x "$evacsim" ]] || fail "no evacsim binary at $evacsim (build it, or set EVACSIM)"
EVACSIM=$(cd "$(dirname "$evacsim")" && pwd)/$(basename "$evacsim")
export EVACSIM  # the jobs get the submitting environment (sbatch --export=ALL)
command -v sbatch >/dev/null || fail "no sbatch on PATH (Slurm's client tools)"

mkdir -p "$out/logs"
array=$(sbatch --parsable --array="0-$((shards - 1))" --cpus-per-task="$cpus" \
  --output="$out/logs/sweep-%A_%a.out" "$here/sweep.sbatch" "$out" "${scenes[@]}" "${options[@]}")
array=${array%%;*}  # "id;cluster" on a federation
merge=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --output="$out/logs/merge-%j.out" "$here/merge.sbatch" "$out" "$shards") || {
  scancel "$array" || true
  fail "the merge job was not submitted, so the sweep job array $array is cancelled"
}
merge=${merge%%;*}
echo "sweep job array $array: $shards shards into $out/shard0..$((shards - 1)) (logs in $out/logs)"
echo "merge job $merge: after the array, into $out/results.csv, summary.json and table.md"
