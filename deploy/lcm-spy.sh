#!/usr/bin/env bash
# Starts lcm-spy with tunnelguard's types, so that every TG_* channel is decoded.
# Debian's /usr/bin/lcm-spy passes -Xincgc, which Java 17 refuses; this runs the same class directly.
#   deploy/lcm-spy.sh [--lcm-url=URL | -l URL]
# The types jar is looked up in $TG_TYPES_JAR, then the build trees, then the installed location.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
jar=${TG_TYPES_JAR:-}
if [[ -z "$jar" ]]; then
  for candidate in "$here"/../build/*/share/tg_types.jar /usr/local/share/tunnelguard/tg_types.jar; do
    if [[ -f "$candidate" ]]; then jar=$candidate; break; fi
  done
fi
if [[ -z "$jar" || ! -f "$jar" ]]; then
  echo "lcm-spy.sh: no tg_types.jar found (build the project, or set TG_TYPES_JAR)" >&2
  exit 2
fi
for dep in /usr/share/java/lcm.jar /usr/share/java/jchart2d.jar; do
  [[ -f "$dep" ]] || { echo "lcm-spy.sh: $dep missing (apt-get install liblcm-java libjchart2d-java)" >&2; exit 2; }
done
args=("$@")
# Without --lcm-url, use the project's URL (large receive buffer: LiDAR chunks come in bursts).
if [[ " $* " != *" --lcm-url"* && " $* " != *" -l "* ]]; then
  args=("--lcm-url=${TG_LCM_URL:-udpm://239.255.76.67:7667?ttl=0&recv_buf_size=16777216}" "${args[@]}")
fi
exec java -cp "/usr/share/java/lcm.jar:/usr/share/java/jchart2d.jar:$jar" lcm.spy.Spy "${args[@]}"
