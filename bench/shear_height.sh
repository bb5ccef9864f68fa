#!/usr/bin/env bash
# bench/shear_height.sh BUILD [HEIGHTS_MM] [SEEDS] [OUT]
#
# The residual state's stress fluctuations against the sample's height: the default scene's box
# (20 x H x 8 mm) at each height of HEIGHTS_MM ("15 30 60" by default) and each seed of SEEDS
# ("1 2 3"), compacted and sheared to 20% at one thread with the scene's impedance servo
# and RUN/profile_history.csv every 100 steps. scripts/shear_waves.py measures each run over 10-20%
# strain; the table (docs/validation.md, "What holds sigma_yy's last few per cent") goes to stdout.
# OUT: bench-out/shear_height. Resumable: a finished run (summary.json) is kept. Per seed on one core
# of the 2-core development machine: ~2 min at 15 mm, ~4 at 30 mm, ~9 at 60 mm.
set -euo pipefail
build=$(cd "${1:?usage: $0 BUILD [HEIGHTS_MM] [SEEDS] [OUT]}" && pwd)
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
heights=${2:-15 30 60}
seeds=${3:-1 2 3}
out=${4:-$repo/bench-out/shear_height}
bin=$build/bin/shearperm
scene=$repo/scenes/default.toml

for h in $heights; do
  for s in $seeds; do
    run=$out/h${h}mm/seed_$s
    [[ -f $run/summary.json ]] && continue
    rm -rf "$run" && mkdir -p "$run"
    size="packing.size=[20e-3, ${h}e-3, 8e-3]"
    OMP_NUM_THREADS=1 "$bin" shear "$scene" -o "$run" --compaction-only --quiet --set packing.seed="$s" --set "$size" \
      --set run.profile_every=100 > "$run.log" 2>&1
    OMP_NUM_THREADS=1 "$bin" shear "$scene" -o "$run" --resume --quiet --set packing.seed="$s" --set "$size" \
      --set run.profile_every=100 >> "$run.log" 2>&1
  done
done

/usr/bin/python3 - "$out" "$repo/scripts/shear_waves.py" "$heights" "$seeds" <<'PY'
import json, pathlib, statistics as st, subprocess, sys
out, script, heights, seeds = pathlib.Path(sys.argv[1]), sys.argv[2], sys.argv[3].split(), sys.argv[4].split()
cols = ["H mm", "sigma_yy std/mean", "|sigma_xy| std/mean", "stress ratio std/mean", "corr(sigma_yy, |sigma_xy|)",
        "sigma_yy std not following sigma_xy", "platen std/mean", "band centre/H", "peak deg", "residual deg"]
print("| seed | " + " | ".join(cols) + " |")
print("|" + "---|" * (len(cols) + 1))
for h in heights:
    rows = []
    for s in seeds:
        run = out / f"h{h}mm" / f"seed_{s}"
        d = json.loads(subprocess.run(["/usr/bin/python3", script, str(run)], capture_output=True, text=True, check=True).stdout)
        m = json.loads((run / "summary.json").read_text())
        hist, g = d["history"], m["strength"]
        r = [float(h), hist["sigma_yy"]["std_over_mean"], hist["abs_sigma_xy"]["std_over_mean"], hist["stress_ratio"]["std_over_mean"],
             hist["sigma_yy_follows_sigma_xy"]["correlation"], hist["sigma_yy_follows_sigma_xy"]["unexplained_std_over_mean"],
             hist["platen_sigma_yy"]["std_over_mean"], m["band"].get("centre_height_fraction", float("nan")),
             g["peak_friction_angle_deg"], g["residual_friction_angle_deg"]]
        rows.append(r)
        print(f"| {s} | " + " | ".join(f"{v:.3g}" for v in r) + " |")
    if len(rows) > 1:
        print("| mean ± sd | " + " | ".join(f"{st.mean(c):.3g} ± {st.stdev(c):.2g}" for c in zip(*rows)) + " |")
PY
