#!/usr/bin/env bash
# Builds everything (warnings are errors) and runs every test: core tests and GUI tests (xvfb).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset ci
cmake --build --preset ci --parallel "$(nproc)"
ctest --preset ci --parallel "$(nproc)" --timeout 300
