#!/usr/bin/env bash
# The test command of the README (and of CI): installs what is missing, then
#   1. builds the Release preset and runs the whole test suite;
#   2. builds the ASan+UBSan preset and runs the whole suite under the sanitizers;
#   3. builds the libFuzzer target for the Cassandra reader and fuzzes it for 60 s.
# `scripts/test.sh release` (or `asan`, or `fuzz`) runs one of the three only.
set -euo pipefail
cd "$(dirname "$0")/.."
what="${1:-all}"
case "$what" in all | release | asan | fuzz) ;; *)
  echo "usage: scripts/test.sh [all|release|asan|fuzz]" >&2
  exit 2
  ;;
esac
scripts/install-deps.sh
if [[ "$what" == all || "$what" == release ]]; then
  scripts/build.sh release
  ctest --preset release
fi
if [[ "$what" == all || "$what" == asan ]]; then
  scripts/build.sh asan
  # Leak checking is on; halt_on_error makes the first report fail its test.
  ASAN_OPTIONS="detect_leaks=1:halt_on_error=1" UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1" \
    ctest --preset asan
fi
if [[ "$what" == all || "$what" == fuzz ]]; then
  scripts/fuzz.sh "${MDPLAB_FUZZ_SECONDS:-60}"
fi
