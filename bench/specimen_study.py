#!/usr/bin/python3
"""The whole sheared specimen's permeability, solved directly, beside what the paper's method and
the layer models make of the same box (the ground truth of the upscaling; issue: the whole
specimen over MPI ranks).

From one campaign seed (its shear run and its Kozeny-Carman fit) at one strain:
  1. the specimen image: the box between the platens, x and z over the periodic cell, cut to whole
     cells of CELL (the 4 mm of the paper's cells) so that the grid of cells covers exactly the same
     box (a sliver under one voxel is dropped at the x and z period, up to one cell height at the
     top platen);
  2. the direct LBM of that image over RANKS MPI ranks: k_y across the band between pressure faces
     at the platens with x and z wrapping (`--bc pressure --wrap xz`), k_x along the band by a body
     force, x and z wrapping, the platens walls (`--bc periodic --wrap z`);
  3. the paper's method on the whole box: every cell of the grid voxelized and solved along x, y
     and z as the campaign solves its cells (pressure faces, no-slip sides), then the FEM Darcy
     solve of the grid (`shearperm upscale`, no flow through the lateral faces) and the cells'
     arithmetic, geometric and harmonic means;
  4. the layer models: the porosity of slabs one D50 thick (from the image) through the seed's
     Kozeny-Carman fit, in series across the slabs (k_y) and in parallel along them (k_x); the
     same with the cell rows' mean k instead of Kozeny-Carman. k0 is fitted to the grid's cells
     (the same voxel and τ as the direct solves); every solve of the study runs at one τ (--tau).

Every result is a file in OUT; a killed study run again reuses them (the specimen solves resume
from their per-rank checkpoints).

usage: bench/specimen_study.py BINARY SEED_DIR OUT [--strain 0.200] [--voxel 1e-4] [--cell 4e-3]
       [--ranks 2] [--threads 1] [--tol 1e-6]
"""
import argparse
import json
import math
import os
import subprocess
import sys

import numpy as np

p = argparse.ArgumentParser()
p.add_argument("binary")
p.add_argument("seed_dir", help="a campaign's output (or one seed's of an ensemble): shear/, kc.json")
p.add_argument("out")
p.add_argument("--strain", default="0.200")
p.add_argument("--voxel", type=float, default=1e-4)
p.add_argument("--cell", type=float, default=4e-3)
p.add_argument("--ranks", type=int, default=2)
p.add_argument("--threads", type=int, default=1, help="OpenMP threads per rank")
p.add_argument("--tol", type=float, default=1e-6)
p.add_argument("--tau", type=float, default=0.6,
               help="TRT relaxation time of the specimen solves: the pressure diffuses through the pores at c_s² k / (ν φ),"
                    " so a small ν settles a long specimen far sooner; TRT's k does not depend on τ (checked on one cell)")
a = p.parse_args()
os.makedirs(a.out, exist_ok=True)
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMP_NUM_THREADS=str(a.threads))
snapshot = os.path.join(a.seed_dir, "shear", "snapshots", f"strain_{a.strain}.csv")


def header(path):
    meta = {}
    with open(path) as f:
        for line in f:
            if not line.startswith("#"):
                break
            key, _, value = line[1:].partition(":")
            meta[key.strip()] = value.strip()
    return meta


def run_json(cmd, out_json):
    """Runs `cmd` (a shearperm call printing JSON) unless `out_json` exists; returns its JSON."""
    if not os.path.exists(out_json):
        res = subprocess.run(cmd, capture_output=True, text=True, env=env)
        if res.returncode != 0:
            sys.exit(f"specimen_study: {' '.join(cmd)} failed: {res.stderr.strip()[-500:]}")
        tmp = out_json + ".tmp"
        with open(tmp, "w") as f:
            f.write(res.stdout)
        os.replace(tmp, out_json)
    return json.load(open(out_json))


meta = header(snapshot)
box = [float(v) for v in meta["box"].split(",")]
bottom, top = float(meta["bottom_face"]), float(meta["top_face"])
period = (box[3] - box[0], box[5] - box[2])
cells = (int(period[0] / a.cell + 1e-9), int((top - bottom) / a.cell + 1e-9), int(period[1] / a.cell + 1e-9))
size = (cells[0] * a.cell, cells[1] * a.cell, cells[2] * a.cell)
lo = (box[0], bottom, box[2])
cell_voxels = round(a.cell / a.voxel)
spec_box = ",".join(f"{v:.12g}" for v in (lo[0], lo[1], lo[2], lo[0] + size[0], lo[1] + size[1], lo[2] + size[2]))
periodic_cell = ",".join(f"{v:.17g}" for v in box)
print(f"specimen: box {size[0] * 1e3:.1f} x {size[1] * 1e3:.1f} x {size[2] * 1e3:.1f} mm from y = {bottom * 1e3:.3f} mm"
      f" ({top - bottom - size[1]:.2e} m under the top platen left out), {cells[0]} x {cells[1]} x {cells[2]} cells of"
      f" {a.cell * 1e3:g} mm, voxel {a.voxel * 1e3:g} mm", file=sys.stderr)

