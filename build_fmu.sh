#!/usr/bin/env bash
# Build dist/ExoPlant.fmu and dist/ExoController.fmu (FMI 2.0, pythonfmu) and
# dist/ExoPlant3.fmu and dist/ExoController3.fmu (FMI 3.0, pythonfmu3) from the repo's
# sources and print their paths.
set -euo pipefail
cd "$(dirname "$0")"
python3 -m plant_fmu.build --dest dist "$@"
python3 -m controller_fmu.build --dest dist "$@"
python3 -m plant_fmu.build3 --dest dist "$@"
exec python3 -m controller_fmu.build3 --dest dist "$@"
