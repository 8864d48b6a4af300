#!/bin/bash
# Issue 5 item 8: first-warning distances of thin bolts with the fixed N-frame window and with
# approach-long evidence (densify.approach_evidence), same scenario, same seeds, closed loop, in
# process (tg-risk-study). Prints the distribution per bolt width and the false detections.
#   tests/bench/risk/evidence_study.sh BUILD_DIR [SEEDS...]      (default seeds: 0 1; ~3 min each pair)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
build="${1:?usage: evidence_study.sh BUILD_DIR [SEEDS...]}"
shift
if [[ $# -eq 0 ]]; then seeds=(0 1); else seeds=("$@"); fi
out="$(mktemp -d /tmp/tg-evidence-study.XXXXXX)"
# The demo's host configuration with the fixed window only, and with approach-long evidence (the
# demo's own setting: densify.approach_evidence).
demo="$root/deploy/config/demo/host.yaml"
grep -Eq '^  approach_evidence: (true|false)$' "$demo" ||
  { echo "evidence_study: $demo: expected a line '  approach_evidence: true|false' in its densify section" >&2; exit 2; }
sed -E 's/^  approach_evidence: (true|false)$/  approach_evidence: false/' "$demo" > "$out/window.yaml"
sed -E 's/^  approach_evidence: (true|false)$/  approach_evidence: true/' "$demo" > "$out/evidence.yaml"
for seed in "${seeds[@]}"; do
  for mode in window evidence; do
    "$build/bin/tg-risk-study" --scenario "$here/thin_bolts_study.yaml" --host "$out/$mode.yaml" --seed "$seed" \
      --json "$out/$mode-$seed.json" --quiet > "$out/$mode-$seed.txt" 2>&1 &
  done
  wait
done
python3 - "$out" "${seeds[@]}" <<'PY'
import json, statistics, sys
out, seeds = sys.argv[1], sys.argv[2:]
print(f"thin bolts 100 mm proud at 5 km/h, seeds {' '.join(seeds)} (files in {out})")
print(f"{'mode':9} {'width':>6} {'passes':>6} {'warned >= 3 m':>13} {'first warning: median':>22} {'p10':>6} {'min':>6}   false detections /km  false alarms /km")
for mode in ("window", "evidence"):
    runs = [json.load(open(f"{out}/{mode}-{s}.json")) for s in seeds]
    fd = statistics.mean(r["false_detections_per_km"] for r in runs)
    fa = statistics.mean(r["false_alarms_per_km"] for r in runs)
    for w in (5, 10, 20):
        obs = [o for r in runs for o in r["obstacles"] if abs(o["width_m"] * 1e3 - w) < 0.5]
        warn = sorted(o["first_warning_m"] for o in obs if o["warned"])
        # A pass never warned counts as warned at 0 m for the distribution.
        dist = sorted(warn + [0.0] * (len(obs) - len(warn)))
        p10 = dist[max(0, int(0.1 * len(dist)) - 1)] if dist else float("nan")
        print(f"{mode:9} {w:4d} mm {len(obs):6d} {len(warn):6d} ({100.0 * len(warn) / max(1, len(obs)):3.0f} %) "
              f"{statistics.median(dist) if dist else float('nan'):17.1f} m {p10:5.1f} m {dist[0] if dist else float('nan'):5.1f} m"
              f"   {fd:10.1f} {fa:16.2f}")
PY
