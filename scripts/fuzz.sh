#!/usr/bin/env bash
# Fuzzing: builds the libFuzzer targets with clang (-DAVIS_FUZZ=ON: libFuzzer + ASan + UBSan) in
# ./build-fuzz and runs each for SECONDS seconds (default 60) from the seed corpus fuzz/corpus/<t>.
# New inputs go to build-fuzz/corpus/<t> (the seeds stay untouched); a crash stops the run with
# its input saved as build-fuzz/crash-<t>-*. Exit non-zero on the first crash.
#   bash scripts/fuzz.sh [SECONDS] [TARGET...]     targets: off obj ply stl scene render
#   BUILD_DIR=dir  JOBS=n (parallel fuzzing jobs per target, default 1)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(off obj ply stl scene render)
build="${BUILD_DIR:-build-fuzz}"
if ! command -v clang++ >/dev/null || ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  echo "fuzz: installing clang and libclang-rt-14-dev"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq && $SUDO apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev
fi
# -O1 -gline-tables-only, as OSS-Fuzz builds: fast enough to fuzz, file:line in the reports, and a
# fraction of the compile time of -O2 -g (this build is part of CI's time).
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DAVIS_FUZZ=ON \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DAVIS_TESTS=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target "${targets[@]/#/fuzz_}"
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$PWD/scripts/ubsan.supp"
status=0
for t in "${targets[@]}"; do
  mkdir -p "$build/corpus/$t"
  echo "fuzz: $t for ${seconds}s"
  rc=0
  "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -seed=1 -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$build/crash-$t-" ${JOBS:+-jobs=$JOBS -workers=$JOBS} \
      "$build/corpus/$t" "fuzz/corpus/$t" >"$build/fuzz-$t.log" 2>&1 || rc=$?
  grep -E "stat::number_of_executed_units|Done [0-9]+ runs|ERROR|SUMMARY|Test unit written" "$build/fuzz-$t.log" || true
  if [ $rc -ne 0 ]; then echo "fuzz: $t: exit $rc, see $build/fuzz-$t.log"; status=1; fi
done
[ $status -eq 0 ] && echo "fuzz: no crash"
exit $status
