#!/usr/bin/env bash
# Runs a command inside a fresh network namespace that has only loopback, with multicast routed on
# it, so that a test's LCM and Modbus traffic can reach nothing but itself. Exit 77 (ctest: skipped)
# when no namespace can be made here, saying why.
set -u
if [[ "${TG_IN_NETNS:-0}" == 1 ]]; then exec "$@"; fi
if ! command -v unshare >/dev/null || ! command -v ip >/dev/null; then
  echo "SKIPPED: unshare or ip (util-linux, iproute2) not installed; integration tests need a network namespace" >&2
  exit 77
fi
# Root makes the namespace directly; otherwise try an unprivileged user namespace.
if [[ $(id -u) -eq 0 ]]; then ns=(unshare --net); else ns=(unshare --net --map-root-user); fi
if ! "${ns[@]}" true 2>/dev/null; then
  echo "SKIPPED: cannot create a network namespace here (needs root or unprivileged user namespaces)" >&2
  exit 77
fi
# Large LCM messages need a receive buffer above the kernel's default maximum (global, not per namespace).
if [[ $(id -u) -eq 0 ]]; then
  cur=$(sysctl -n net.core.rmem_max 2>/dev/null || echo 0)
  if (( cur < 16777216 )); then sysctl -q -w net.core.rmem_max=16777216 >/dev/null 2>&1 || true; fi
fi
exec "${ns[@]}" env TG_IN_NETNS=1 bash -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec "$@"' in_netns "$@"
