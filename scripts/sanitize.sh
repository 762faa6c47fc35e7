#!/usr/bin/env bash
# Sanitizer run: the test suite built with AddressSanitizer + UndefinedBehaviorSanitizer
# (-DAVIS_SANITIZE=ON, -O1 -g) in ./build-asan, then ctest. Any report aborts the test that
# triggered it (halt_on_error, -fno-sanitize-recover=undefined).
#   BUILD_DIR=dir   build somewhere else (default build-asan)
#   TESTS=regex     run only the ctest tests matching regex (default: all)
#   TARGETS="a b"   build only these targets (default: all; the CLI tests need avis)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${BUILD_DIR:-build-asan}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
      -DAVIS_SANITIZE=ON >/dev/null
cmake --build "$build" -j"$(nproc)" ${TARGETS:+--target $TARGETS}
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=0:strict_string_checks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" ${TESTS:+-R "$TESTS"}
