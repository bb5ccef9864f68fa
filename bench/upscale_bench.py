"""Benchmark and refinement study of `shearperm upscale` (Q1 FEM Darcy over unit cells).

1. Refinement study on the 4 x 4 x 1 checkerboard of contrast 10 (exact k_eff = √(k1 k2), Keller's
   duality): relative error at 4 ... 64 elements per cell edge (one through the thickness), the
   observed order between levels, and the Richardson (Aitken) extrapolation of the last three.
2. Cost against refinement on a 3 x 3 x 1 log-normal block (k = 2e-12 exp(1.2 N(0,1)), seed 5):
   unknowns, solver, CG iterations, wall time (median of --repeat runs) and peak memory (GNU time's
   maximum resident set size) at refine 8, 16, 32, 64 (in the plane; one element through z).

Usage: /usr/bin/python3 bench/upscale_bench.py BUILD [--repeat 3] [--out bench-out/upscale]
Prints two Markdown tables; writes OUT/upscale_bench.json. One thread (OMP_NUM_THREADS=1)."""
import argparse
import json
import math
import os
import statistics
import subprocess

import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("build")
ap.add_argument("--repeat", type=int, default=3)
ap.add_argument("--out", default="bench-out/upscale")
args = ap.parse_args()
os.makedirs(args.out, exist_ok=True)
binary = os.path.join(args.build, "bin", "shearperm")
env = dict(os.environ, OMP_NUM_THREADS="1")


def upscale(field, refine, axis="x"):
    """One run under GNU time: the JSON and the peak resident set in MiB."""
    res = subprocess.run(["/usr/bin/time", "-f", "%M", binary, "upscale", field, "--axis", axis, "--refine", refine],
                         capture_output=True, text=True, env=env, check=True)
    return json.loads(res.stdout), int(res.stderr.strip().splitlines()[-1]) / 1024


def write_field(name, cells, k):
    path = os.path.join(args.out, name)
    json.dump({"cells": cells, "cell_size": [4e-3, 4e-3, 4e-3], "k": list(map(float, k))}, open(path, "w"))
    return path


k1, k2 = 1e-12, 1e-11
board = write_field("checkerboard.json", [4, 4, 1], [k2 if (i + j) % 2 else k1 for j in range(4) for i in range(4)])
exact = math.sqrt(k1 * k2)
study = []
for n in (4, 8, 16, 32, 64):
    r, mem = upscale(board, f"{n},{n},1")
    study.append({"refine": n, "k_fem": r["k_fem"], "error": r["k_fem"] / exact - 1, "unknowns": r["unknowns"], "wall_s": r["wall_s"]})
print("| elements per cell edge | unknowns | k_fem / √(k1 k2) − 1 | observed order |")
print("|---|---|---|---|")
for i, s in enumerate(study):
    order = "" if i == 0 else f"{math.log2(study[i - 1]['error'] / s['error']):.2f}"
    print(f"| {s['refine']} | {s['unknowns']:,} | {100 * s['error']:+.2f}% | {order} |")
a, b, c = (s["k_fem"] for s in study[-3:])
extrapolated = c - (c - b) ** 2 / ((c - b) - (b - a))
print(f"\nRichardson (Aitken) extrapolation of 16, 32, 64: {100 * (extrapolated / exact - 1):+.3f}%\n")

rng = np.random.default_rng(5)
block = write_field("lognormal_3x3x1.json", [3, 3, 1], 2e-12 * np.exp(1.2 * rng.normal(size=9)))
cost = []
for n in (8, 16, 32, 64):
    runs = [upscale(block, f"{n},{n},1") for _ in range(args.repeat)]
    r = runs[0][0]
    cost.append({"refine": n, "unknowns": r["unknowns"], "solver": r["solver"], "iterations": r["iterations"],
                 "wall_s": statistics.median(x[0]["wall_s"] for x in runs), "peak_mib": max(x[1] for x in runs),
                 "k_fem": r["k_fem"], "flux_mismatch": r["flux_mismatch"]})
print("| refine (x, y; 1 in z) | unknowns | solver | CG iterations | wall s (median) | peak memory MiB | k_fem (m²) | flux mismatch |")
print("|---|---|---|---|---|---|---|---|")
for s in cost:
    print(f"| {s['refine']} | {s['unknowns']:,} | {s['solver']} | {s['iterations']} | {s['wall_s']:.3f} | {s['peak_mib']:.0f} | "
          f"{s['k_fem']:.5e} | {s['flux_mismatch']:.1e} |")
json.dump({"checkerboard": study, "checkerboard_richardson_error": extrapolated / exact - 1, "lognormal_3x3x1": cost},
          open(os.path.join(args.out, "upscale_bench.json"), "w"), indent=1)
