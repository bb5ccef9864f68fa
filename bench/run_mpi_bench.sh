#!/usr/bin/env bash
# MPI LBM scaling on this machine, side by side in one run (medians of REPEATS, default 3):
# strong scaling of one image over 1 rank x 1 thread, 1 rank x 2 threads and 2 ranks x 1 thread;
# weak scaling (the image doubled along the flow axis on twice the ranks); the halo bytes each
# step sends against the bytes the interior update moves. Fixed step counts (no convergence test,
# no extrapolation), D3Q19 TRT in double, pressure faces along y. Images from the LBM benchmark's
# generator (12 x 12 x 4 mm at 0.05 mm, and 12 x 24 x 4 mm). Raw JSON in bench-out/mpi/; the
# projection to many ranks: bench/mpi_projection.py bench-out/mpi.
set -euo pipefail
build=${1:-build}
repeats=${REPEATS:-3}
steps=${STEPS:-400}
out=bench-out/mpi
mkdir -p "$out"
bin="$build/bin/shearperm"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 OMP_WAIT_POLICY=passive
image() {  # name, y extent
  [[ -f "$out/$1.mhd" ]] || { "$bin" sample-packing --cell 0,0,0,12e-3,$2,4e-3 --porosity 0.36 --seed 4 -o "$out/$1.csv" >/dev/null;
    "$bin" voxelize "$out/$1.csv" --voxel 5e-5 --method raster -o "$out/$1.mhd" >/dev/null; }
}
image block 12e-3
image block2 24e-3
run() {  # image, ranks, threads, repeat
  local cmd=("$bin" --quiet --threads "$3" perm "$out/$1.mhd" --axis y --tol 1e-300 --no-extrapolation --max-steps "$steps" --check-every "$steps")
  [[ $2 -gt 1 ]] && cmd=(mpirun -n "$2" --bind-to core "${cmd[@]}")
  OMP_NUM_THREADS=$3 "${cmd[@]}" > "$out/$1_r$2_t$3_$4.json"
}
for rep in $(seq 1 "$repeats"); do  # interleaved, so that drifts of the machine fall on every case alike
  for img in block block2; do
    run "$img" 1 1 "$rep"; run "$img" 1 2 "$rep"; run "$img" 2 1 "$rep"
  done
done
/usr/bin/python3 - "$out" "$repeats" <<'PY'
import json, statistics, sys
out, repeats = sys.argv[1], int(sys.argv[2])
def med(img, r, t, key):
    return statistics.median(json.load(open(f"{out}/{img}_r{r}_t{t}_{i}.json"))[key] for i in range(1, repeats + 1))
interior = 19 * 2 * 8 + 19 * 4 / 2  # bytes a fluid-node update moves in the AA scheme (double)
print("| image | fluid nodes | ranks x threads | MFLUPS | vs 1 x 1 | halo bytes / step | interior bytes / step | halo / interior |")
print("|---|---|---|---|---|---|---|---|")
for img in ("block", "block2"):
    base = med(img, 1, 1, "mflups")
    nodes = med(img, 1, 1, "fluid_nodes")
    for r, t in ((1, 1), (1, 2), (2, 1)):
        m, halo = med(img, r, t, "mflups"), med(img, r, t, "halo_bytes_per_step")
        print(f"| {img} | {nodes:,.0f} | {r} x {t} | {m:.1f} | {m / base:.2f}x | {halo:,.0f} | {nodes * interior:,.0f} | {halo / (nodes * interior):.2%} |")
w1, w2 = med("block", 1, 1, "wall_s"), med("block2", 2, 1, "wall_s")
steps = json.load(open(f"{out}/block_r1_t1_1.json"))["steps"]
print(f"\nWeak scaling (block on 1 rank, block2 = twice its layers on 2 ranks, 1 thread each): wall {w1:.2f} s -> {w2:.2f} s,"
      f" efficiency {w1 / w2:.0%} (wall includes reading, percolation and set-up). {steps} steps, medians of {repeats}.")
PY
