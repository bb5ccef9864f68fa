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

# the table; FIGURE=F.png draws the figure too, EXTRA="LABEL=RUN ..." adds runs of other scenes (e.g.
# the paper scene's shear) as stars
/usr/bin/python3 "$repo/scripts/shear_height_table.py" "$out" --heights "$heights" --seeds "$seeds" \
  ${EXTRA:+--extra $EXTRA} ${FIGURE:+--figure "$FIGURE"}
