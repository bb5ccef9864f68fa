#!/usr/bin/env bash
# Peak memory of `shearperm perm` on two large band blocks at 0.05 mm, in double and in float: the
# 240 x 240 x 80 block of the LBM benchmark (12 x 12 x 4 mm, the paper's band block) and a
# 480 x 480 x 160 one (24 x 24 x 8 mm, 8x the voxels), both from sample-packing at porosity 0.36.
# 200 steps each at one thread per core (the steps do not change the memory; the run is to see it
# hold). Prints fluid nodes, the peak resident memory (/usr/bin/time), bytes per fluid node, the
# solver's own estimate (memory_estimate_bytes) and MFLUPS. Raw JSON in bench-out/memory/.
set -euo pipefail
build=${1:-build}
out=bench-out
bin="$build/bin/shearperm"
mkdir -p "$out/memory"
image() {  # name size_x size_y size_z
  [[ -f "$out/$1.mhd" ]] && return
  "$bin" sample-packing --cell "0,0,0,$2,$3,$4" --porosity 0.36 --seed 4 -o "$out/$1.csv" > /dev/null
  "$bin" voxelize "$out/$1.csv" --voxel 5e-5 --method raster -o "$out/$1.mhd" > /dev/null
}
image block 12e-3 12e-3 4e-3
image block480 24e-3 24e-3 8e-3
for name in block block480; do
  for prec in double float; do
    echo "$name, $prec" >&2
    /usr/bin/time -f '%M' -o "$out/memory/$name.$prec.rss" "$bin" perm "$out/$name.mhd" --axis x --precision "$prec" \
      --max-steps 200 --check-every 100 --tol 1e-300 --quiet > "$out/memory/$name.$prec.json"
  done
done
/usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
print("| image | voxels | fluid nodes | precision | peak memory MiB | bytes per fluid node | estimate MiB | MFLUPS |")
print("|---|---|---|---|---|---|---|---|")
for name in ("block", "block480"):
    for prec in ("double", "float"):
        r = json.load(open(f"{out}/memory/{name}.{prec}.json"))
        rss = int(open(f"{out}/memory/{name}.{prec}.rss").read().split()[-1]) * 1024  # KiB
        voxels = r["fluid_nodes"] / r["percolating_porosity"]
        print(f"| {name} | {voxels / 1e6:.1f} M | {r['fluid_nodes'] / 1e6:.2f} M | {prec} | {rss / 2**20:.0f} | {rss / r['fluid_nodes']:.0f} |"
              f" {r['memory_estimate_bytes'] / 2**20:.0f} | {r['mflups']:.1f} |")
PY
