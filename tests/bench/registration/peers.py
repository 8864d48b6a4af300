#!/usr/bin/env python3
"""Runs the peer methods on the inputs tg-bench-registration wrote (manifest.json): small_gicp GICP
and VGICP (PyPI small-gicp) pairwise from the same initial guesses, and KISS-ICP (PyPI kiss-icp) on
each sequence in order. One thread each. Writes results_peers.json in the same format as
results_cpp.json: per dataset and method, a list of {T (target from source, row-major 4x4), ms}."""
import json
import sys
from importlib.metadata import version
import time
from pathlib import Path

import numpy as np
import small_gicp

# The same downsampling as the C++ methods (tg-bench-registration: kSourceVoxel / kTargetVoxel).
DOWNSAMPLE_M = 0.25  # small_gicp's default; GICP needs its neighbourhoods: kept at its own default
VGICP_VOXEL_M = 1.0


def load(out, name):
    return np.fromfile(out / name, dtype=np.float32).reshape(-1, 3).astype(np.float64)


def small_gicp_pair(target, source, init, kind):
    t0 = time.perf_counter()
    r = small_gicp.align(target, source, init_T_target_source=init, registration_type=kind,
                         voxel_resolution=VGICP_VOXEL_M, downsampling_resolution=DOWNSAMPLE_M,
                         max_correspondence_distance=1.0, num_threads=1)
    return r.T_target_source, (time.perf_counter() - t0) * 1000


def kiss_sequence(clouds):
    from kiss_icp.config import KISSConfig
    from kiss_icp.kiss_icp import KissICP
    cfg = KISSConfig()
    cfg.data.deskew = False          # the inputs are deskewed already (as for every method)
    cfg.data.max_range = 100.0
    cfg.data.min_range = 0.0
    cfg.mapping.voxel_size = 0.5     # KISS-ICP's default rule: max_range / 100
    cfg.registration.max_num_threads = 1
    kiss = KissICP(cfg)
    out, last = [], np.eye(4)
    for k, c in enumerate(clouds):
        t0 = time.perf_counter()
        kiss.register_frame(c, np.zeros(len(c)))
        ms = (time.perf_counter() - t0) * 1000
        pose = kiss.last_pose.copy()
        if k > 0:
            out.append({"T": (np.linalg.inv(last) @ pose).reshape(-1).tolist(), "ms": ms})
        last = pose
    return out


def main():
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "bench-registration")
    manifest = json.loads((out / "manifest.json").read_text())
    results = {"datasets": {}, "notes": [
        f"small_gicp {version('small_gicp')}: align() timed whole (downsampling {DOWNSAMPLE_M} m, "
        "covariances, k-d tree or voxel map of both clouds, registration), num_threads=1",
        f"KISS-ICP {version('kiss-icp')}: register_frame timed whole, voxel 0.5 m, deskew off (inputs already deskewed), 1 thread; "
        "it runs each sequence in order (on KITTI its 5 frames, so no direct 0->4 registration)"]}
    for d in manifest["datasets"]:
        name = d["name"]
        print(f"peers: {name}", file=sys.stderr)
        clouds = [load(out, f) for f in d["frames"]]
        res = {}
        for kind in ("VGICP", "GICP"):
            lst = []
            for p in d["pairs"]:
                init = np.array(p["init"], dtype=float).reshape(4, 4)
                T, ms = small_gicp_pair(clouds[p["target"]], clouds[p["source"]], init, kind)
                lst.append({"T": np.asarray(T).reshape(-1).tolist(), "ms": ms})
            res["small_gicp_" + kind.lower()] = lst
        try:
            order = clouds if d["kind"] == "sequence" else [clouds[i] for i in sorted({p["target"] for p in d["pairs"]} |
                                                                                     {p["source"] for p in d["pairs"]})]
            res["kiss_icp"] = kiss_sequence(order)
        except Exception as e:  # noqa: BLE001 - a peer that cannot run is reported, not fatal
            res["kiss_icp"] = {"skipped": f"failed: {e}"}
        results["datasets"][name] = res
    (out / "results_peers.json").write_text(json.dumps(results))


if __name__ == "__main__":
    main()
