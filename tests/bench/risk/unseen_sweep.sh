#!/bin/bash
# Tunnels nobody has looked at: COUNT worlds drawn from seeds (speed, direction, curve, lining,
# odometry error and the generator's obstacle mix all vary), each run in process through the sim
# LiDARs, the host pipeline and the arm model (tg-risk-study, heads F1 and R1, closed loop), scored
# against the truth. Prints one line per world and fails (exit 1) where a requirement the system
# must meet on any tunnel is broken:
#   - an intrusion of >= 20 mm (any class) not warned 3-20 m ahead;
#   - a raised object or cable that must be detected, not detected;
#   - a false alarm (a warning with no obstacle);
#   - an obstacle passed closer than the safety margin, but for anchor sections: their wires cross
#     every corridor of this arm (tests/scenario/anchor_section.yaml), the train must stop, and what
#     is required of them is the warning, checked above.
# The accuracy rows (position, volume, clearance error) are printed, not judged: issue 5's targets
# are not met yet.
#   tests/bench/risk/unseen_sweep.sh BUILD_DIR [COUNT [FIRST_SEED [LENGTH_M]]]
#     COUNT worlds (default 6) from seeds FIRST_SEED.. (default: from the clock, printed, so that a
#     failure can be rerun), each LENGTH_M long (default: 150-400 m, drawn); files in a temp dir.
#   HOST_CONFIG=FILE: run with this host configuration instead of the demo's (to compare two).
#   ctest runs two short worlds with fixed seeds (tg_unseen_sweep_smoke).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:?usage: unseen_sweep.sh BUILD_DIR [COUNT [FIRST_SEED [LENGTH_M]]]}"
count="${2:-6}"
first="${3:-$(( $(date +%s) % 100000 ))}"
length="${4:-0}"
study="$build/bin/tg-risk-study"
[[ -x "$study" ]] || { echo "unseen_sweep: $study not built" >&2; exit 2; }
[[ "$count" =~ ^[1-9][0-9]*$ ]] || { echo "unseen_sweep: COUNT '$count': expected a positive integer" >&2; exit 2; }
[[ "$first" =~ ^[0-9]+$ ]] || { echo "unseen_sweep: FIRST_SEED '$first': expected a non-negative integer" >&2; exit 2; }
[[ "$length" =~ ^[0-9]+$ ]] && { [[ "$length" -eq 0 ]] || [[ "$length" -ge 60 ]]; } ||
  { echo "unseen_sweep: LENGTH_M '$length': expected 0 (drawn) or at least 60 m" >&2; exit 2; }
host=()
if [[ -n "${HOST_CONFIG:-}" ]]; then
  [[ -f "$HOST_CONFIG" ]] || { echo "unseen_sweep: HOST_CONFIG '$HOST_CONFIG': no such file" >&2; exit 2; }
  host=(--host "$HOST_CONFIG")
fi
out="$(mktemp -d /tmp/tg-unseen-sweep.XXXXXX)"
echo "unseen_sweep: $count worlds from seed $first, files in $out"

# The worlds: one YAML per seed, drawn by Python's seeded generator (the same seed, the same world).
python3 - "$out" "$first" "$count" "$length" <<'PY'
import random, sys
out, first, count, length = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
for seed in range(first, first + count):
    r = random.Random(seed)
    tunnel_m = length if length else r.randint(150, 400)
    speed = r.choice([3, 5, 5, 8, 10, 12])
    reverse = r.random() < 0.3
    curve = r.choice(["", "left", "right"])
    alignment = f", alignment: {{radius_m: {r.randint(5000, 10000)}, turn: {curve}}}" if curve else ""
    lining = f"lining: {{roughness_mm: {r.uniform(1, 4):.1f}, joint_depth_mm: {r.randint(5, 15)}, seed: {seed}}}"
    # The train starts 0.5 m inside the tunnel at its entering end and runs to the other.
    start = tunnel_m - 0.5 if reverse else 0.5
    gen_from, gen_to = 25, tunnel_m - 20
    frames = r.choice([0, 40, 50, 60, 70])
    anchors = r.choice([0, 0, 2, 4])
    with open(f"{out}/w{seed}.yaml", "w") as f:
        f.write(f"# unseen_sweep world, seed {seed}\n")
        f.write(f"name: unseen_{seed}\n")
        f.write(f"tunnel: {{section: double_track_default, length_m: {tunnel_m}{alignment}, {lining}}}\n")
        f.write(f"motion: {{start_chainage_m: {start}, speed_kmh: {speed}, direction: {'reverse' if reverse else 'forward'}, time_scale: 1}}\n")
        f.write(f"odometry: {{scale_error: {r.uniform(-0.008, 0.008):.4f}, pulses_per_m: 200, slip_fraction: 0.02}}\n")
        f.write(f"generator: {{seed: {seed}, from_m: {gen_from}, to_m: {gen_to}, raised_objects_per_km: {r.randint(40, 200)}, "
                f"cables_per_km: {r.randint(5, 25)}, catenary_spacing_m: {frames}, anchor_sections_per_km: {anchors}, "
                f"transitions_per_km: {r.randint(0, 8)}, niches_per_km: {r.randint(0, 4)}}}\n")
