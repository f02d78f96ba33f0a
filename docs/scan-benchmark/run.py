#!/usr/bin/env python3
"""The scan benchmark of issue 14: `cas localize` (exact CAD faces) against Open3D's
point-to-plane ICP with a Tukey kernel and small_gicp, on the same data, in one run.

    pip install open3d small-gicp numpy      # Open3D also needs Debian's libusb-1.0-0
    python3 docs/scan-benchmark/run.py [--sizes 100000,1000000] [--repeat 3]

It builds `cas` and `xtask` (release), writes the data with `cargo xtask generate scan`
(target/scan-benchmark: the catalog bracket at a known pose; scans with 10% outliers and clean
ones; the CAD as a dense cloud of the same size with exact normals for the peers; one start pose
for everybody, the truth moved by 2 degrees and 1 mm), then times

- ours: the whole `cas localize` process (reading the PLY or CSV, the model, the fit, the JSON),
- the peers: their registration call alone (reading and building their clouds not counted),
  each in its own Python process,

and records the pose error against the truth and each process's peak resident memory (GNU
`time`, Debian's `time` package). The table goes to docs/scan-benchmark/README.md and the raw numbers to
docs/scan-benchmark/results.json. The best time of `--repeat` runs is reported.
"""

import argparse
import importlib.metadata
import json
import math
import os
import platform
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DATA = os.path.join(ROOT, "target", "scan-benchmark")
OUT = os.path.join(ROOT, "docs", "scan-benchmark")

# Open3D: robust point-to-plane ICP, coarse to fine (max correspondence distance, Tukey k).
# One call at the finest setting does not converge from the common start; one call at the
# coarsest is not accurate; this schedule was the best of those tried (see the README).
OPEN3D_SCHEDULE = [(5.0, 1.0), (1.0, 0.1), (0.1, 0.01)]


def read_ply(path):
    """x y z (and nx ny nz when present) of a binary little-endian PLY of doubles."""
    import numpy as np

    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().split("\n")
    n = int(next(l for l in header if l.startswith("element vertex")).split()[2])
    props = [l.split()[2] for l in header if l.startswith("property")]
    arr = np.frombuffer(data[end:], dtype="<f8", count=n * len(props)).reshape(n, len(props))
    pts = np.array(arr[:, :3], order="C")
    normals = np.array(arr[:, 3:6], order="C") if len(props) >= 6 else None
    return pts, normals


def pose_of(path):
    import numpy as np

    with open(path) as f:
        return np.array(json.load(f)["transform"], dtype=float)


def pose_error(truth, got):
    """(rotation in degrees, translation in mm) of truth^-1 got."""
    import numpy as np

    e = np.linalg.inv(truth) @ got
    c = max(-1.0, min(1.0, (np.trace(e[:3, :3]) - 1.0) / 2.0))
    return math.degrees(math.acos(c)), float(np.linalg.norm(e[:3, 3]))


def peer(args):
    """Runs one peer registration (in a child process) and prints its JSON."""
    import numpy as np

    src, _ = read_ply(args.source)
    tgt, normals = read_ply(args.target)
    init = np.linalg.inv(pose_of(args.init))  # machine -> model: source (scan) to target (CAD)
    if args.peer == "open3d":
        import open3d as o3d

        reg = o3d.pipelines.registration
        s = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(src))
        t = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(tgt))
        t.normals = o3d.utility.Vector3dVector(normals)
        crit = reg.ICPConvergenceCriteria(
            relative_fitness=1e-12, relative_rmse=1e-12, max_iteration=100
        )
        t0 = time.perf_counter()
        T = init
        iters = 0
        for dist, k in OPEN3D_SCHEDULE:
            est = reg.TransformationEstimationPointToPlane(reg.TukeyLoss(k=k))
            r = reg.registration_icp(s, t, dist, T, est, crit)
            T = np.asarray(r.transformation)
            iters += 1
        seconds = time.perf_counter() - t0
        extra = {"fitness": r.fitness, "inlier_rmse": r.inlier_rmse, "calls": iters}
    else:
        import small_gicp

        t0 = time.perf_counter()
        r = small_gicp.align(
            tgt,
            src,
            init,
            registration_type=args.peer.split(":")[1],
            downsampling_resolution=args.downsampling,
            max_correspondence_distance=2.0,
            num_threads=os.cpu_count() or 1,
            max_iterations=100,
            rotation_epsilon=1e-9,
            translation_epsilon=1e-9,
        )
        seconds = time.perf_counter() - t0
        T = np.asarray(r.T_target_source)
        extra = {"iterations": r.iterations, "converged": bool(r.converged), "inliers": r.num_inliers}
    print(json.dumps({"seconds": seconds, "transform": np.linalg.inv(T).tolist(), **extra}))


def run(cmd):
    """Runs cmd; returns (wall seconds, peak RSS bytes, stdout). The peak is measured by GNU
    time around the command (a child forked from this Python process would count the parent's
    pages it started with)."""
    rss_file = os.path.join(DATA, "rss.txt")
    t0 = time.perf_counter()
    p = subprocess.run(["/usr/bin/time", "-f", "%M", "-o", rss_file] + cmd, capture_output=True, cwd=ROOT)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{p.stderr.decode()}")
    with open(rss_file) as f:
        rss = int(f.read().split()[-1]) * 1024
    return wall, rss, p.stdout.decode()


