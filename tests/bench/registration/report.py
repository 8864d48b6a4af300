#!/usr/bin/env python3
"""Prints the registration benchmark table of issue 4 from results_cpp.json (this project, PCL NDT)
and results_peers.json (small_gicp, KISS-ICP), all produced in the same run on the same inputs.

Errors: real HDL-32E pair against both published estimates; KITTI (no poses): chain 0->1->2->3->4
against the direct 0->4 registration; simulated sequences against exact truth (mean relative pose
error per frame, along-track drift at the end as % of distance travelled)."""
import json
import math
import sys
from pathlib import Path

import numpy as np

METHODS = [("ours", "this project"), ("pcl_ndt", "PCL NDT"), ("small_gicp_vgicp", "small_gicp VGICP"),
           ("small_gicp_gicp", "small_gicp GICP"), ("kiss_icp", "KISS-ICP")]


def mat(v):
    return np.array(v, dtype=float).reshape(4, 4)


def err(a, b):
    d = np.linalg.inv(b) @ a
    t = np.linalg.norm(d[:3, 3])
    c = max(-1.0, min(1.0, (np.trace(d[:3, :3]) - 1) / 2))
    return t, math.degrees(math.acos(c))


def median(v):
    return float(np.median(v)) if len(v) else float("nan")


def main():
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "bench-registration")
    cpp = json.loads((out / "results_cpp.json").read_text())
    peers_path = out / "results_peers.json"
    peers = json.loads(peers_path.read_text()) if peers_path.exists() else {"datasets": {}}
    manifest = {d["name"]: d for d in json.loads((out / "manifest.json").read_text())["datasets"]}
    rows = []
    summary = {}
    for d in cpp["datasets"]:
        name = d["name"]
        methods = dict(d["methods"])
        methods.update(peers["datasets"].get(name, {}))
        summary[name] = {}
        for key, label in METHODS:
            m = methods.get(key)
            if m is None:
                continue
            if isinstance(m, dict) and "skipped" in m:
                rows.append((name, label, m["skipped"], "", "", ""))
                continue
            ms = median([p["ms"] for p in m])
            Ts = [mat(p["T"]) for p in m]
            if name == "hdl32_pair":
                e1 = err(Ts[0], mat(d["truth"]["fast_gicp"]))
                e2 = err(Ts[0], mat(d["truth"]["small_gicp"]))
                acc = f"vs fast_gicp {e1[0]*100:.2f} cm {e1[1]:.3f} deg; vs small_gicp {e2[0]*100:.2f} cm {e2[1]:.3f} deg"
                summary[name][key] = {"ms": ms, "err": max(e1[0], e2[0]), "err_rot": max(e1[1], e2[1])}
            elif name == "ouster_os1_3":
                truth = [mat(t) for t in d["truth_pairs"]]
                if len(Ts) == len(truth):
                    es = [err(T, t) for T, t in zip(Ts, truth)]
                    acc = "vs poses file: " + "; ".join(f"{p} {e[0]*100:.2f} cm {e[1]:.3f} deg" for p, e in zip(("0->1", "1->2", "0->2"), es))
                    summary[name][key] = {"ms": ms, "err": max(e[0] for e in es)}
                else:
                    es = [err(T, t) for T, t in zip(Ts, truth[:2])]
                    acc = "vs poses file (sequence): " + "; ".join(f"{p} {e[0]*100:.2f} cm {e[1]:.3f} deg" for p, e in zip(("0->1", "1->2"), es))
                    summary[name][key] = {"ms": ms}
            elif name == "kitti_raw_5":
                if len(Ts) >= 5:
                    chain = Ts[0] @ Ts[1] @ Ts[2] @ Ts[3]
                    e = err(chain, Ts[4])
                    acc = f"chain 0..4 vs direct 0->4: {e[0]*100:.2f} cm {e[1]:.3f} deg"
                else:
                    chain = np.eye(4)
                    for T in Ts:
                        chain = chain @ T
                    acc = f"0->4 travel {np.linalg.norm(chain[:3, 3]):.3f} m (sequence method: no direct 0->4)"
                summary[name][key] = {"ms": ms}
            else:
                truth = [mat(p) for p in manifest[name]["truth_poses"]]
                rel = [np.linalg.inv(truth[k]) @ truth[k + 1] for k in range(len(truth) - 1)]
                n = min(len(rel), len(Ts))
                rpe = [err(Ts[k], rel[k]) for k in range(n)]
                pose = np.eye(4)
                for T in Ts[:n]:
                    pose = pose @ T
                travelled = np.linalg.norm((np.linalg.inv(truth[0]) @ truth[n])[:3, 3])
                true_end = np.linalg.inv(truth[0]) @ truth[n]
                drift = (pose[0, 3] - true_end[0, 3]) / travelled * 100
                lateral = math.hypot(pose[1, 3] - true_end[1, 3], pose[2, 3] - true_end[2, 3])
                acc = (f"RPE {np.mean([r[0] for r in rpe])*1000:.1f} mm {np.mean([r[1] for r in rpe]):.3f} deg; "
                       f"along-track drift {drift:+.2f} % of {travelled:.1f} m; lateral/vertical {lateral*100:.1f} cm")
                summary[name][key] = {"ms": ms, "drift_pct": drift}
            rows.append((name, label, f"{ms:.2f}", "", acc, f"{len(m)}"))
        base = summary[name].get("ours", {}).get("ms")
        rows_for = [i for i, r in enumerate(rows) if r[0] == name]
        for i in rows_for:
            r = rows[i]
            try:
                ratio = float(r[2]) / base if base else float("nan")
                rows[i] = (r[0], r[1], r[2], f"{ratio:.1f}x", r[4], r[5])
            except ValueError:
                pass
    print("\n## Registration: one thread, same inputs, same run (time: median per registration)\n")
    print("| data | method | ms | time / ours | error | registrations |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print("| " + " | ".join(str(x) for x in r) + " |")
    for miss in cpp.get("missing", []):
        print(f"| (missing) | {miss} | | | real data not found | |")
    for note in peers.get("notes", []):
        print(f"\nnote: {note}")
    print("\n## Densification (this project, N = 10 frames) and wall thickness (registration blur)\n")
    print("| data | points per frame | dense map points | frames | lining sigma single frame | lining sigma dense | ratio |")
    print("|---|---|---|---|---|---|---|")
    for d in cpp["datasets"]:
        if "dense" not in d or not d["dense"]:
            continue
        last = d["dense"][-1]
        s1, s2 = d["wall_sigma_single_m"], d["wall_sigma_dense_m"]
        print(f"| {d['name']} | {last['points_before']} | {last['points_after']} | {last['frames']} | "
              f"{s1*1000:.1f} mm | {s2*1000:.1f} mm | {s2/s1 if s1 else float('nan'):.2f} |")
    print("\n## Degeneracy (this project): frames whose along-track direction was unobservable\n")
    for d in cpp["datasets"]:
        if "ours_degenerate_along_track_frames" in d:
            print(f"- {d['name']}: {d['ours_degenerate_along_track_frames']} of {len(d['ours_status']) - 1} frames")
    (out / "summary.json").write_text(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main()