PY

# Two at a time (one per core).
seeds=()
for ((s = first; s < first + count; ++s)); do seeds+=("$s"); done
run() {
  "$study" --scenario "$out/w$1.yaml" --heads F1,R1 "${host[@]}" --quiet --json "$out/w$1.json" > "$out/w$1.txt" 2>&1 ||
    echo "unseen_sweep: world $1 failed to run (rc $?): $out/w$1.txt" >&2
}
for ((i = 0; i < ${#seeds[@]}; i += 2)); do
  run "${seeds[i]}" &
  [[ $((i + 1)) -lt ${#seeds[@]} ]] && run "${seeds[i + 1]}" &
  wait
done

python3 - "$out" "$first" "$count" "${HOST_CONFIG:-$here/../../../deploy/config/demo/host.yaml}" <<'PY'
import json, os, re, sys
out, first, count, host = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
# The safety margin the run kept: envelope.margin_m of its host configuration.
m = re.search(r"^\s+margin_m:\s*([0-9.]+)", open(host).read(), re.M)
if not m:
    sys.exit(f"unseen_sweep: no envelope margin_m in {host}")
margin_m = float(m.group(1))
failed = []
print(f"{'world':>7} {'km':>5} {'km/h':>4} {'dir':>3} {'warned':>7} {'detected':>8} {'FA/km':>5} {'least':>7} "
      f"{'anchor least':>12} {'clearance err':>13} {'position':>8} {'class':>5}")
for seed in range(first, first + count):
    path = f"{out}/w{seed}.json"
    if not os.path.exists(path):
        failed.append(f"world {seed}: no score (see {out}/w{seed}.txt)")
        continue
    j = json.load(open(path))
    world = open(f"{out}/w{seed}.yaml").read()
    speed = re.search(r"speed_kmh: (\d+)", world).group(1)
    direction = "rev" if "direction: reverse" in world else "fwd"
    obs = j["obstacles"]
    must_warn = [o for o in obs if o["expected_warning"]]
    warned = [o for o in must_warn if o["warned"]]
    must_detect = [o for o in obs if o["expected_detection"]]
    detected = [o for o in must_detect if o["detected"]]
    passed = [o for o in obs if o.get("min_clearance_arm_m") is not None]
    others = [o["min_clearance_arm_m"] for o in passed if o["kind"] != "anchor_section"]
    anchors = [o["min_clearance_arm_m"] for o in passed if o["kind"] == "anchor_section"]
    rows = {r["requirement"]: r["measured"] for r in j["requirements"]}
    def row(prefix, pattern):
        for k, v in rows.items():
            if k.startswith(prefix):
                m = re.search(pattern, v)
                return m.group(1) if m else "-"
        return "-"
    least = min(others) if others else float("nan")
    print(f"{seed:7d} {j['km']:5.2f} {speed:>4} {direction:>3} {len(warned):3d}/{len(must_warn):<3d} {len(detected):4d}/{len(must_detect):<3d} "
          f"{j['false_alarms_per_km']:5.2f} {least * 1e3:5.0f} mm {min(anchors) * 1e3 if anchors else float('nan'):9.0f} mm "
          f"{row('avoidance', r'mean [|]error[|] ([0-9.]+ cm)'):>13} {row('position', r'median ([0-9.]+ cm)'):>8} "
          f"{row('obstacle class', r'([0-9]+ %)'):>5}")
    for o in must_warn:
        if not o["warned"]:
            failed.append(f"world {seed}: {o['kind']} {o['id']} at chainage {o['chainage_m']:.1f} m intrudes "
                          f"{-(o['clearance_working_m'] - margin_m) * 1e3:.0f} mm and was not warned 3-20 m ahead")
    for o in must_detect:
        if not o["detected"]:
            failed.append(f"world {seed}: {o['kind']} {o['id']} at chainage {o['chainage_m']:.1f} m not detected")
    if j["false_alarms"] > 0:
        failed.append(f"world {seed}: {j['false_alarms']} false alarm(s)")
    for o in passed:
        if o["kind"] != "anchor_section" and o["min_clearance_arm_m"] < margin_m:
            failed.append(f"world {seed}: {o['kind']} {o['id']} at chainage {o['chainage_m']:.1f} m passed "
                          f"{o['min_clearance_arm_m'] * 1e3:.0f} mm from the arm (margin {margin_m * 1e3:.0f} mm)")
print("least: the least true clearance alongside the arm of every obstacle passed but anchor sections (no retraction of "
      "this arm clears their wires: they are warned, and the train must stop)")
for f in failed:
    print("FAIL " + f)
print(f"unseen_sweep: {count - len({f.split(':')[0] for f in failed})} of {count} worlds meet every judged requirement")
sys.exit(1 if failed else 0)
PY
