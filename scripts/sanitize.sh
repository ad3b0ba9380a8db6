#!/usr/bin/env bash
# The default test suite built with AddressSanitizer and UndefinedBehaviorSanitizer in its own
# folder (build-asan); a sanitizer report fails the test it happens in. Arguments go to ctest.
#   --ci   the lean step .ci/run takes: only the tests that start no LIGGGHTS, mpirun or Slurm
#          job (those programs are not instrumented, and their tests are the slow half of the
#          suite). The list was found by running the suite with a `liggghts` and an `mpirun`
#          that fail at once: docs/decisions/0009-faults-and-sanitizers.md.
# Warnings are not errors here: GCC 12 warns falsely (maybe-uninitialized in std::regex) under
# the sanitizers; the normal build checks warnings.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=build-asan
EXCLUDE=_NOT_BUILT  # the long tests are not built here (their executable stands in as *_NOT_BUILT)
if [ "${1:-}" = "--ci" ]; then
  shift
  EXCLUDE="$EXCLUDE|^(Slurm|Faults|EngineColumns|FastApproach|LiggghtsOedometer|LiggghtsClumps|LiggghtsChamber|LiggghtsVtk|MaterialCardLiggghts|RecoveryLiggghts)\.|LiggghtsImpactGolden|^CohesionEffect\.PlantingItMovesItsSignatureFeatures|^JobInit\.TheWrittenJobRunsCalibFitUnchanged|^SensitivityNative\.(ReferenceFillIsIndependentOfShearModulus|MorrisOutputsSplitPackingFromCompression)"
fi
if [ ! -f "$BUILD/build.ninja" ]; then
  cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRAINCAL_SANITIZE=ON -DGRAINCAL_WERROR=OFF
fi
cmake --build "$BUILD" -j "$(nproc)" --target graincal_tests calib
# LIGGGHTS and mpirun are not instrumented; only graincal's own code is checked.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
exec ctest --test-dir "$BUILD" -LE long -E "$EXCLUDE" --output-on-failure "$@"