def machine_name():
    try:
        with open("/proc/cpuinfo") as f:
            model = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        model = platform.processor()
    return f"{model}, {os.cpu_count()} cores, {platform.system()} {platform.release()}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="100000,1000000")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--peer")
    ap.add_argument("--source")
    ap.add_argument("--target")
    ap.add_argument("--init")
    ap.add_argument("--downsampling", type=float, default=0.25)
    args = ap.parse_args()
    if args.peer:
        return peer(args)
    import numpy as np
    import open3d
    import small_gicp  # noqa: F401  (fail early when a peer is missing)

    sizes = [int(s) for s in args.sizes.split(",")]
    subprocess.run(["cargo", "build", "--release", "-p", "machine", "--bin", "cas", "-p", "xtask"], cwd=ROOT, check=True)
    subprocess.run(
        [os.path.join(ROOT, "target/release/xtask"), "generate", "scan", "--points", args.sizes, "--out", DATA],
        cwd=ROOT,
        check=True,
    )
    cas = os.path.join(ROOT, "target/release/cas")
    truth = pose_of(os.path.join(DATA, "truth.json"))
    start = os.path.join(DATA, "start.json")
    rows = []
    for n in sizes:
        scan = os.path.join(DATA, f"scan-{n}.ply")
        clean_ply = os.path.join(DATA, f"clean-{n}.ply")
        clean_csv = os.path.join(DATA, f"clean-{n}.csv")
        cad = os.path.join(DATA, f"cad-{n}.ply")
        cases = [
            ("scan, 10% outliers", "ours: cas localize --robust tukey (PLY, unlabelled)",
             [cas, "localize", "--model", "bracket", "--points", scan, "--robust", "tukey", "--init", start, "--json"], "cas"),
            ("scan, 10% outliers", "Open3D point-to-plane ICP, Tukey (3 calls)",
             [sys.executable, __file__, "--peer", "open3d", "--source", scan, "--target", cad, "--init", start], "peer"),
            ("scan, 10% outliers", "small_gicp PLANE_ICP",
             [sys.executable, __file__, "--peer", "small_gicp:PLANE_ICP", "--source", scan, "--target", cad, "--init", start], "peer"),
            ("scan, 10% outliers", "small_gicp GICP",
             [sys.executable, __file__, "--peer", "small_gicp:GICP", "--source", scan, "--target", cad, "--init", start], "peer"),
            ("labelled, no outliers", "ours: cas localize (CSV x,y,z,face)",
             [cas, "localize", "--model", "bracket", "--points", clean_csv, "--init", start, "--json"], "cas"),
            ("labelled, no outliers", "ours: cas localize (PLY, unlabelled)",
             [cas, "localize", "--model", "bracket", "--points", clean_ply, "--init", start, "--json"], "cas"),
            ("labelled, no outliers", "Open3D point-to-plane ICP, Tukey (3 calls)",
             [sys.executable, __file__, "--peer", "open3d", "--source", clean_ply, "--target", cad, "--init", start], "peer"),
            ("labelled, no outliers", "small_gicp PLANE_ICP",
             [sys.executable, __file__, "--peer", "small_gicp:PLANE_ICP", "--source", clean_ply, "--target", cad, "--init", start], "peer"),
        ]
        for data, method, cmd, kind in cases:
            best = None
            for _ in range(args.repeat):
                wall, rss, out = run(cmd)
                doc = json.loads(out.strip().splitlines()[-1])
                seconds = wall if kind == "cas" else doc["seconds"]
                if best is None or seconds < best[0]:
                    best = (seconds, rss, doc)
            seconds, rss, doc = best
            rot, trans = pose_error(truth, np.array(doc["transform"]))
            row = {
                "points": n,
                "data": data,
                "method": method,
                "timed": "whole process" if kind == "cas" else "registration call",
                "seconds": seconds,
                "peak_rss_bytes": rss,
                "bytes_per_point": rss / n,
                "rotation_error_deg": rot,
                "translation_error_mm": trans,
                "status": doc.get("status"),
                "outliers": len(doc["outliers"]) if doc.get("outliers") is not None else None,
                "extra": {k: v for k, v in doc.items() if k not in ("transform", "residuals", "robust", "assignment", "outliers")}
                if kind == "peer"
                else {"iterations": doc.get("iterations")},
            }
            rows.append(row)
            print(f"{n:>8} {data:<22} {method:<52} {seconds:8.3f} s  {rss / 2**20:7.0f} MiB  {rot:.2e} deg  {trans:.2e} mm", flush=True)
    os.makedirs(OUT, exist_ok=True)
    info = {
        "machine": machine_name(),
        "date": time.strftime("%Y-%m-%d"),
        "open3d": importlib.metadata.version("open3d"),
        "small_gicp": importlib.metadata.version("small-gicp"),
        "open3d_schedule": OPEN3D_SCHEDULE,
        "rows": rows,
    }
    with open(os.path.join(OUT, "results.json"), "w") as f:
        json.dump(info, f, indent=1)
    lines = [
        "| points | data | method | timed | seconds | peak RSS (MiB) | bytes/point | rotation error (°) | translation error (mm) |",
        "|---:|---|---|---|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        lines.append(
            f"| {r['points']:,} | {r['data']} | {r['method']} | {r['timed']} | {r['seconds']:.3f} | {r['peak_rss_bytes'] / 2**20:.0f} | {r['bytes_per_point']:.0f} | {r['rotation_error_deg']:.1e} | {r['translation_error_mm']:.1e} |"
        )
    with open(os.path.join(OUT, "table.md"), "w") as f:
        f.write(f"Machine: {info['machine']}; {info['date']}; Open3D {info['open3d']}, small_gicp {info['small_gicp']}.\n\n")
        f.write("\n".join(lines) + "\n")
    print(f"wrote {OUT}/results.json and table.md")


if __name__ == "__main__":
    main()
