#!/usr/bin/env bash
# Sanitizer run: the whole test suite built with AddressSanitizer + UndefinedBehaviorSanitizer
# (-DAVIS_SANITIZE=ON, gcc) in ./build-asan, then ctest. Any report aborts the test that triggered
# it (halt_on_error, -fno-sanitize-recover=undefined) and fails the run.
# Kept light so that CI (.ci/run) can afford it: -O1 with line tables only (-g1: file:line in the
# reports, a fraction of the compile time of -g), and only the targets ctest runs (the test
# executables and the avis binary the CLI tests call), never a subset of the tests. Each source is
# compiled alone here (-DAVIS_UNITY=OFF), so CI also checks that every source includes what it uses.
# UBSan's vptr check is on, with one suppression for CGAL's Arrangement_2 (scripts/ubsan.supp says
# why): run the tests of build-asan by hand with the UBSAN_OPTIONS below.
#   BUILD_DIR=dir   build somewhere else (default build-asan)
#   TESTS=regex     run only the ctest tests matching regex (default: all)
#   TARGETS="a b"   build these targets instead (default: avis_test_suite, i.e. avis and every test)
#   JOBS=n          parallel build and test jobs (default: nproc)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${BUILD_DIR:-build-asan}"
jobs="${JOBS:-$(nproc)}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
      -DAVIS_SANITIZE=ON -DAVIS_UNITY=OFF >/dev/null
# shellcheck disable=SC2086  # TARGETS is a list
cmake --build "$build" -j"$jobs" --target ${TARGETS:-avis_test_suite}
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=0:strict_string_checks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$PWD/scripts/ubsan.supp"
ctest --test-dir "$build" --output-on-failure -j"$jobs" ${TESTS:+-R "$TESTS"}
