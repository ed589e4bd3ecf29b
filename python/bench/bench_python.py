#!/usr/bin/env python3
"""Benchmarks of the Python module (docs/python.md has the figures):

1. the Python call overhead of LightField.render against the same library calls timed in C++
   (drlf._time_render_cpp: ResolveView + the renderer, no Python in the loop), on the built-in
   sample at 512x512, the goal being under 5%;
2. the speed-up of a drlf.batch over light fields on a Dask LocalCluster of 2 workers against 1
   (one thread each, processes).

    PYTHONPATH=build/python python3 python/bench/bench_python.py [--repeats 20] [--json out.json]
"""

import argparse
import json
import os
import statistics
import tempfile
import time

import drlf
from drlf import batch


def bench_overhead(lf, repeats):
    view = drlf.View(size=(512, 512), focus_depth=40, aperture="disc", aperture_size=6)
    lf.render(view)  # warm: page in, renderer made
    cpp = []
    py = []
    # Interleaved, so that a change of machine load hits both alike.
    for _ in range(repeats):
        cpp += drlf._time_render_cpp(lf, view, 1)
        t0 = time.perf_counter()
        lf.render(view)
        py.append(time.perf_counter() - t0)
    c, p = statistics.median(cpp), statistics.median(py)
    return {"render_512_cpp_ms": 1e3 * c, "render_512_python_ms": 1e3 * p,
            "overhead_percent": 100 * (p - c) / c, "repeats": repeats}


def depth_task(lf):
    return lf.depth(planes=32)["disparity"]


def bench_dask(root, count):
    paths = []
    for k in range(count):
        p = os.path.join(root, f"lf{k}")
        scene = ("default", "slanted", "weak-texture", "fine-occluders")[k % 4]
        drlf.synth(p, scene=scene, rows=9, cols=9, size=(160, 120), supersample=1)
        paths.append(p)
    caches = os.path.join(root, "caches")
    batch.ensure_caches(paths, caches)
    out = {"light_fields": count, "task": "depth, 32 planes, 9x9 views of 160x120"}
    results = {}
    for workers in (1, 2):
        with batch.local_client(workers=workers, threads=1) as client:
            batch.map(depth_task, paths[:workers], client=client, cache_dir=caches)  # warm up
            t0 = time.perf_counter()
            results[workers] = batch.map(depth_task, paths, client=client, cache_dir=caches)
            out[f"seconds_{workers}_workers"] = time.perf_counter() - t0
    out["speedup"] = out["seconds_1_workers"] / out["seconds_2_workers"]
    out["same_maps"] = all((a == b).all() or ((a != a) == (b != b)).all()
                           for a, b in zip(results[1], results[2]))
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=20)
    p.add_argument("--light-fields", type=int, default=6)
    p.add_argument("--json", help="also write the figures here")
    args = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        sample = os.path.join(tmp, "sample")
        drlf.synth(sample)  # the built-in sample: 16x16 views of 320x240
        figures = {"cores": os.cpu_count()}
        figures.update(bench_overhead(drlf.open(sample), args.repeats))
        figures.update(bench_dask(tmp, args.light_fields))
    print(json.dumps(figures, indent=2))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(figures, f, indent=2)


if __name__ == "__main__":
    main()
