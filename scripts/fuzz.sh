#!/usr/bin/env bash
# libFuzzer on the readers of users' files: the Instron CSV and lab-header readers with the
# blank-test fit, the TOML job/scenario/material readers, and the LIGGGHTS output parsers.
# Each runs for SECONDS_EACH seconds (argument 1, default 30) from its seed corpus in
# tests/fuzz/corpus/<target>, under AddressSanitizer and UBSan, built with clang in build-fuzz.
# A crash stops the script with its input in build-fuzz/artifacts/<target>-crash-*: make that
# input a regression test under tests/unit and fix the reader.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-30}
BUILD=build-fuzz
if [ ! -f "$BUILD/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRAINCAL_FUZZ=ON \
    -DGRAINCAL_WERROR=OFF
fi
cmake --build "$BUILD" -j "$(nproc)" --target fuzz_instron fuzz_config fuzz_output_parser
mkdir -p "$BUILD/artifacts"
for target in instron config output_parser; do
  # A working copy of the seed corpus: the fuzzer adds what it finds there, not in the repo.
  work="$BUILD/corpus/$target"
  mkdir -p "$work"
  cp tests/fuzz/corpus/$target/* "$work/"
  echo "fuzz: $target for ${SECONDS_EACH} s"
  "$BUILD/fuzz_$target" -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=4096 \
    -artifact_prefix="$BUILD/artifacts/$target-" -print_final_stats=1 "$work" 2>&1 | tail -n 12
  [ "${PIPESTATUS[0]}" -eq 0 ] || { echo "fuzz: $target found a crash (input in $BUILD/artifacts/)" >&2; exit 1; }
done
echo "fuzz: no crash in ${SECONDS_EACH} s per target"
