#!/usr/bin/env bash
# The default test suite built with AddressSanitizer and UndefinedBehaviorSanitizer in its own
# folder (build-asan); a sanitizer report fails the test it happens in. Arguments go to ctest.
# Warnings are not errors here: GCC 12 warns falsely (maybe-uninitialized in std::regex) under
# the sanitizers; the normal build checks warnings.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=build-asan
if [ ! -f "$BUILD/build.ninja" ]; then
  cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRAINCAL_SANITIZE=ON -DGRAINCAL_WERROR=OFF
fi
cmake --build "$BUILD" -j "$(nproc)" --target graincal_tests calib
# LIGGGHTS and mpirun are not instrumented; only graincal's own code is checked.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The long tests are not built here (their executable stands in as *_NOT_BUILT).
exec ctest --test-dir "$BUILD" -LE long -E _NOT_BUILT --output-on-failure "$@"