# 1. the specimen image
image = os.path.join(a.out, "specimen.mhd")
run_json([a.binary, "--quiet", "voxelize", snapshot, "--voxel", repr(a.voxel), "--box", spec_box, "--periodic", "xz",
          "--cell", periodic_cell, "-o", image], os.path.join(a.out, "voxelize.json"))

# 2. the direct solves over the ranks
mpi = ["mpirun", "-n", str(a.ranks), "--bind-to", "core"] if a.ranks > 1 else []
direct = {}
for axis, opts in (("y", ["--bc", "pressure", "--wrap", "xz"]), ("x", ["--bc", "periodic", "--wrap", "z"])):
    ck = os.path.join(a.out, f"specimen_{axis}.ck")
    direct[axis] = run_json(mpi + [a.binary, "--quiet", "--threads", str(a.threads), "perm", image, "--axis", axis, *opts, "--tol", repr(a.tol),
                                   "--tau", repr(a.tau), "--max-steps", "400000", "--checkpoint", ck, "--checkpoint-every", "120", "--resume"],
                            os.path.join(a.out, f"specimen_{axis}.json"))
    print(f"direct k_{axis} = {direct[axis]['k']:.4e} m2 ({direct[axis]['steps']} steps, converged {direct[axis]['converged']},"
          f" {direct[axis]['wall_s']:.0f} s)", file=sys.stderr)

# 3. the grid of cells, the paper's way, and its FEM
grid = os.path.join(a.out, "grid")
os.makedirs(grid, exist_ok=True)
k_cell = np.zeros((cells[2], cells[1], cells[0], 3))
porosity_cell = np.zeros((cells[2], cells[1], cells[0]))
for l in range(cells[2]):
    for j in range(cells[1]):
        for i in range(cells[0]):
            name = f"c{i}_{j}_{l}"
            c0 = (lo[0] + i * a.cell, lo[1] + j * a.cell, lo[2] + l * a.cell)
            cbox = ",".join(f"{v:.12g}" for v in (*c0, c0[0] + a.cell, c0[1] + a.cell, c0[2] + a.cell))
            cimg = os.path.join(grid, name + ".mhd")
            run_json([a.binary, "--quiet", "voxelize", snapshot, "--voxel", repr(a.voxel), "--box", cbox, "--periodic", "xz",
                      "--cell", periodic_cell, "-o", cimg], os.path.join(grid, name + "_voxelize.json"))
            for q, axis in enumerate("xyz"):
                r = run_json([a.binary, "--quiet", "--threads", str(a.ranks * a.threads), "perm", cimg, "--axis", axis, "--tol", repr(a.tol),
                              "--tau", repr(a.tau)], os.path.join(grid, f"{name}_{axis}_tau{a.tau}.json"))
                k_cell[l, j, i, q] = r["k"]
                porosity_cell[l, j, i] = r["porosity"]
# TRT's k against τ on one cell of the grid (the specimen's τ against the campaign's 1)
tau_check = {q: run_json([a.binary, "--quiet", "perm", os.path.join(grid, "c0_0_0.mhd"), "--axis", "y", "--tol", "1e-9", "--tau", repr(t)],
                         os.path.join(grid, f"c0_0_0_y_tau{t}.json"))["k"] for q, t in (("campaign", 1.0), ("specimen", a.tau))}
field = os.path.join(a.out, "grid_field.json")
with open(field, "w") as f:
    json.dump({"cells": list(cells), "cell_size": [a.cell] * 3,
               "k": [list(k_cell[l, j, i]) for l in range(cells[2]) for j in range(cells[1]) for i in range(cells[0])]}, f)
fem = {axis: run_json([a.binary, "--quiet", "upscale", field, "--axis", axis, "--refine", "4"], os.path.join(a.out, f"grid_fem_{axis}.json"))
       for axis in "xy"}

