#!/usr/bin/env bash
# bench/cell_placement.sh BUILD ENS [OFFSETS] [SEEDS] [SCENE]
#
# The cell-placement column of the attribution table (docs/validation.md, "Attribution of the
# misses"): the seed ensemble ENS again with its 12 unit cells moved together along the band (x)
# and across the depth (z), on the very same sheared grains (bench/same_shears.sh), into
# ENS_offset_DX_DZ/. OFFSETS: "DX,DZ ..." in m (default "0,4e-3 10e-3,0 10e-3,4e-3": on the default
# scene's 20 x 8 mm cross-section, z + 4 mm is the other half of the depth, x + 10 mm the other half
# of the length); SEEDS: "1 2 3 4 5". Resumable. ~2.5 min per seed and offset on two cores at 0.1 mm.
# Then: /usr/bin/python3 bench/attribution.py ENS --same-shears "cells at z+4 mm=ENS_offset_0_4e-3" ...
set -euo pipefail
usage="usage: $0 BUILD ENS [OFFSETS] [SEEDS] [SCENE]"
build=${1:?$usage} ens=${2:?$usage}
offsets=${3:-0,4e-3 10e-3,0 10e-3,4e-3}
seeds=${4:-1 2 3 4 5}
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
scene=${5:-$repo/scenes/default.toml}
for off in $offsets; do
  dx=${off%,*} dz=${off#*,}
  "$repo/bench/same_shears.sh" "$build" "$ens" "${ens}_offset_${dx}_${dz}" "$seeds" "$scene" -- --set "campaign.cell_offset=[$dx, $dz]"
done
