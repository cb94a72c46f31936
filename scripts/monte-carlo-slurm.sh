#!/bin/bash
# A Monte Carlo study as a Slurm job array: task K of N flies the K-th of N shards.
#   jobid=$(sbatch --parsable --array=1-8 --export=ALL,SCENARIO=$PWD/mission.json,RUNS=2000 \
#           scripts/monte-carlo-slurm.sh)
#   sbatch --dependency=afterok:$jobid --wrap \
#     "build/app/mpc-sim --merge mc-$jobid/shard-*.csv --out runs-$jobid.csv"
# (the merge checks that every run is there exactly once, so a lost task is an error, not a
# smaller study). Extra mpc-sim options go in MPC_SIM_ARGS, e.g. "--seed 7 --sweep ...".
#SBATCH --job-name=mpc-monte-carlo
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=mc-%A/task-%a.log
set -euo pipefail
: "${SCENARIO:?set SCENARIO to the scenario file}" "${RUNS:?set RUNS to the number of realisations}"
mpc_sim=${MPC_SIM:-build/app/mpc-sim}
dir="mc-${SLURM_ARRAY_JOB_ID}"
mkdir -p "$dir"
# shellcheck disable=SC2086  # MPC_SIM_ARGS is a list of options
"$mpc_sim" "$SCENARIO" --monte-carlo "$RUNS" --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
  --quiet --out "$dir/shard-${SLURM_ARRAY_TASK_ID}.csv" ${MPC_SIM_ARGS:-}
