#!/usr/bin/env bash
# Voxel-stage benchmark, side by side in one run (issue: Mvoxel/s of seedfill, raster, OpenVDB and
# morph beside scikit-image's euler_number and label on the same images), with 1 and 2 threads.
# Inputs: a 4 mm cell at 0.05 mm (80³, ~100 grains of D50 = 1 mm) and a 12 x 12 x 4 mm block
# (240 x 240 x 80), DEM-like periodic packings from `shearperm sample-packing` (fixed seeds).
# Prints a Markdown table (medians of 5 repetitions) and leaves the raw JSON in bench-out/.
set -euo pipefail
build=${1:-build}
out=bench-out
mkdir -p "$out"
bin="$build/bin/shearperm"
"$bin" sample-packing --cell 0,0,0,4e-3,4e-3,4e-3 --porosity 0.36 --seed 4 -o "$out/cell.csv" >/dev/null
"$bin" sample-packing --cell 0,0,0,12e-3,12e-3,4e-3 --porosity 0.36 --seed 4 -o "$out/block.csv" >/dev/null
"$bin" voxelize "$out/cell.csv" --voxel 5e-5 --method raster -o "$out/cell.mhd" >/dev/null
"$bin" voxelize "$out/block.csv" --voxel 5e-5 --method raster -o "$out/block.mhd" >/dev/null
for t in 1 2; do
  OMP_NUM_THREADS=$t "$build/bin/bench_voxel" --case=cell,"$out/cell.csv",5e-5 --case=block,"$out/block.csv",5e-5 \
    --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
    --benchmark_out="$out/voxel_t$t.json" --benchmark_out_format=json >&2
done
/usr/bin/python3 "$(dirname "$0")/voxel_table.py" "$out"