# 4. layer models
n = json.load(open(os.path.join(a.out, "voxelize.json")))["dims"]
raw = np.fromfile(os.path.join(a.out, "specimen.raw"), dtype=np.uint8).reshape(n[2], n[1], n[0])
# porosity in slabs one D50 thick (Kozeny-Carman describes a packing, not a slice through grains)
slab = max(1, round(float(meta.get("d50", "1e-3")) / a.voxel))
pores = (raw == 0).mean(axis=(0, 2))
layer_porosity = np.array([pores[i:i + slab].mean() for i in range(0, len(pores), slab)])
layer_weight = np.array([len(pores[i:i + slab]) for i in range(0, len(pores), slab)], float)
def kozeny_carman(phi, k0):
    return k0 * phi ** 3 / (1 - phi) ** 2


# k0 fitted to the grid's own cells (same voxel and τ as the direct solve), least squares through
# the origin in k as the campaign fits (upscale/kozeny_carman); the seed's campaign fit beside it
x_kc = (porosity_cell ** 3 / (1 - porosity_cell) ** 2).ravel()
k0_grid = {axis: float(np.sum(k_cell[..., "xyz".index(axis)].ravel() * x_kc) / np.sum(x_kc ** 2)) for axis in "xy"}
kc = json.load(open(os.path.join(a.seed_dir, "kc.json")))
k_layer = {axis: kozeny_carman(layer_porosity, k0_grid[axis]) for axis in "xy"}
series_y = layer_weight.sum() / np.sum(layer_weight / k_layer["y"])
parallel_x = float(np.sum(layer_weight * k_layer["x"]) / layer_weight.sum())
row_k = {axis: k_cell[:, :, :, "xyz".index(axis)].mean(axis=(0, 2)) for axis in "xy"}  # per cell row
rows_series_y = len(row_k["y"]) / np.sum(1 / row_k["y"])
rows_parallel_x = float(np.mean(row_k["x"]))

rows = []
for axis, layer, rowmodel, label in (("y", series_y, rows_series_y, "series"), ("x", parallel_x, rows_parallel_x, "parallel")):
    d = direct[axis]["k"]
    f = fem[axis]
    rows.append({"axis": axis, "direct": d, "fem": f["k_fem"], "arithmetic": f["k_arithmetic"], "geometric": f["k_geometric"],
                 "harmonic": f["k_harmonic"], f"layers_kc_{label}": float(layer), f"rows_{label}": float(rowmodel)})
summary = {"strain": float(meta["strain"]), "box": [lo[0], lo[1], lo[2], lo[0] + size[0], lo[1] + size[1], lo[2] + size[2]],
           "cells": cells, "voxel": a.voxel, "ranks": a.ranks, "porosity": float((raw == 0).mean()),
           "direct": {axis: {k: direct[axis][k] for k in ("k", "steps", "converged", "fluid_nodes", "wall_s", "mflups", "ranks")} for axis in "xy"},
           "kc_k0_grid": k0_grid, "kc_k0_campaign": {axis: kc[axis]["k0"] for axis in "xy"}, "rows": rows, "tau": a.tau,
           "tau_check": {"cell": "c0_0_0", "axis": "y", "k_tau_1": tau_check["campaign"], "k_tau_specimen": tau_check["specimen"]}}
with open(os.path.join(a.out, "specimen_summary.json"), "w") as f:
    json.dump(summary, f, indent=1)

darcy = 9.869233e-13
print("| axis | direct LBM (darcy) | FEM of the cell grid | arithmetic | geometric | harmonic | layers, Kozeny-Carman | cell rows |")
print("|---|---|---|---|---|---|---|---|")
for r in rows:
    d = r["direct"]
    model = [v for k, v in r.items() if k.startswith("layers_")][0]
    rowm = [v for k, v in r.items() if k.startswith("rows_")][0]
    cellfmt = lambda v: f"{v / darcy:,.0f} ({v / d:.3f})"
    print(f"| {r['axis']} | {d / darcy:,.0f} | {cellfmt(r['fem'])} | {cellfmt(r['arithmetic'])} | {cellfmt(r['geometric'])} |"
          f" {cellfmt(r['harmonic'])} | {cellfmt(model)} | {cellfmt(rowm)} |")
print(f"\n(in parentheses: over the direct LBM) specimen porosity {summary['porosity']:.4f}; strain {summary['strain']:.3f};"
      f" direct solves over {a.ranks} ranks: y {direct['y']['steps']} steps {direct['y']['wall_s']:.0f} s,"
      f" x {direct['x']['steps']} steps {direct['x']['wall_s']:.0f} s at τ = {a.tau}; one cell's k at τ = {a.tau} over τ = 1:"
      f" {tau_check['specimen'] / tau_check['campaign'] - 1:+.1e}")
