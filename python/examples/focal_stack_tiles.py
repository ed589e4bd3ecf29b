#!/usr/bin/env python3
"""A focal stack of a light field too large for one worker's memory, rendered tile by tile on a
Dask cluster: one task per (focal plane, tile) (docs/python.md).

    PYTHONPATH=build/python python3 python/examples/focal_stack_tiles.py LF --planes 8 \\
        --tile 256 --workers 2 --memory-limit 1GiB

The light field is decoded once into a memory-mapped cache (batch.map does it); every task maps
that file and renders one tile of one plane (batch.tile_view: the whole picture's desired camera,
cropped), so a worker holds one tile's output and whichever pages of the views the kernel keeps
mapped: clean file pages it drops when memory is short, however large the light field is. The
tiles come back in order and are put together plane by plane as <out>/plane_KK.png (sRGB).
"""

import argparse
import os

import numpy as np

import drlf
from drlf import batch


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("light_field", help="a light field (any format drlf reads) or a .drlfcache")
    p.add_argument("-o", "--out", default="stack-tiles", help="output folder")
    p.add_argument("--planes", type=int, default=8, help="focal planes")
    p.add_argument("--tile", type=int, default=256, help="tile side in pixels")
    p.add_argument("--size", type=int, nargs=2, metavar=("W", "H"), default=None,
                   help="picture size (default: the light field's views')")
    p.add_argument("--aperture-size", type=float, default=8, help="disc diameter, camera spacings")
    p.add_argument("--workers", type=int, default=2, help="Dask worker processes (0: no Dask)")
    p.add_argument("--memory-limit", default="1GiB", help="each worker's memory limit")
    p.add_argument("--cache-dir", default="drlf-caches", help="where the cache goes")
    args = p.parse_args()

    # The picture and its tiles, from the light field (a cache maps it: nothing is decoded here).
    caches = batch.ensure_caches([args.light_field], args.cache_dir)
    lf = drlf.open(caches[0])
    near, far = lf.focus_range
    view = drlf.View(aperture="disc", aperture_size=args.aperture_size,
                     size=tuple(args.size) if args.size else None)
    _, width, height = lf.desired_camera(view)
    regions = batch.tiles(width, height, args.tile)
    planes = np.linspace(near, far, args.planes)
    items = [(d, r) for d in planes for r in regions]

    def render(lf, item):
        d, region = item
        return lf.render(batch.tile_view(lf, view.replace(focus_disparity=float(d)), region))

    # One task per tile; tiles differ in size at the edges, so they come back as a list.
    if args.workers > 0:
        with batch.local_client(workers=args.workers, memory_limit=args.memory_limit) as client:
            results = batch.map(render, caches, items, client=client, cache_dir=args.cache_dir)[0]
    else:
        results = batch.map(render, caches, items, cache_dir=args.cache_dir, threads=0)[0]

    os.makedirs(args.out, exist_ok=True)
    n = len(regions)
    for k in range(args.planes):
        picture = np.zeros((height, width, 3), np.float32)
        for (x, y, w, h), tile in zip(regions, results[k * n:(k + 1) * n]):
            picture[y:y + h, x:x + w] = tile
        drlf.write_image(os.path.join(args.out, f"plane_{k:02d}.png"), picture, overwrite=True)
    print(f"{args.planes} planes of {width}x{height} in {n} tiles each, in {args.out}/")


if __name__ == "__main__":
    main()
