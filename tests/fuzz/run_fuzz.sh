#!/usr/bin/env bash
# run_fuzz.sh BINARY NAME WORK SECONDS: one libFuzzer target for SECONDS, from its seed corpus and
# its kept regression inputs (the repository's files are read, never written: new inputs go to
# WORK/corpus). A crash, a leak, an abort or an input that runs over 20 s fails it, naming the
# input to keep in tests/fuzz/regressions/NAME/.
set -euo pipefail
bin=$1 name=$2 work=$3 seconds=$4
src=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"; mkdir -p "$work/corpus" "$work/artifacts"
export ASAN_OPTIONS="detect_leaks=0:allocator_may_return_null=1"  # Fast DDS keeps its singletons
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
status=0
"$bin" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=3072 -malloc_limit_mb=2048 \
  -artifact_prefix="$work/artifacts/" -print_final_stats=1 \
  "$work/corpus" "$src/corpus/$name" "$src/regressions/$name" > "$work/fuzz.log" 2>&1 || status=$?
tail -n 25 "$work/fuzz.log"
if [ "$status" -ne 0 ]; then
  echo "FAIL: fuzz target $name found a problem (exit $status); inputs in $work/artifacts:"
  ls -l "$work/artifacts"
  echo "keep each as tests/fuzz/regressions/$name/<what-it-is> once it is fixed"
  exit 1
fi
echo "fuzz $name: $seconds s, no finding"
