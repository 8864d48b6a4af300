#!/usr/bin/env bash
# The test command: installs what is needed, configures, builds and runs every test (unit,
# integration over real LCM and Modbus in network namespaces, scenario, bounded fuzz runs).
#
#   deploy/run-tests.sh [--no-install] [--preset dev|asan] [ctest arguments...]
#
# Tests that cannot run on this machine (no CAN in the kernel, no video device, no real data beside
# the repository) report themselves as skipped with the reason. Exit code: ctest's (0 = all passed).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
install=1
preset=dev
while (($#)); do
  case "$1" in
    --no-install) install=0; shift ;;
    --preset) preset=$2; shift 2 ;;
    *) break ;;
  esac
done
if ((install)); then "$repo/deploy/install-deps.sh"; fi
cd "$repo"
cmake --preset "$preset"
cmake --build --preset "$preset"
exec ctest --preset "$preset" "$@"
