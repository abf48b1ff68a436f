#!/usr/bin/env bash
# Build dist/ExoPlant.fmu (pythonfmu) from the repo's sources and print its path.
set -euo pipefail
cd "$(dirname "$0")"
exec python3 -m plant_fmu.build --dest dist "$@"
