#!/usr/bin/env bash
# Installs what is needed, builds the release preset and runs the daemon on the built-in simulated
# default (apps/configs/sim-default.yaml): the 100 m field survey, navigated, mapped and exported.
# Outputs land in out/sim-default/ (export/ortho.tif, export/tiles/, export/ortho.mbtiles, map/,
# flight.mcap, health.jsonl, summary.json).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target stratad strata
./build/release/apps/stratad --config apps/configs/sim-default.yaml
echo "outputs: $(pwd)/out/sim-default/ (the orthomosaic: out/sim-default/export/ortho.tif)"
