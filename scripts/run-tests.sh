#!/usr/bin/env bash
# The default test suite (set-up included when it has not been done). Long LIGGGHTS runs
# carry the ctest label `long` and run with: ctest --test-dir build -L long
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
# One test at a time: several tests share run folders (their cache) and LIGGGHTS runs use both cores.
exec ctest --test-dir build -LE long --output-on-failure "$@"
