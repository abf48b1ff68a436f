#!/usr/bin/env bash
# Build dist/ExoPlant.fmu and dist/ExoController.fmu (pythonfmu) from the repo's sources and
# print their paths.
set -euo pipefail
cd "$(dirname "$0")"
python3 -m plant_fmu.build --dest dist "$@"
exec python3 -m controller_fmu.build --dest dist "$@"
