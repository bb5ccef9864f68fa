#!/usr/bin/env bash
# The force loop's contact kernels side by side on one packing: for each round, bench_shear runs
# PACKING (a compacted RUN/packing.csv, tiled NX NY NZ times) for STEPS steps with each kernel
# (scalar and the vector kernel at every level this CPU runs) at 1 and 2 threads, the kernels
# alternated so that the machine's drift hits all alike; prints medians in ms per step and each
# kernel's speed-up over the scalar one (the median of the rounds' ratios). BASE=OTHER_BUILD adds
# that build's bench_shear with its own default kernel to each round (as "baseline"), and the
# speed-ups are then over it (e.g. the code before the vector kernel: git worktree add DIR f422a6e).
# usage: [BASE=BUILD0] ROUNDS=5 STEPS=300 THREADS="1 2" bash bench/kernel_ab.sh BUILD PACKING.csv [NX NY NZ]
set -euo pipefail
[[ $# -ge 2 ]] || { echo "usage: bash bench/kernel_ab.sh BUILD PACKING.csv [NX NY NZ]" >&2; exit 2; }
build=$1 packing=$2
tiles=("${3:-1}" "${4:-1}" "${5:-1}")
rounds=${ROUNDS:-5} steps=${STEPS:-300} threads=${THREADS:-1 2}
[[ -x "$build/bin/bench_shear" ]] || { echo "$build/bin/bench_shear: missing; build it first (cmake --build $build)" >&2; exit 2; }
[[ -f "$packing" ]] || { echo "$packing: missing; give a compacted RUN/packing.csv of shearperm shear" >&2; exit 2; }
log=$(mktemp)
trap 'rm -f "$log"' EXIT
base=${BASE:-}
for round in $(seq "$rounds"); do
  if [[ -n $base ]]; then
    for t in $threads; do
      echo "round $round, baseline $base, $t thread(s)" >&2
      OMP_NUM_THREADS=$t "$base/bin/bench_shear" "$packing" "${tiles[@]}" "$steps" | sed "s/^{/{\"round\": $round, /; s/, \"kernel\": \"[^\"]*\"//; s/}$/, \"kernel\": \"baseline\"}/" >> "$log"
    done
  fi
  for kernel in scalar vector-sse2 vector-avx2 vector-avx512; do
    for t in $threads; do
      echo "round $round, $kernel, $t thread(s)" >&2
      OMP_NUM_THREADS=$t "$build/bin/bench_shear" "$packing" "${tiles[@]}" "$steps" "$kernel" | sed "s/^{/{\"round\": $round, /" >> "$log"
    done
  done
done
/usr/bin/python3 - "$log" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
ref = "baseline" if any(r["kernel"] == "baseline" for r in rows) else "scalar"
# a level this CPU lacks runs as the best below it: keep the first name that ran each kernel
kernels = list(dict.fromkeys(r["kernel"] for r in rows))
threads = sorted({r["threads"] for r in rows})
by = {}
for r in rows:
    by.setdefault((r["kernel"], r["threads"], r["round"]), []).append(r["seconds_per_step"])
print(f"{rows[0]['grains']} grains, {len({r['round'] for r in rows})} rounds, ms per step (medians); speed-up: median over rounds of {ref} / kernel")
print("| kernel | " + " | ".join(f"{t} thread(s)" for t in threads) + " | " + " | ".join(f"speed-up at {t}" for t in threads) + " |")
print("|---|" + "---|" * (2 * len(threads)))
for k in kernels:
    ms = [statistics.median(1e3 * s for (kk, tt, _), v in by.items() if kk == k and tt == t for s in v) for t in threads]
    ups = []
    for t in threads:
        ratios = [min(by[(ref, t, rd)]) / min(v) for (kk, tt, rd), v in by.items() if kk == k and tt == t and (ref, t, rd) in by]
        ups.append(statistics.median(ratios))
    print(f"| {k} | " + " | ".join(f"{m:.2f}" for m in ms) + " | " + " | ".join(f"{u:.2f}x" for u in ups) + " |")
PY
