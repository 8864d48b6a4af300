#!/usr/bin/env bash
# The demo: installs what is needed, builds, and runs the whole system (three sensor heads on a
# simulated tunnel, the host pipeline, the simulated arm controller) for a bounded time, then prints
# a summary. Ctrl-C stops everything cleanly at any time.
#
#   deploy/demo.sh [--seconds N] [--no-install] [--keep DIR]
#
# Everything runs inside a private network namespace when one can be made (root, or unprivileged
# user namespaces), so the demo's multicast and Modbus traffic cannot leave this machine.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
seconds=30
install=1
keep=""
while (($#)); do
  case "$1" in
    --seconds) seconds=$2; shift 2 ;;
    --no-install) install=0; shift ;;
    --keep) keep=$2; shift 2 ;;
    --inside) shift; break ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "demo.sh: unknown option '$1' (expected --seconds N, --no-install, --keep DIR)" >&2; exit 2 ;;
  esac
done

if [[ "${TG_DEMO_INSIDE:-0}" != 1 ]]; then
  if ((install)); then "$repo/deploy/install-deps.sh"; fi
  echo "== building (release preset)"
  cmake --preset release -S "$repo" >/dev/null
  cmake --build --preset release
  export TG_DEMO_INSIDE=1 TG_DEMO_SECONDS=$seconds TG_DEMO_KEEP=$keep
  if [[ $(id -u) -eq 0 ]] && unshare --net true 2>/dev/null; then
    sysctl -q -w net.core.rmem_max=16777216 || true
    exec unshare --net "$0" --inside
  elif unshare --net --map-root-user true 2>/dev/null; then
    exec unshare --net --map-root-user "$0" --inside
  else
    echo "== no network namespace available: running on this machine's loopback (multicast TTL 0)"
    exec "$0" --inside
  fi
fi

# ---- inside the namespace -------------------------------------------------------------------------
seconds=${TG_DEMO_SECONDS:-30}
if ip link show lo >/dev/null 2>&1; then
  ip link set lo up 2>/dev/null || true
  ip route add 224.0.0.0/4 dev lo 2>/dev/null || true
fi
bin="$repo/build/release/bin"
cfg="$repo/deploy/config/demo"
run=${TG_DEMO_KEEP:-$(mktemp -d /tmp/tg-demo.XXXXXX)}
mkdir -p "$run"
pids=()
stop_all() {
  trap - INT TERM
  # Heads first (the host then sees them go), then the host, then the arm controller.
  for p in "${pids[@]:2}"; do kill -TERM "$p" 2>/dev/null || true; done
  sleep 0.3
  kill -TERM "${pids[1]}" 2>/dev/null || true
  sleep 0.3
  kill -TERM "${pids[0]}" 2>/dev/null || true
  wait || true
}
trap 'echo; echo "== Ctrl-C: stopping"; stop_all; summary; exit 130' INT TERM

summary() {
  echo
  echo "== summary (logs in $run)"
  python3 - "$run" <<'PY'
import json, sys, os
run = sys.argv[1]
def load(name):
    try:
        return json.load(open(os.path.join(run, name)))
    except Exception:
        return None
h, a = load("host-summary.json"), load("arm-summary.json")
if h:
    print(f"  frames       {h['frames_complete']} complete, {h['frames_incomplete']} incomplete "
          f"({h['chunks_missing']} chunks lost, {h['chunks_malformed']} malformed)")
    print(f"  obstacles    {h['obstacle_reports']} reports in {h['cycles_with_obstacles']} of {h['cycles']} cycles, "
          f"{h['warning_cycles']} cycles at warning or above")
    r = h["max_retraction_mm"]
    print(f"  commands     max retraction: arm {r[0]} mm, antennas {r[1]} / {r[2]} / {r[3]} mm; "
          f"{h['modbus']['writes']} Modbus writes ({h['modbus']['failsafe_writes']} fail-safe)")
    reasons = ", ".join(f"{k} ({v}x)" for k, v in h["failsafe_reasons"].items()) or "none"
    print(f"  faults       {h['failsafe_episodes']} fail-safe episodes: {reasons}; "
          f"{h['modbus']['errors']} Modbus errors; {h['lcm_malformed']} malformed messages")
if a:
    print(f"  arm          {a['commands_changed']} command changes received, {a['watchdog_trips']} watchdog trips, "
          f"final retraction {a['final_retraction_mm']} mm")
if not h and not a:
    print("  no summaries written (processes did not start; see the logs)")
PY
}

echo "== starting the arm controller simulator, the host and three sensor heads for ${seconds} s (Ctrl-C stops)"
"$bin/tg-arm-sim" --port 1502 --journal "$run/arm-journal.jsonl" --summary-json "$run/arm-summary.json" \
  2>"$run/arm.log" &
pids+=($!)
"$bin/tg-host" --config "$cfg/host.yaml" --summary-json "$run/host-summary.json" 2> >(tee "$run/host.log" >&2) &
pids+=($!)
sleep 0.5
epoch=$(( $(date +%s%N) + 500000000 ))
for h in F1 F2 R1; do
  "$bin/tg-head" --config "$cfg/head-$h.yaml" --sim-epoch-ns "$epoch" 2>"$run/head-$h.log" &
  pids+=($!)
done
end=$(( $(date +%s) + seconds ))
while (( $(date +%s) < end )); do
  for p in "${pids[@]}"; do
    if ! kill -0 "$p" 2>/dev/null; then echo "== a process stopped early; see $run"; stop_all; summary; exit 1; fi
  done
  sleep 1
done
echo "== ${seconds} s done: stopping"
stop_all
summary
