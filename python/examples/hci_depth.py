#!/usr/bin/env python3
"""Depth from focus and the HCI benchmark's metrics for every HCI scene under a folder, one Dask
task per scene (docs/python.md).

    PYTHONPATH=build/python python3 python/examples/hci_depth.py ../shared/data --workers 2

Each scene folder holds parameters.cfg and input_CamNNN.png (and, for the scenes with ground
truth, gt_disp_lowres.pfm). The scenes are decoded once into memory-mapped caches (--cache-dir),
which the tasks open instead of decoding the PNGs again. Prints BadPix(0.07) and MSE*100 per
scene and writes each disparity map as <out>/<scene>.pfm.
"""

import argparse
import os
import sys

import drlf
from drlf import batch


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("root", help="folder searched for HCI scenes (folders with parameters.cfg)")
    p.add_argument("-o", "--out", default="hci-depth", help="folder for the disparity maps")
    p.add_argument("--workers", type=int, default=2, help="Dask worker processes (0: no Dask)")
    p.add_argument("--planes", type=int, default=64, help="planes of the sweep")
    p.add_argument("--cache-dir", default="drlf-caches", help="where the caches go")
    args = p.parse_args()

    scenes = batch.find_light_fields(args.root, marker="parameters.cfg")
    if not scenes:
        sys.exit(f"{args.root}: no HCI scene (no folder with parameters.cfg)")
    planes = args.planes

    def depth(lf):
        return lf.depth(planes=planes)["disparity"]

    if args.workers > 0:
        with batch.local_client(workers=args.workers) as client:
            maps = batch.map(depth, scenes, client=client, cache_dir=args.cache_dir)
    else:
        maps = batch.map(depth, scenes, cache_dir=args.cache_dir, threads=0)

    os.makedirs(args.out, exist_ok=True)
    print(f"{'scene':24} {'BadPix(0.07) %':>15} {'MSE*100':>9}")
    for scene, disparity in zip(scenes, maps):
        name = os.path.basename(os.path.normpath(scene))
        drlf.write_image(os.path.join(args.out, name + ".pfm"), disparity, overwrite=True)
        gt = os.path.join(scene, "gt_disp_lowres.pfm")
        if os.path.exists(gt):
            e = drlf.evaluate_disparity(disparity, drlf.read_image(gt))
            print(f"{name:24} {e['bad_pixel_percent']:15.2f} {e['mse_x100']:9.3f}")
        else:
            print(f"{name:24} {'(no ground truth)':>15}")


if __name__ == "__main__":
    main()
