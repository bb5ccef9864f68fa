#!/usr/bin/env bash
# bench/same_shears.sh BUILD ENS OUT "SEEDS" [SCENE] -- [--set campaign.KEY=VALUE ...]
#
# A seed ensemble's campaign again under other campaign settings on the very same sheared grains:
# each ENS/seed_N/shear/ (a finished `shearperm reproduce SCENE --seeds ... -o ENS`) is copied into
# OUT/seed_N/ and adopted (same scene and shear code: the shear is not rerun), then OUT is run as an
# ensemble with the given --set options (campaign.* keys only). The calibrate studies and the
# external cross-checks are left out (no headline number comes from them). Resumable: rerun the
# same command. What a campaign setting alone changes, with its seed scatter, is then
# /usr/bin/python3 bench/attribution.py ENS --same-shears "LABEL=OUT" (paired seed by seed).
# Examples: the voxel column of the attribution (~1 h per seed on two cores at 0.05 mm):
#   bench/same_shears.sh build ENS ENS_voxel0.05 "1 2 3 4 5" -- --set campaign.voxel=0.05e-3
set -euo pipefail
usage="usage: $0 BUILD ENS OUT \"SEEDS\" [SCENE] -- [--set campaign.KEY=VALUE ...]"
build=$(cd "${1:?$usage}" && pwd)
ens=${2:?$usage} out=${3:?$usage} seeds=${4:?$usage}
shift 4
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
scene=$repo/scenes/default.toml
if [[ $# -gt 0 && $1 != -- ]]; then scene=$1; shift; fi
[[ $# -gt 0 && $1 == -- ]] && shift
for s in $seeds; do
  [[ -f $ens/seed_$s/shear/summary.json ]] || { echo "$ens/seed_$s/shear: no finished shear; run the ensemble first" >&2; exit 2; }
  if [[ ! -d $out/seed_$s/shear ]]; then
    mkdir -p "$out/seed_$s"
    cp -r "$ens/seed_$s/shear" "$out/seed_$s/shear.tmp" && mv "$out/seed_$s/shear.tmp" "$out/seed_$s/shear"
  fi
done
"$build/bin/shearperm" --quiet reproduce "$scene" -o "$out" --seeds "$(echo $seeds | tr ' ' ',')" \
  --set campaign.calibrate=false --set 'campaign.crosschecks=[]' "$@" > "$out.json"
