#!/usr/bin/env bash
# scripts/make_report_fixture.sh BUILD [OUT]
#
# Regenerates the report tests' fixture, tests/report/tiny_campaign/ (report.browser, report.figures): runs
#   OMP_NUM_THREADS=2 BUILD/bin/shearperm reproduce tests/pipeline/tiny.toml -o OUT --quiet
# (OUT defaults to BUILD/report-fixture-campaign; an OUT of an earlier run is resumed, its up-to-date stages
# skipped) and copies exactly the files the fixture holds, listed in FILES below, from OUT into the fixture
# (images, jobs, snapshots and the report itself left out). A file of the list the campaign did not write
# stops the script (exit 1) before the fixture is touched. FIXTURE_DIR=DIR copies into DIR instead (to look
# at a fresh fixture without replacing the committed one). Run from anywhere; paths are the repository's.
#   e.g. scripts/make_report_fixture.sh build && git diff --stat tests/report/tiny_campaign
set -euo pipefail

if [[ $# -lt 1 || $# -gt 2 ]]; then
  echo "usage: $0 BUILD [OUT]   (BUILD: the cmake build folder holding bin/shearperm)" >&2
  exit 2
fi
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$(cd "$1" && pwd)
out=${2:-$build/report-fixture-campaign}
dest=${FIXTURE_DIR:-$repo/tests/report/tiny_campaign}
binary=$build/bin/shearperm
[[ -x $binary ]] || { echo "$binary: not found or not executable (build it first: make build)" >&2; exit 2; }

# the files of the fixture (what report/shearperm_report reads: loading.py REQUIRED and OPTIONAL)
FILES=(
  stages.json results.json provenance.json
  cells.csv cells.json upscale.csv anisotropy.csv block.csv kc.json rev.csv crosschecks.json calibrate.json
  shear/history.csv shear/profiles.csv shear/profile_history.csv shear/fabric.csv shear/summary.json shear/band.json
  shear/scene.json shear/compaction.json
  fields/c01_s0.040_y.vti
  specimen.json specimen_speed_y.csv specimen_speed_x.csv
)

(cd "$repo" && OMP_NUM_THREADS=2 "$binary" reproduce tests/pipeline/tiny.toml -o "$out" --quiet)

missing=()
for f in "${FILES[@]}"; do [[ -f $out/$f ]] || missing+=("$f"); done
if [[ ${#missing[@]} -gt 0 ]]; then
  echo "$out: the campaign wrote no ${missing[*]}; fixture left as it is" >&2
  exit 1
fi

staging=$(mktemp -d "${TMPDIR:-/tmp}/report-fixture.XXXXXX")
trap 'rm -rf "$staging"' EXIT
for f in "${FILES[@]}"; do
  mkdir -p "$staging/$(dirname "$f")"
  cp "$out/$f" "$staging/$f"
done
if [[ -e $dest && ! -f $dest/stages.json && -n $(ls -A "$dest") ]]; then
  echo "$dest: not a campaign fixture (no stages.json) and not empty; not replaced" >&2
  exit 2
fi
rm -rf "$dest"
mkdir -p "$(dirname "$dest")"
cp -r "$staging" "$dest"
echo "$dest: ${#FILES[@]} files from $out"
