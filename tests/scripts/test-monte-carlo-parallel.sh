#!/usr/bin/env bash
# The GNU parallel example, run locally: 3 shards of a 7-run study merged equal the one-machine
# file byte for byte (the Slurm example: test-monte-carlo-slurm.sh).
set -euo pipefail
mpc_sim=$1 scenario=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
root=$(dirname "$0")/../..
args=(--duration 3 --seed 5)
MPC_SIM=$mpc_sim JOBS=2 "$root/scripts/monte-carlo-parallel.sh" "$scenario" 7 3 "$work/merged.csv" "${args[@]}"
"$mpc_sim" "$scenario" --monte-carlo 7 --quiet --out "$work/single.csv" "${args[@]}"
cmp "$work/merged.csv" "$work/single.csv"
[ "$(wc -l < "$work/merged.csv")" -eq 8 ]
echo "merged shards = single-machine run"
