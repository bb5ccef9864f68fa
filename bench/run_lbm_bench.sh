#!/usr/bin/env bash
# LBM benchmark (issue 3), side by side in one run: STREAM triad and the D3Q19 TRT update (double, float)
# on an 80³ DEM-like cell and a 240 x 240 x 80 block at 0.05 mm, with 1 and 2 threads, medians of 5.
# Prints MFLUPS and the fraction of the bandwidth roofline. Inputs are made by the voxel benchmark's
# generator (same seeds); raw JSON in bench-out/.
set -euo pipefail
build=${1:-build}
out=bench-out
mkdir -p "$out"
bin="$build/bin/shearperm"
[[ -f "$out/cell.mhd" ]] || { "$bin" sample-packing --cell 0,0,0,4e-3,4e-3,4e-3 --porosity 0.36 --seed 4 -o "$out/cell.csv" >/dev/null;
  "$bin" voxelize "$out/cell.csv" --voxel 5e-5 --method raster -o "$out/cell.mhd" >/dev/null; }
[[ -f "$out/block.mhd" ]] || { "$bin" sample-packing --cell 0,0,0,12e-3,12e-3,4e-3 --porosity 0.36 --seed 4 -o "$out/block.csv" >/dev/null;
  "$bin" voxelize "$out/block.csv" --voxel 5e-5 --method raster -o "$out/block.mhd" >/dev/null; }
for t in 1 2; do
  OMP_NUM_THREADS=$t "$build/bin/bench_lbm" --case=cell,"$out/cell.mhd" --case=block,"$out/block.mhd" \
    --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
    --benchmark_out="$out/lbm_t$t.json" --benchmark_out_format=json >&2
done
/usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
floor_bytes = {"double": 19 * 2 * 8, "float": 19 * 2 * 4}  # populations read and written once
scheme_bytes = {p: b + 19 * 4 / 2 for p, b in floor_bytes.items()}  # + the indices of every other (odd) step
print("| threads | STREAM triad GB/s | image | fluid nodes | precision | MFLUPS (TRT) | floor MFLUPS | of floor | GB/s moved | of triad |")
print("|---|---|---|---|---|---|---|---|---|---|")
for t in (1, 2):
    rows = {b["run_name"].replace("/real_time", ""): b for b in json.load(open(f"{out}/lbm_t{t}.json"))["benchmarks"]
            if b.get("aggregate_name") == "median"}
    bw = rows["stream_triad"]["GB_per_s"]
    for case in ("cell", "block"):
        for prec in ("double", "float"):
            r = rows[f"lbm/trt_{prec}/{case}"]
            roof = bw * 1e9 / floor_bytes[prec] / 1e6
            moved = r['MFLUPS'] * 1e6 * scheme_bytes[prec] / 1e9
            print(f"| {t} | {bw:.1f} | {case} | {r['fluid_nodes']:.0f} | {prec} | {r['MFLUPS']:.1f} | {roof:.1f} | {r['MFLUPS'] / roof:.0%} |"
                  f" {moved:.1f} | {moved / bw:.0%} |")
print("\nFloor: 19 populations read and written once per fluid-node update (304 B double, 152 B float) at the"
      " triad bandwidth. The in-place (AA) scheme moves 342 B / 190 B on average (19 4-byte neighbour"
      " indices on odd steps); 'GB/s moved' counts those. Medians of 5.")
PY
