#!/usr/bin/env bash
# Installs a release build onto this computer: binaries to /usr/local/bin, the lcm-spy types jar and
# launcher, configuration to /etc/tunnelguard (existing files are kept), systemd units and the
# sysctl settings. Run after `cmake --preset release && cmake --build --preset release`.
#   deploy/install.sh --role host|head [--head-id F1] [--prefix /usr/local]
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
role="" head_id="" prefix=/usr/local
while (($#)); do
  case "$1" in
    --role) role=$2; shift 2 ;;
    --head-id) head_id=$2; shift 2 ;;
    --prefix) prefix=$2; shift 2 ;;
    *) echo "install.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[[ "$role" == host || "$role" == head ]] || { echo "install.sh: --role host or --role head is required" >&2; exit 2; }
[[ "$role" == host || "$head_id" =~ ^[A-Z][A-Z0-9]{0,7}$ ]] || { echo "install.sh: --head-id like F1 is required for a head" >&2; exit 2; }
build="$repo/build/release"
[[ -x "$build/bin/tg-head" ]] || { echo "install.sh: no release build in $build (cmake --preset release && cmake --build --preset release)" >&2; exit 2; }
install -d "$prefix/bin" "$prefix/share/tunnelguard" /etc/tunnelguard
if [[ "$role" == host ]]; then
  install -m 755 "$build/bin/tg-host" "$build/bin/tg-lcm-echo" "$prefix/bin/"
  [[ -f "$build/share/tg_types.jar" ]] && install -m 644 "$build/share/tg_types.jar" "$prefix/share/tunnelguard/"
  install -m 755 "$repo/deploy/lcm-spy.sh" "$prefix/bin/tg-lcm-spy"
  [[ -f /etc/tunnelguard/host.yaml ]] || install -m 644 "$repo/deploy/config/demo/host.yaml" /etc/tunnelguard/host.yaml
  install -m 644 "$repo/deploy/systemd/tg-host.service" /etc/systemd/system/
else
  install -m 755 "$build/bin/tg-head" "$prefix/bin/"
  [[ -f "/etc/tunnelguard/head-$head_id.yaml" ]] || echo "install.sh: write /etc/tunnelguard/head-$head_id.yaml (see firmware/README.md)"
  install -m 644 "$repo/deploy/systemd/tg-head@.service" /etc/systemd/system/
  install -m 644 "$repo/deploy/ptp/ptp4l-head.conf" /etc/tunnelguard/
fi
install -m 644 "$repo/deploy/sysctl/90-tunnelguard.conf" /etc/sysctl.d/
sysctl -q -p /etc/sysctl.d/90-tunnelguard.conf || true
if command -v systemctl >/dev/null && [[ -d /run/systemd/system ]]; then systemctl daemon-reload; fi
unit=tg-host
[[ "$role" == head ]] && unit="tg-head@$head_id"
echo "installed tunnelguard ($role${head_id:+ $head_id}) into $prefix; enable with: systemctl enable --now $unit"
