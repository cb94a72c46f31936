#!/usr/bin/env bash
# A Monte Carlo study in shards with GNU parallel, then merged into the file one machine writes.
#   scripts/monte-carlo-parallel.sh SCENARIO.json RUNS SHARDS OUT.csv [mpc-sim options...]
# e.g. scripts/monte-carlo-parallel.sh resources/scenarios/paper-constraints.json 1000 8 runs.csv --seed 1
# Each shard is `mpc-sim SCENARIO --monte-carlo RUNS --shard K/SHARDS --out DIR/shard-K.csv` (it
# uses every core it finds). On one machine JOBS (default 1) shards run at a time; across
# machines give parallel its usual --sshlogin list through PARALLEL="--sshlogin host1,host2"
# (each host needs mpc-sim at the same path, MPC_SIM, and the scenario at the same path).
set -euo pipefail
if [ $# -lt 4 ]; then
  sed -n '2,9p' "$0" >&2
  exit 2
fi
scenario=$1 runs=$2 shards=$3 out=$4
shift 4
mpc_sim=${MPC_SIM:-$(dirname "$0")/../build/app/mpc-sim}
command -v parallel >/dev/null || { echo "GNU parallel is missing (apt-get install parallel)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
seq 1 "$shards" | parallel --halt now,fail=1 -j "${JOBS:-1}" \
  "$mpc_sim" "$scenario" --monte-carlo "$runs" --shard "{}/$shards" --quiet --out "$work/shard-{}.csv" "$@"
shard_files=()
for k in $(seq 1 "$shards"); do shard_files+=("$work/shard-$k.csv"); done
"$mpc_sim" --merge "${shard_files[@]}" --out "$out"
