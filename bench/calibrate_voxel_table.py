#!/usr/bin/python3
"""The voxel column's finest step, over an ensemble: each seed's calibrate study (calibrate.json,
the band cell at the last campaign strain measured at 0.1, 0.05 and 0.025 mm) as seed mean ± sd.

usage: /usr/bin/python3 bench/calibrate_voxel_table.py ENS

ENS is a seed ensemble run with the calibrate stage on (`shearperm reproduce SCENE --seeds 1-5 -o
ENS`, the default). Prints a Markdown table: per voxel the Euler number (26-connected solid),
the voxel S/V and its error against the exact S/V of the cell's spheres, and the LBM k of the cell's
centred 2 mm cube against its 0.025 mm value; then the first-order extrapolation to zero voxel
from the two finest (voxel_limit) beside the exact values.
"""
import json
import pathlib
import statistics
import sys


def mean_sd(values):
    values = [v for v in values if v is not None]
    if not values:
        return "–"
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    return f"{statistics.mean(values):.4g} ± {sd:.2g}"


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    seeds = sorted(pathlib.Path(sys.argv[1]).glob("seed_*/calibrate.json"))
    if not seeds:
        sys.exit(f"{sys.argv[1]}: no seed_*/calibrate.json; run the ensemble with the calibrate stage on")
    studies = [json.loads(p.read_text()) for p in seeds]
    voxels = sorted({r["voxel"] for s in studies for r in s["voxel_measures"]}, reverse=True)
    print(f"{len(studies)} seeds of {sys.argv[1]}")
    print("\n| voxel mm | Euler number | S/V 1/m | S/V against the spheres' exact | LBM k (2 mm cube) against 0.025 mm |")
    print("|---|---|---|---|---|")
    for v in voxels:
        measures = [next((r for r in s["voxel_measures"] if r["voxel"] == v), {}) for s in studies]
        flow = [next((r for r in s["lbm_voxel"] if r["voxel"] == v), {}) for s in studies]
        sv_error = [100 * m["sv_exact_error"] for m in measures if "sv_exact_error" in m]
        k_change = [100 * f["k_change"] for f in flow if "k_change" in f]
        print(f"| {1e3 * v:g} | {mean_sd([m.get('euler_26') for m in measures])} | {mean_sd([m.get('surface_to_pore_volume') for m in measures])} | "
              f"{mean_sd(sv_error)} % | {mean_sd(k_change)} % |")
    extrapolated = [s["voxel_limit"]["extrapolated"] for s in studies]
    exact = [s["voxel_limit"]["exact"] for s in studies]
    print(f"| 0 (extrapolated from the two finest) | {mean_sd([e['euler_26'] for e in extrapolated])} | "
          f"{mean_sd([e['surface_to_pore_volume'] for e in extrapolated])} | {mean_sd([100 * e['sv_against_exact'] for e in extrapolated])} % | |")
    print(f"| exact (the cell's spheres) | | {mean_sd([e['surface_to_pore_volume'] for e in exact])} | | |")


if __name__ == "__main__":
    main()
