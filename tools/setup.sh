#!/usr/bin/env bash
# Installs every Debian package shipland needs (skipping those already installed) and builds
# the project into build/. Idempotent; run as root on Debian 12 (bookworm).
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake git
  libeigen3-dev libspdlog-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libfastrtps-dev fastddsgen fastdds-tools libtinyxml2-dev
  libsqlite3-dev sqlite3 libzstd-dev liblz4-dev zstd
  prometheus-cpp-dev curl
  python3-matplotlib python3-numpy
  iproute2 procps
  lintian dpkg-dev file help2man
  libssl-dev openssl tshark
  clang-format
)
# Node.js and npm run the MCAP tests' independent readers (tests/mcap): Debian's, unless the
# machine has a Node.js already (its own npm comes with it).
command -v node >/dev/null 2>&1 && command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: these packages are missing and installing them needs root: ${missing[*]}" >&2
    exit 1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#packages[@]} packages present"
fi

# The recorder's QoS asks for a 4 MiB UDP receive buffer, so that it loses nothing when starved
# of CPU for a moment (configs/qos/shipland_qos.xml has the figures); the kernel caps it here.
for limit in rmem_max; do
  current=$(cat "/proc/sys/net/core/$limit" 2>/dev/null || echo 0)
  if [ "$current" -lt 4194304 ]; then
    if [ "$(id -u)" -eq 0 ] && sysctl -qw "net.core.$limit=4194304" 2>/dev/null; then
      echo "setup: net.core.$limit raised from $current to 4194304 bytes (until reboot)"
    else
      echo "setup: net.core.$limit is $current bytes; shipland's QoS asks for 4194304 (sysctl -w net.core.$limit=4194304 as root)" >&2
    fi
  fi
done

build_type=${SHIPLAND_BUILD_TYPE:-Release}
cmake -S . -B build -DCMAKE_BUILD_TYPE="$build_type"
cmake --build build -j "$(nproc)"

# The readers Foxglove itself uses (@mcap/core, the OMG IDL parser and CDR reader, the ROS 2
# message libraries), pinned in tests/mcap/package-lock.json, into build/npm for the tests.
if ! cmp -s tests/mcap/package-lock.json build/npm/package-lock.json 2>/dev/null \
    || [ ! -d build/npm/node_modules/@mcap/core ]; then
  mkdir -p build/npm
  cp tests/mcap/package.json tests/mcap/package-lock.json build/npm/
  (cd build/npm && npm ci --no-audit --no-fund --ignore-scripts --loglevel=error)
  echo "setup: npm packages of tests/mcap installed into build/npm"
fi
