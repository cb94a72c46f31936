#!/usr/bin/env bash
# The Slurm example on a real Slurm (e.g. the one-node cluster of local-slurm.sh, docs/files-and-
# faults.md): a 4-task array and its merge equal the one-machine study byte for byte. Skipped
# (exit 77) where no Slurm answers.
set -euo pipefail
mpc_sim=$1 scenario=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
bash -n "$root/scripts/monte-carlo-slurm.sh"
if ! command -v sbatch >/dev/null || ! timeout 10 sinfo -h >/dev/null 2>&1; then
  echo "no Slurm here (sbatch/sinfo): skipped"
  exit 77
fi
work=$(mktemp -d "$PWD/slurm-test-XXXXXX")  # visible to the node: under the build folder
trap 'rm -rf "$work"' EXIT
args=(--duration 3 --seed 5)
submitted=$(MPC_SIM=$mpc_sim OUTDIR=$work/mc TIME=00:10:00 "$root/scripts/monte-carlo-slurm.sh" \
  "$scenario" 9 4 "$work/slurm.csv" "${args[@]}")
echo "$submitted"
merge=$(sed -n 's/.*merge \([0-9]*\):.*/\1/p' <<<"$submitted")
array=$(sed -n 's/^array \([0-9]*\),.*/\1/p' <<<"$submitted")
# Until both jobs left the queue (a failed task leaves the merge pending for ever: cancelled).
for _ in $(seq 1 600); do
  [ -z "$(squeue -h -j "$array,$merge" 2>/dev/null)" ] && break
  if [ -n "$(squeue -h -j "$merge" -o %r 2>/dev/null | grep -i DependencyNeverSatisfied)" ]; then
    scancel "$merge"
    cat "$work"/mc/task-*.log >&2
    echo "a task failed" >&2
    exit 1
  fi
  sleep 1
done
[ -f "$work/slurm.csv" ] || { cat "$work"/mc/*.log >&2; echo "no merged file" >&2; exit 1; }
"$mpc_sim" "$scenario" --monte-carlo 9 --quiet --out "$work/single.csv" "${args[@]}"
cmp "$work/slurm.csv" "$work/single.csv"
[ "$(wc -l < "$work/slurm.csv")" -eq 10 ]
echo "Slurm array + merge = single-machine study"
