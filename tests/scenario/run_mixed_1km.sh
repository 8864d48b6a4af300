#!/usr/bin/env bash
# The mixed 1 km scenario through the real system (about 6.5 minutes of wall time in real time; add
# --time-scale 2 on an otherwise idle machine), in a private network namespace; prints the
# requirement table and leaves its files in DIR.
#   tests/scenario/run_mixed_1km.sh [BUILD_DIR [DIR [tg-run-scenario options]]]
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$repo/build/dev}
out=${2:-$(mktemp -d /tmp/tg-mixed-1km.XXXXXX)}
shift $(( $# < 2 ? $# : 2 ))
exec "$repo/tests/support/in_netns.sh" "$build/tests/bin/tg-run-scenario" \
  --scenario "$repo/tests/scenario/mixed_1km.yaml" --duration-s 370 --out "$out" "$@"
