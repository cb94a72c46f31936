#!/usr/bin/env bash
# Builds the Google Benchmark suite (preset `bench`: Release, no GUI, no tests) and runs it on the
# paper's scenario: JSON in build-bench/bench-results.json, the tables in bench/LATEST.md (a
# generated file, rewritten by every run; the dated, hand-written results in bench/RESULTS.md are
# never touched: to_markdown.py refuses to overwrite a file it did not generate).
# Takes a few minutes on 2 cores. Extra arguments go to mpc-bench, e.g.
#   scripts/run-bench.sh --benchmark_filter='replay/position'    # one group only
#   scripts/run-bench.sh --mpc_quick                             # smoke test, seconds
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset bench
cmake --build --preset bench --parallel "$(nproc)"

json=build-bench/bench-results.json
commit="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
if [ "$commit" != unknown ] && ! git --no-optional-locks diff --quiet HEAD -- core bench 2>/dev/null; then
  commit="$commit (core/ or bench/ modified)"
fi
echo "running mpc-bench on $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
build-bench/bench/mpc-bench --benchmark_out="$json" --benchmark_out_format=json "$@"
python3 bench/to_markdown.py "$json" bench/LATEST.md --commit "$commit"
echo "wrote $json and bench/LATEST.md"
