#!/usr/bin/env bash
# Builds the fuzz targets with clang (libFuzzer, AddressSanitizer, UBSan) into build-fuzz/ and
# runs each for SECONDS (default 60), two at a time (CI runs it after the main tests):
#   tools/fuzz.sh [SECONDS]
# A finding fails the run and names the input; once fixed, keep it in tests/fuzz/regressions/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
for p in clang; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || {
    [ "$(id -u)" -eq 0 ] || { echo "fuzz: clang is missing and installing it needs root" >&2; exit 1; }
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends clang
  }
done
dir=build-fuzz
CC=clang CXX=clang++ cmake -S . -B "$dir" -DSHIPLAND_FUZZ=ON -DSHIPLAND_FUZZ_SECONDS="$seconds" \
  -DSHIPLAND_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$dir.configure.log" 2>&1 ||
  { cat "$dir.configure.log"; exit 1; }
targets=(fuzz_scenario fuzz_deployment fuzz_motion_csv fuzz_motion_mcap fuzz_recording fuzz_samples
  fuzz_role_state)
echo "fuzz: building ${targets[*]} in $dir"
cmake --build "$dir" -j "$(nproc)" --target "${targets[@]}"
echo "fuzz: each target for $seconds s"
ctest --test-dir "$dir" -L '^fuzz$' -j 2 --output-on-failure
