#!/usr/bin/env bash
# `make demo`: the whole campaign on the default scene: the DEM simple shear (compaction included),
# the 12 unit cells over strain, their pore measures and LBM permeabilities, the upscaling, the
# Kozeny-Carman fit, the REV, the block solve, the cross-checks with OpenVDB / CGAL / OpenFOAM, the
# speed-against-accuracy studies and the report. Cached and resumable: run it again after a kill and
# it continues. Outputs in demo-out/; the report is demo-out/report/index.html.
set -euo pipefail
build=${1:-build}
out=${DEMO_OUT:-demo-out}
start=$(date +%s)
trap 'rm -f "$out.json.tmp"' EXIT
"$build/bin/shearperm" reproduce scenes/default.toml -o "$out" > "$out.json.tmp"
mv "$out.json.tmp" "$out/results_summary.json"
echo "demo: campaign finished in $(( $(date +%s) - start )) s; report: $(realpath "$out/report/index.html")" >&2
echo "$(realpath "$out/report/index.html")"
