#!/usr/bin/env bash
# bench/cell_placement.sh BUILD ENS [OFFSETS] [SEEDS] [SCENE]
#
# The cell-placement column of the attribution table (docs/validation.md, "Attribution of the
# misses"): the seed ensemble ENS (`shearperm reproduce SCENE --seeds ... -o ENS`) again with its 12
# unit cells moved together along the band (x) and across the depth (z), on the very same sheared
# grains: each seed's ENS/seed_N/shear/ is copied into ENS_offset_DX_DZ/seed_N/ and adopted (the
# shear is not rerun), and only the cells are cut, measured and solved again.
# OFFSETS: "DX,DZ ..." in m (default "0,4e-3 10e-3,0 10e-3,4e-3": on the default scene's 20 x 8 mm
# cross-section, z + 4 mm is the other half of the depth, x + 10 mm the other half of the length);
# SEEDS: "1 2 3 4 5". The calibrate studies and the external cross-checks are left out (no headline
# number comes from them). Resumable: rerun the same command. ~2.5 min per seed and offset on two
# cores at 0.1 mm.
# Then: /usr/bin/python3 bench/attribution.py ENS --cause "cells at x+10 mm=ENS_offset_10e-3_0" ...
set -euo pipefail
build=$(cd "${1:?usage: $0 BUILD ENS [OFFSETS] [SEEDS] [SCENE]}" && pwd)
ens=${2:?usage: $0 BUILD ENS [OFFSETS] [SEEDS] [SCENE]}
offsets=${3:-0,4e-3 10e-3,0 10e-3,4e-3}
seeds=${4:-1 2 3 4 5}
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
scene=${5:-$repo/scenes/default.toml}
for off in $offsets; do
  dx=${off%,*} dz=${off#*,}
  out=${ens}_offset_${dx}_${dz}
  for s in $seeds; do
    [[ -f $ens/seed_$s/shear/summary.json ]] || { echo "$ens/seed_$s/shear: no finished shear; run the ensemble first" >&2; exit 2; }
    if [[ ! -d $out/seed_$s/shear ]]; then
      mkdir -p "$out/seed_$s"
      cp -r "$ens/seed_$s/shear" "$out/seed_$s/shear.tmp" && mv "$out/seed_$s/shear.tmp" "$out/seed_$s/shear"
    fi
  done
  "$build/bin/shearperm" --quiet reproduce "$scene" -o "$out" --seeds "$(echo $seeds | tr ' ' ',')" \
    --set "campaign.cell_offset=[$dx, $dz]" --set campaign.calibrate=false --set 'campaign.crosschecks=[]' > "$out.json"
done
