#!/usr/bin/env bash
# Builds the planner and opens it on the paper's scenario (or on the scenario given).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset default
cmake --build --preset default --parallel "$(nproc)" --target mpc-planner mpc-sim
exec build/app/mpc-planner "${1:-resources/scenarios/paper-constraints.json}"
