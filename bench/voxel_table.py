#!/usr/bin/python3
"""Reads bench-out/voxel_t{1,2}.json (Google Benchmark) and times scikit-image on the same images
(euler_number with connectivity 1 and 3, and label with connectivity 1: the same work as
morph/euler_label), then prints the README's Markdown table: medians, Mvoxel/s and ratios."""
import json
import os
import statistics
import sys
import time

from skimage.measure import euler_number, label

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "scripts"))
from metaimage import read_pore_mask  # noqa: E402

out = sys.argv[1]


def medians(path):
    rows = {}
    for b in json.load(open(path))["benchmarks"]:
        if b.get("aggregate_name") == "median":
            rows[b["run_name"].replace("/real_time", "")] = b["real_time"] / 1e3  # ms -> s
    return rows


def skimage_seconds(pore, reps=5):
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        euler_number(pore, connectivity=1)
        euler_number(pore, connectivity=3)
        label(pore, connectivity=1)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


t = {n: medians(os.path.join(out, f"voxel_t{n}.json")) for n in (1, 2)}
print("| image | voxels | seedfill | raster (1 / 2 thr) | OpenVDB (1 / 2 thr) | raster / OpenVDB | morph all (1 / 2 thr) "
      "| Euler+label (1 thr) | scikit-image Euler+label | Euler+label / scikit-image | morph all / scikit-image (1 thr) |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for case in ("cell", "block"):
    pore = read_pore_mask(os.path.join(out, f"{case}.mhd"))
    n = pore.size
    mv = lambda s: n / s / 1e6
    sk = skimage_seconds(pore)
    r1, r2 = t[1][f"voxelize/raster/{case}"], t[2][f"voxelize/raster/{case}"]
    o1, o2 = t[1][f"voxelize/openvdb/{case}"], t[2][f"voxelize/openvdb/{case}"]
    m1, m2 = t[1][f"morph/all/{case}"], t[2][f"morph/all/{case}"]
    el = t[1][f"morph/euler_label/{case}"]
    print(f"| {case} {'x'.join(map(str, pore.shape[::-1]))} | {n / 1e6:.2f} M | {mv(t[1][f'voxelize/seedfill/{case}']):.0f} "
          f"| {mv(r1):.0f} / {mv(r2):.0f} | {mv(o1):.1f} / {mv(o2):.1f} | {o1 / r1:.0f}x / {o2 / r2:.0f}x "
          f"| {mv(m1):.0f} / {mv(m2):.0f} | {mv(el):.0f} | {mv(sk):.1f} | {sk / el:.1f}x | {sk / m1:.1f}x |")
print("\nMvoxel/s, medians of 5; seedfill is sequential (the paper's algorithm); 'morph all' adds Crofton "
      "area and percolation to the Euler numbers and labels.")
