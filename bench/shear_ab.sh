#!/usr/bin/env bash
# Two builds' bench_shear side by side: for each round, each build runs PACKING (a compacted
# RUN/packing.csv, tiled NX NY NZ times) for STEPS steps at 1 and 2 threads, the builds alternated so
# that the machine's drift hits both alike; prints the medians in ms per step and the ratios.
# usage: ROUNDS=5 STEPS=300 bash bench/shear_ab.sh BUILD_BEFORE BUILD_AFTER PACKING.csv [NX NY NZ]
set -euo pipefail
[[ $# -ge 3 ]] || { echo "usage: bash bench/shear_ab.sh BUILD_BEFORE BUILD_AFTER PACKING.csv [NX NY NZ]" >&2; exit 2; }
before=$1 after=$2 packing=$3
tiles=("${4:-1}" "${5:-1}" "${6:-1}")
rounds=${ROUNDS:-5} steps=${STEPS:-300}
for b in "$before" "$after"; do
  [[ -x "$b/bin/bench_shear" ]] || { echo "$b/bin/bench_shear: missing; build it first (cmake --build $b)" >&2; exit 2; }
done
[[ -f "$packing" ]] || { echo "$packing: missing; give a compacted RUN/packing.csv of shearperm shear" >&2; exit 2; }
log=$(mktemp)
trap 'rm -f "$log"' EXIT
for round in $(seq "$rounds"); do
  for which in before after; do
    b=$([[ $which == before ]] && echo "$before" || echo "$after")
    for t in 1 2; do
      echo "round $round, $which, $t thread(s)" >&2
      OMP_NUM_THREADS=$t "$b/bin/bench_shear" "$packing" "${tiles[@]}" "$steps" | sed "s/^{/{\"which\": \"$which\", /" >> "$log"
    done
  done
done
/usr/bin/python3 - "$log" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
ms = {(w, t): statistics.median(1e3 * r["seconds_per_step"] for r in rows if r["which"] == w and r["threads"] == t)
      for w in ("before", "after") for t in (1, 2)}
print(f"{rows[0]['grains']} grains, {len(rows) // 4} rounds, ms per step (medians)")
print("| threads | before | after | before / after |")
print("|---|---|---|---|")
for t in (1, 2):
    print(f"| {t} | {ms['before', t]:.2f} | {ms['after', t]:.2f} | {ms['before', t] / ms['after', t]:.2f}x |")
print(f"1 to 2 threads: before {ms['before', 1] / ms['before', 2]:.2f}x, after {ms['after', 1] / ms['after', 2]:.2f}x")
PY
