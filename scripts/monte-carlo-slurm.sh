#!/bin/bash
# A Monte Carlo study as a Slurm job array, merged by a job that waits for it:
#   scripts/monte-carlo-slurm.sh SCENARIO.json RUNS TASKS OUT.csv [mpc-sim options...]
# e.g. scripts/monte-carlo-slurm.sh $PWD/mission.json 2000 8 $PWD/runs.csv --seed 7
# Run on the login node, it makes the study's folder (OUTDIR, default mc-<date>-<pid>, for the
# shards and the tasks' logs: Slurm does not create a log's folder) before anything is submitted,
# then submits itself as the array (task K of TASKS flies the K-th of TASKS shards) and the merge
# (afterok: a failed task fails the study; the merge also checks that every run is there exactly
# once, so a lost shard is an error, not a smaller study). It prints both job ids.
# CPUS (default 1) is each task's --cpus-per-task; mpc-sim then flies on the CPUs the allocation
# gives (SLURM_CPUS_PER_TASK), not on every core of the node. MPC_SIM (default build/app/mpc-sim,
# absolute or relative to the submitting folder), TIME (default 01:00:00) and SBATCH_ARGS
# (e.g. "--partition=long") are passed on. Paths must be visible from the compute nodes.
#SBATCH --job-name=mpc-monte-carlo
set -euo pipefail

if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then  # the login node: folder first, then submit
  if [ $# -lt 4 ]; then
    sed -n '2,13p' "$0" >&2
    exit 2
  fi
  scenario=$1 runs=$2 tasks=$3 out=$4
  shift 4
  command -v sbatch >/dev/null || { echo "sbatch is missing: not on a Slurm login node" >&2; exit 2; }
  mpc_sim=$(realpath "${MPC_SIM:-build/app/mpc-sim}")
  [ -x "$mpc_sim" ] || { echo "no mpc-sim at $mpc_sim (set MPC_SIM)" >&2; exit 2; }
  dir=$(realpath -m "${OUTDIR:-mc-$(date +%Y%m%d-%H%M%S)-$$}")
  mkdir -p "$dir"
  scenario=$(realpath "$scenario")
  out=$(realpath -m "$out")
  printf '%q ' "$@" > "$dir/mpc-sim-args"  # the extra options, quoted, for every task
  # shellcheck disable=SC2086  # SBATCH_ARGS is a list of options
  array=$(sbatch --parsable --array="1-$tasks" --cpus-per-task="${CPUS:-1}" --time="${TIME:-01:00:00}" \
            --output="$dir/task-%a.log" ${SBATCH_ARGS:-} \
            --export=ALL,MC_SCENARIO="$scenario",MC_RUNS="$runs",MC_DIR="$dir",MPC_SIM="$mpc_sim" "$0")
  shards=()
  for k in $(seq 1 "$tasks"); do shards+=("$dir/shard-$k.csv"); done
  # shellcheck disable=SC2086
  merge=$(sbatch --parsable --dependency="afterok:$array" --time="${TIME:-01:00:00}" --output="$dir/merge.log" \
            --job-name=mpc-monte-carlo-merge ${SBATCH_ARGS:-} \
            --wrap "$(printf '%q ' "$mpc_sim" --merge "${shards[@]}" --out "$out")")
  echo "array $array, merge $merge: shards and logs in $dir, the study in $out"
  exit 0
fi

# A task of the array.
eval "args=($(cat "$MC_DIR/mpc-sim-args"))"
"$MPC_SIM" "$MC_SCENARIO" --monte-carlo "$MC_RUNS" --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
  --quiet --out "$MC_DIR/shard-${SLURM_ARRAY_TASK_ID}.csv" "${args[@]}"
