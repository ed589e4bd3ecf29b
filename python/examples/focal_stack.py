#!/usr/bin/env python3
"""A focal stack per light field, one Dask task per (light field, focal plane) (docs/python.md).

    PYTHONPATH=build/python python3 python/examples/focal_stack.py LF [LF ...] --planes 12

Every light field is decoded once into a memory-mapped cache; the tasks of its planes, on any
worker, map that cache instead of decoding the views again. Each stack is written as
<out>/<name>/plane_KK.png (sRGB), planes uniform in disparity over the suggested focus range.
"""

import argparse
import os

import numpy as np

import drlf
from drlf import batch


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("light_fields", nargs="+", help="light fields (any format drlf reads)")
    p.add_argument("-o", "--out", default="stacks", help="output folder")
    p.add_argument("--planes", type=int, default=12, help="focal planes per stack")
    p.add_argument("--aperture-size", type=float, default=8, help="disc diameter, camera spacings")
    p.add_argument("--workers", type=int, default=2, help="Dask worker processes (0: no Dask)")
    p.add_argument("--cache-dir", default="drlf-caches", help="where the caches go")
    args = p.parse_args()

    fractions = np.linspace(0, 1, args.planes)
    size = args.aperture_size

    def render(lf, f):
        near, far = lf.focus_range
        return lf.render(focus_disparity=near + f * (far - near), aperture="disc",
                         aperture_size=size)

    if args.workers > 0:
        with batch.local_client(workers=args.workers) as client:
            stacks = batch.map(render, args.light_fields, fractions, client=client,
                               cache_dir=args.cache_dir)
    else:
        stacks = batch.map(render, args.light_fields, fractions, cache_dir=args.cache_dir,
                           threads=0)
    for path, stack in zip(args.light_fields, stacks):
        folder = os.path.join(args.out, os.path.basename(os.path.normpath(path)))
        os.makedirs(folder, exist_ok=True)
        for k, image in enumerate(stack):
            drlf.write_image(os.path.join(folder, f"plane_{k:02d}.png"), image, overwrite=True)
        print(f"{path}: {len(stack)} planes in {folder}")


if __name__ == "__main__":
    main()
