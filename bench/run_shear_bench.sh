#!/usr/bin/env bash
# Shear test benchmark (issue 5): the wall time of scenes/default.toml end to end (compaction,
# settling, shear to 20%, micro stage), its per-step cost, and the paper scene's projected time from
# a short run on a paper-sized dense assembly (the default scene's compacted packing tiled 2 x 2 x 2:
# ~115,000 grains; the paper has 129,000). Per-step costs at 1 and 2 threads side by side in one run.
# Writes bench-out/shear/ (the default run) and bench-out/shear.json; prints a table.
# SKIP_DEFAULT=1 reuses an existing bench-out/shear/summary.json.
set -euo pipefail
build=${1:-build}
steps=${STEPS:-300}
out=bench-out
bin="$build/bin/shearperm"
mkdir -p "$out"
if [[ "${SKIP_DEFAULT:-0}" != 1 || ! -f "$out/shear/summary.json" ]]; then
  rm -rf "$out/shear"
  "$bin" --quiet shear scenes/default.toml -o "$out/shear" > /dev/null
fi
for t in 1 2; do
  OMP_NUM_THREADS=$t "$build/bin/bench_shear" "$out/shear/packing.csv" 1 1 1 "$steps" > "$out/shear_default_t$t.json"
  OMP_NUM_THREADS=$t "$build/bin/bench_shear" "$out/shear/packing.csv" 2 2 2 "$steps" > "$out/shear_paper_t$t.json"
done
/usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
s = json.load(open(f"{out}/shear/summary.json"))
d = {t: json.load(open(f"{out}/shear_default_t{t}.json")) for t in (1, 2)}
p = {t: json.load(open(f"{out}/shear_paper_t{t}.json")) for t in (1, 2)}
# paper scene: the same compaction steps as the default (the cell shrinks by the same strain at the
# same capped rate), settling, and 20% strain at I = 1e-3 with its own dt
comp_steps = s["compaction"]["steps"]
shear_steps = 0.2 / (p[1]["shear_rate"] * p[1]["dt"])
rows = []
print(f"default scene ({s['grains']} grains, {s['threads']} threads): {s['wall_s']:.0f} s end to end "
      f"(compaction {s['compaction']['wall_s']:.0f} s, shear {s['shear_loop_s']:.0f} s over {s['shear_steps']} steps, "
      f"{1e3 * s['seconds_per_step']:.2f} ms/step including history rows and snapshots)")
print(f"{'assembly':>28} {'grains':>8} {'ms/step 1 thr':>14} {'ms/step 2 thr':>14} {'speed-up':>9}")
for name, r in (("default (bench_shear)", d), ("paper-sized, tiled 2x2x2", p)):
    print(f"{name:>28} {r[1]['grains']:>8} {1e3 * r[1]['seconds_per_step']:>14.2f} {1e3 * r[2]['seconds_per_step']:>14.2f} "
          f"{r[1]['seconds_per_step'] / r[2]['seconds_per_step']:>9.2f}")
proj = {t: (comp_steps + shear_steps) * p[t]["seconds_per_step"] for t in (1, 2)}
print(f"paper scene projected: {comp_steps} compaction + {shear_steps:.0f} shear steps -> {proj[1] / 3600:.1f} h (1 thread), "
      f"{proj[2] / 3600:.1f} h (2 threads); scaled to 129,000 grains: {proj[2] * 129000 / p[2]['grains'] / 3600:.1f} h (2 threads)")
json.dump({"default": {k: s[k] for k in ("grains", "wall_s", "shear_loop_s", "shear_steps", "seconds_per_step", "threads")},
           "bench_default": d, "bench_paper_sized": p, "projected_paper_s": proj,
           "projected_paper_129k_s_2thr": proj[2] * 129000 / p[2]["grains"]}, open(f"{out}/shear.json", "w"), indent=1)
PY
