#!/usr/bin/env bash
# OpenFOAM vs LBM (issue 6): time to a converged k on the same 80³ DEM-like cell (0.05 mm), side by
# side in one run, both judged by the same rule: the flux (OpenFOAM: outlet flux; LBM: mean velocity)
# changes by less than 1e-5 (relative) over 100 iterations / steps. LBM: TRT, tau = 1, --bc pressure,
# 1 and 2 threads, and once without the mode extrapolation; each k against the LBM converged to
# 1e-10; OpenFOAM: simpleFoam (SIMPLEC, GAMG), one process. JSON in bench-out/foam/.
set -euo pipefail
build=${1:-build}
out=bench-out
bin="$build/bin/shearperm"
mkdir -p "$out/foam"
[[ -f "$out/cell.mhd" ]] || { echo "run bench/run_lbm_bench.sh first (it makes the 80³ cell)" >&2; exit 1; }
for t in 1 2; do
  echo "LBM, $t thread(s)" >&2
  OMP_NUM_THREADS=$t "$bin" perm "$out/cell.mhd" --axis x --collision trt --tau 1 --bc pressure --tol 1e-5 --check-every 100 --quiet \
    > "$out/foam/lbm_t$t.json"
done
echo "LBM without the mode extrapolation, 1 thread" >&2
OMP_NUM_THREADS=1 "$bin" perm "$out/cell.mhd" --axis x --collision trt --tau 1 --bc pressure --tol 1e-5 --check-every 100 --quiet \
  --no-extrapolation > "$out/foam/lbm_plain_t1.json"
echo "LBM converged to 1e-10 (the reference k), 2 threads" >&2
OMP_NUM_THREADS=2 "$bin" perm "$out/cell.mhd" --axis x --collision trt --tau 1 --bc pressure --tol 1e-10 --check-every 100 --quiet \
  --max-steps 100000 > "$out/foam/lbm_reference.json"
echo "OpenFOAM" >&2
"$bin" foam "$out/cell.mhd" --axis x --tol 1e-5 --window 100 -o "$out/foam/case" > "$out/foam/openfoam.json"
/usr/bin/python3 - "$out/foam" <<'PY'
import json, sys
d = sys.argv[1]
a1, a2, p1, ref, f = (json.load(open(f"{d}/{n}.json")) for n in ("lbm_t1", "lbm_t2", "lbm_plain_t1", "lbm_reference", "openfoam"))
print("| solver | threads | cells / fluid nodes | iterations / steps | k (m²) | k / k(LBM, 1e-10) - 1 | wall s | OpenFOAM time / this |")
print("|---|---|---|---|---|---|---|---|")
for name, t, r, count, its in (("LBM (TRT)", 1, a1, a1["fluid_nodes"], a1["steps"]), ("LBM (TRT)", 2, a2, a2["fluid_nodes"], a2["steps"]),
                               ("LBM (TRT), no extrapolation", 1, p1, p1["fluid_nodes"], p1["steps"]),
                               ("OpenFOAM simpleFoam", 1, f, f["cells"], f["iterations"])):
    print(f"| {name} | {t} | {count} | {its} | {r['k']:.4e} | {r['k'] / ref['k'] - 1:+.1e} | {r['wall_s']:.1f} | {f['wall_s'] / r['wall_s']:.1f}x |")
print(f"\nLBM/OpenFOAM k - 1 = {a1['k'] / f['k'] - 1:+.2%}; the reference LBM run took {ref['steps']} steps")
PY
