#!/usr/bin/env bash
# The bundled sunflower calibration, end to end (set-up included when it has not been done).
# Interrupt it and run it again: finished simulations come from runs/sunflower-example.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
exec ./build/calib fit data/examples/sunflower/job.toml "$@"
