#!/usr/bin/env bash
# `make demo`: the main job on the embedded example. For now (voxel stage): voxelize the embedded
# 4 mm DEM-like periodic cell at the paper's 0.05 mm, measure its pore space, and compare the Crofton
# surface area with the exact-geometry references. Outputs in demo-out/.
set -euo pipefail
build=${1:-build}
bin="$build/bin/shearperm"
out=demo-out
mkdir -p "$out"
packing=scenes/example_packing.csv

echo "== voxelize $packing (4 mm periodic cell, 0.05 mm voxels, paper's seed-fill)" >&2
"$bin" voxelize "$packing" --voxel 5e-5 --method seedfill -o "$out/cell.mhd" | tee "$out/voxelize.json"
echo "== morph $out/cell.mhd" >&2
"$bin" morph "$out/cell.mhd" -o "$out/morph.json"
echo "== surface-reference (CGAL mesh + Monte Carlo) over the voxel-centre hull" >&2
"$bin" surface-reference "$packing" --voxel 5e-5 -o "$out/surface_reference.json"

/usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
m = json.load(open(f"{out}/morph.json"))
r = json.load(open(f"{out}/surface_reference.json"))
ref = r["cgal"]["surface_area"] if "cgal" in r else r["monte_carlo"]["surface_area"]
print(f"\nporosity {m['porosity']:.4f} (percolating x/y/z {m['percolating_porosity_x']:.4f}/"
      f"{m['percolating_porosity_y']:.4f}/{m['percolating_porosity_z']:.4f})", file=sys.stderr)
print(f"Euler number (pores) 6-conn {m['euler_6']}, 26-conn {m['euler_26']}", file=sys.stderr)
print(f"surface / pore volume {m['surface_to_pore_volume'] / 1e3:.2f} 1/mm; Crofton area {m['surface_area']:.4e} m² "
      f"= {m['surface_area'] / ref:.4f} x the exact-geometry reference (contact bridging at 20 voxels per D50)", file=sys.stderr)
print(f"written: {out}/cell.mhd (+.raw, open in ParaView/Fiji), {out}/morph.json, {out}/surface_reference.json", file=sys.stderr)
PY
