#!/bin/bash
# Issue 5: zero false alarms on a clean 1 km tunnel (clean_1km.yaml), in process (tg-risk-study:
# the sim LiDARs, the host pipeline and the arm model, closed loop, heads F1 and R1), scored against
# the truth. Fails on any warning with no obstacle; prints the false detections at notice, which the
# requirement does not count.
#   tests/scenario/clean_1km.sh BUILD_DIR [OUT_DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:?usage: clean_1km.sh BUILD_DIR [OUT_DIR]}"
out="${2:-$(mktemp -d /tmp/tg-clean-1km.XXXXXX)}"
mkdir -p "$out"
"$build/bin/tg-risk-study" --scenario "$here/clean_1km.yaml" --heads F1,R1 --quiet --json "$out/score.json" | tee "$out/score.txt"
python3 - "$out/score.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
print(f"clean_1km: {j['km']:.3f} km, {j['false_alarms']} false alarms, "
      f"{len(j['false_detections'])} false detections at notice ({j['false_detections_per_km']:.2f} per km), "
      f"{len(j['obstacles'])} obstacles scored")
if j["km"] < 0.99:
    sys.exit(f"clean_1km: only {j['km']:.3f} km run, expected 1 km")
if j["obstacles"]:
    sys.exit("clean_1km: the truth lists obstacles in a tunnel meant to be clean")
if j["false_alarms"] != 0:
    for f in j["false_detections"]:
        if f["max_risk"] >= 2:
            print(f"  false alarm at chainage {f['chainage_m']:.1f} m, t {f['t_s']:.1f} s, {f['reports']} reports, risk {f['max_risk']}")
    sys.exit(1)
PY
