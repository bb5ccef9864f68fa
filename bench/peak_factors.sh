#!/usr/bin/env bash
# bench/peak_factors.sh BUILD [SEEDS] [OUT]
#
# What moves the peak: one packing of the default scene per seed (SEEDS, "1 2 3" by default),
# compacted once at one thread, sheared to 5% strain at one thread with the scene's settings and
# with each factor below changed alone; the table (docs/validation.md, "What sets the peak strain")
# of the peak strain and angle, mean ± sd over the seeds and the mean paired change against the
# scene's settings, goes to stdout. OUT: bench-out/peak_factors. Resumable: a finished run
# (summary.json) is kept, a packing with packing.csv is reused. ~3 minutes a shear and ~4 a
# compaction on one core of the 2-core development machine.
set -euo pipefail
build=$(cd "${1:?usage: $0 BUILD [SEEDS] [OUT]}" && pwd)
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seeds=${2:-1 2 3}
out=${3:-$repo/bench-out/peak_factors}
bin=$build/bin/shearperm
scene=$repo/scenes/default.toml
# name|--set arguments (the scene's own settings first)
factors=(
  "scene|"
  "damping 0.04|material.damping=0.04"
  "damping 0.36|material.damping=0.36"
  "platen 1 D50|shear.platen_thickness=1e-3"
  "platen 4 D50|shear.platen_thickness=4e-3"
)

for s in $seeds; do
  pack=$out/seed_$s/packing
  if [[ ! -f $pack/packing.csv ]]; then
    mkdir -p "$pack"
    OMP_NUM_THREADS=1 "$bin" shear "$scene" -o "$pack" --compaction-only --resume --quiet --set packing.seed="$s" > "$pack.log" 2>&1
  fi
  for k in "${!factors[@]}"; do
    run=$out/seed_$s/factor_$k
    [[ -f $run/summary.json ]] && continue
    rm -rf "$run" && mkdir -p "$run"
    cp "$pack"/{compaction.json,packing.csv,scene.json,sparse.csv} "$run"/
    args=(--set packing.seed="$s" --set shear.strain=0.05)
    set=${factors[$k]#*|}
    [[ -n $set ]] && args+=(--set "$set")
    OMP_NUM_THREADS=1 "$bin" shear "$scene" -o "$run" --resume --quiet "${args[@]}" > "$run.log" 2>&1
  done
done

names=$(printf '%s\n' "${factors[@]}" | cut -d'|' -f1 | paste -sd'|')
/usr/bin/python3 - "$out" "$names" $seeds <<'PY'
import json, pathlib, statistics as st, sys
out, names, seeds = pathlib.Path(sys.argv[1]), sys.argv[2].split("|"), sys.argv[3:]
def measures(k, s):
    g = json.loads((out / f"seed_{s}" / f"factor_{k}" / "summary.json").read_text())["strength"]
    return [100 * g["peak_strain"], g["peak_friction_angle_deg"]]
base = [measures(0, s) for s in seeds]
print("| factor | peak strain % (per seed) | peak strain % | paired change | peak φ ° | paired change |")
print("|---|---|---|---|---|---|")
for k, name in enumerate(names):
    rows = [measures(k, s) for s in seeds]
    cols = list(zip(*rows))
    ch = [[r[i] - b[i] for r, b in zip(rows, base)] for i in range(2)]
    sd = lambda c: st.stdev(c) if len(c) > 1 else float("nan")
    print(f"| {name} | " + ", ".join(f"{v:.2f}" for v in cols[0]) +
          f" | {st.mean(cols[0]):.2f} ± {sd(cols[0]):.2f} | {st.mean(ch[0]):+.2f} | {st.mean(cols[1]):.2f} ± {sd(cols[1]):.2f} | {st.mean(ch[1]):+.2f} |")
PY
