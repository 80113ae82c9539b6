#!/usr/bin/env bash
# Builds the unit and DDS tests with sanitizers and runs them (CI runs it after the main tests):
#   tools/sanitize.sh [thread | address,undefined]      (default: thread)
# The build goes to build-sanitize-KIND/. ThreadSanitizer reads tests/sanitizers/tsan.supp, which
# names only the uninstrumented Debian libraries (Fast DDS, Fast CDR, spdlog); a report in
# shipland's own code fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-thread}
dir=build-sanitize-${kind//,/-}
cmake -S . -B "$dir" -DSHIPLAND_SANITIZE="$kind" -DSHIPLAND_BUILD_BENCHMARKS=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$dir.configure.log" 2>&1 || { cat "$dir.configure.log"; exit 1; }
echo "sanitize ($kind): building the unit and DDS tests in $dir"
cmake --build "$dir" -j "$(nproc)" --target shipland_unit_tests shipland_no_alloc_tests \
  shipland_dds_tests shipland_runtime_tests shipland_component_exit_tests shipland_validation_tests \
  fuzz_regress_scenario fuzz_regress_deployment fuzz_regress_motion_csv fuzz_regress_motion_mcap \
  fuzz_regress_recording fuzz_regress_samples fuzz_regress_role_state
export TSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/tsan.supp second_deadlock_stack=1"
export ASAN_OPTIONS="detect_leaks=0"  # Fast DDS keeps its singletons to the end of the process
export UBSAN_OPTIONS="print_stacktrace=1 halt_on_error=1"
export SKIP_DEFAULT_XML_FILE=1
# Left out here, and run in the release suite: the lockstep early-exit test. Under TSan, Fast DDS
# 2.9 was seen to call a reader's listener after delete_datareader had returned, while a writer in
# the same process floods it ("pure virtual method called", 2 of about 6 CI runs), although the
# reader detaches, deletes and waits for callbacks already inside it. A fix needs Fast DDS to wait
# for its own callbacks; until then this run would fail on the library, not on shipland.
# The allocation tests report themselves skipped here, saying why: they count allocations by
# replacing malloc, which a sanitizer's runtime owns (the release suite runs them).
ctest --test-dir "$dir" -L 'unit|dds' -E 'EarlyExit.*lockstep' -j 2 --output-on-failure
