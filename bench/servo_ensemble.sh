#!/usr/bin/env bash
# bench/servo_ensemble.sh BUILD [SCENE] [SEEDS] [OUT]
#
# The two servo laws on one packing per seed: each seed's packing of SCENE (default
# scenes/default.toml) is compacted once, then sheared by the impedance and the step_fraction
# servo, one thread each, two runs at a time, with RUN/profile_history.csv on (every 100 steps);
# scripts/shear_waves.py measures each run over 10-20% strain and the table (docs/validation.md,
# "The servo and the sample's compression waves") goes to stdout. SEEDS: "1 2 3" by default; OUT:
# bench-out/servo_ensemble. Resumable: a finished run (summary.json) is kept. The default scene
# takes ~7 minutes a shear and ~2 a compaction on one core of the 2-core development machine.
set -euo pipefail
build=$(cd "${1:?usage: $0 BUILD [SCENE] [SEEDS] [OUT]}" && pwd)
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
scene=${2:-$repo/scenes/default.toml}
seeds=${3:-1 2 3}
out=${4:-$repo/bench-out/servo_ensemble}
bin=$build/bin/shearperm
mkdir -p "$out"

shear() {  # seed law
  local run=$out/seed_$1/$2
  [[ -f $run/summary.json ]] && return 0
  rm -rf "$run" && mkdir -p "$run"
  cp "$out/seed_$1/packing"/{compaction.json,packing.csv,scene.json,sparse.csv} "$run"/
  OMP_NUM_THREADS=1 "$bin" shear "$scene" -o "$run" --resume --quiet --set packing.seed="$1" --set "shear.servo=\"$2\"" \
    --set run.profile_every=100 > "$run.log" 2>&1
}

for s in $seeds; do
  pack=$out/seed_$s/packing
  [[ -f $pack/packing.csv ]] || OMP_NUM_THREADS=2 "$bin" shear "$scene" -o "$pack" --compaction-only --resume --quiet \
    --set packing.seed="$s" > "$pack.log" 2>&1
  shear "$s" impedance & shear "$s" step_fraction & wait
done

/usr/bin/python3 - "$out" $seeds "$repo/scripts/shear_waves.py" <<'PY'
import json, pathlib, statistics as st, subprocess, sys
out, seeds = pathlib.Path(sys.argv[1]), sys.argv[2:-1]
cols = ["sigma_yy std/mean", "platen std/mean", "period ms", "instant bottom-top std", "mean trend", "peak deg", "peak strain", "residual deg", "band centre/H"]
print("| law | seed | " + " | ".join(cols) + " |")
print("|" + "---|" * (len(cols) + 2))
for law in ("step_fraction", "impedance"):
    rows = []
    for s in seeds:
        run = out / f"seed_{s}" / law
        d = json.loads(subprocess.run(["/usr/bin/python3", sys.argv[-1], str(run)], capture_output=True, text=True, check=True).stdout)
        m = json.loads((run / "summary.json").read_text())
        g, p = m["strength"], d["profiles"]
        r = [d["history"]["sigma_yy"]["std_over_mean"], d["history"]["platen_sigma_yy"]["std_over_mean"], 1e3 * p["sample_sigma_yy_period_s"],
             p["instant_bottom_minus_top_std"], p["mean_profile_trend_host"], g["peak_friction_angle_deg"], g["peak_strain"],
             g["residual_friction_angle_deg"], m["band"].get("centre_height_fraction", float("nan"))]
        rows.append(r)
        print(f"| {law} | {s} | " + " | ".join(f"{v:.4g}" for v in r) + " |")
    if len(rows) > 1:
        print(f"| {law} | mean ± sd | " + " | ".join(f"{st.mean(c):.4g} ± {st.stdev(c):.2g}" for c in zip(*rows)) + " |")
PY
