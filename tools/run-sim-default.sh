#!/usr/bin/env bash
# Installs what is needed, builds the release preset and runs the daemon on the built-in simulated
# default (apps/configs/sim-default.yaml): 60 simulated seconds on the software HAL. Outputs land in
# out/sim-default/ (health.jsonl, summary.json).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target stratad strata
./build/release/apps/stratad --config apps/configs/sim-default.yaml
echo "outputs: $(pwd)/out/sim-default/"
