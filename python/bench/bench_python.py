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

import numpy as np

import drlf
from drlf import batch


def per_call(fn, calls, blocks):
    """The fastest block mean of fn's seconds per call (blocks of `calls` calls)."""
    best = float("inf")
    for _ in range(blocks):
        t0 = time.perf_counter()
        for _ in range(calls):
            fn()
        best = min(best, (time.perf_counter() - t0) / calls)
    return best


def bench_overhead(lf, repeats):
    view = drlf.View(size=(512, 512), focus_depth=40, aperture="disc", aperture_size=6)
    lf.render(view)  # warm: page in, renderer made
    cpp, py = [], []
    # Interleaved, so that a change of machine load hits both alike.
    for _ in range(repeats):
        cpp += drlf._time_render_cpp(lf, view, 1)
        t0 = time.perf_counter()
        lf.render(view)
        py.append(time.perf_counter() - t0)
    # What Python adds per call does not depend on the image size: measured on 1x1 renders, many
    # calls, it stands out of the noise of a shared machine, where two 512x512 timings differ by
    # more than the overhead itself.
    tiny = view.replace(size=(1, 1))
    cpp_tiny = per_call(lambda: drlf._time_render_cpp(lf, tiny, 1), 200, 5)
    py_tiny = per_call(lambda: lf.render(tiny), 200, 5)
    added = py_tiny - cpp_tiny
    c = statistics.median(cpp)
    return {"render_512_cpp_median_ms": 1e3 * c,
            "render_512_python_median_ms": 1e3 * statistics.median(py),
            "render_512_cpp_min_ms": 1e3 * min(cpp), "render_512_python_min_ms": 1e3 * min(py),
            "render_1x1_cpp_us": 1e6 * cpp_tiny, "render_1x1_python_us": 1e6 * py_tiny,
            "python_added_us_per_call": 1e6 * added,
            "overhead_percent_of_512_render": 100 * added / min(cpp), "repeats": repeats}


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
    out = {"light_fields": count, "task": "depth, 32 planes, 9x9 views of 160x120",
           "load_average_before": os.getloadavg()[0]}
    results = {}
    for workers in (1, 2):
        with batch.local_client(workers=workers, threads=1) as client:
            batch.map(depth_task, paths[:workers], client=client, cache_dir=caches)  # warm up
            best = float("inf")
            for _ in range(3):  # best of 3: the machine is shared
                t0 = time.perf_counter()
                results[workers] = batch.map(depth_task, paths, client=client, cache_dir=caches)
                best = min(best, time.perf_counter() - t0)
            out[f"seconds_{workers}_workers"] = best
    out["speedup"] = out["seconds_1_workers"] / out["seconds_2_workers"]
    out["same_maps"] = all(np.array_equal(a, b, equal_nan=True)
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
