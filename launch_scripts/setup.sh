#!/usr/bin/env bash
# Installs the Debian 12 packages STAP needs (only those missing) and builds the workspace with colcon.
#
#   launch_scripts/setup.sh [--no-build] [colcon build arguments...]
#
# Examples: launch_scripts/setup.sh
#           launch_scripts/setup.sh --cmake-args -DCMAKE_BUILD_TYPE=Debug     (a debug build)
#           launch_scripts/setup.sh --cmake-args -DSTAP_NATIVE=OFF            (portable binaries)
# Installing needs root (or sudo). Idempotent: a second run installs nothing and rebuilds incrementally.
set -euo pipefail
. "$(dirname "$0")/common.sh"

PACKAGES=(
  # toolchain and build tools (ccache and lld: stap_cmake compiles through ccache and links with lld when present)
  g++ cmake make pkgconf python3 git ccache lld
  colcon python3-colcon-cmake python3-colcon-test-result python3-colcon-metadata python3-colcon-defaults
  python3-colcon-package-selection python3-colcon-parallel-executor python3-colcon-output
  python3-colcon-library-path python3-colcon-recursive-crawl python3-colcon-bash python3-colcon-package-information
  # DDS: Fast DDS 2.9, its IDL compiler (Java) and tools
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # Cyclone DDS (C library and idlc): the tests' client of another vendor; openssl: the DDS Security keystore;
  # tcpdump: the test that secured payloads are not on the wire in plain text
  cyclonedds-dev cyclonedds-tools openssl tcpdump
  # libraries
  libeigen3-dev libyaml-cpp-dev libode-dev libopencv-dev libapriltag-dev nlohmann-json3-dev libcli11-dev
  libompl-dev libboost-filesystem-dev libboost-system-dev libboost-serialization-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  # network namespaces for the CI test phase (ip, unshare)
  iproute2 util-linux
  # scale-out engines: SLURM (a single-node cluster in the tests) with munge, GNU parallel
  slurm-wlm munge parallel
)

build=1
if [ "${1:-}" = "--no-build" ]; then build=0; shift; fi

missing=()
for package in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if [ "${#missing[@]}" -gt 0 ]; then
  log "installing ${#missing[@]} Debian packages: ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || die "installing packages needs root or sudo"
    SUDO="sudo"
  fi
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  log "all ${#PACKAGES[@]} Debian packages are installed"
fi

if [ "$build" -eq 1 ]; then
  cd "$STAP_ROOT"
  log "building with colcon (Release by default, see colcon.meta)"
  colcon build --event-handlers console_cohesion- summary+ "$@"
  log "build done; run 'source install/setup.bash' to use the tools by hand"
fi
