#!/usr/bin/python3
"""Method-validation report of a `shearperm reproduce` campaign (the DEM shear + LBM permeability
study of "A multiscale DEM-LBM analysis on permeability evolutions inside a dilatant shear band").

Usage: /usr/bin/python3 report/generate.py OUT [--quiet]

Reads only OUT/'s files:
  required  stages.json        per stage: status, wall time, jobs run and reused ("stages"); layout 2 adds
                               "graph": [{name, inputs, parameters, code, outputs}], drawn as the stage graph
            results.json       headline numbers beside the paper's (value, paper, low, high, within)
            cells.csv          per cell, strain and axis: porosity, Euler numbers, S/V, LBM k (the cells stage)
            upscale.csv        FEM of the band block beside the arithmetic/geometric/harmonic means
            anisotropy.csv     mean k_y/k_x per zone and strain
            block.csv          direct LBM solve of the band block (header only when block = false)
            kc.json            Kozeny-Carman fit per axis
            rev.csv            REV curves: normalized dissipation of growing centred sub-cubes
            crosschecks.json   OpenVDB, CGAL and OpenFOAM cross-checks, or skipped with the reason
            shear/history.csv  the DEM shear history ('# key: value' metadata lines)
            shear/profiles.csv height profiles over the last strain interval
            shear/fabric.csv   contact-normal rose bins (initial, band, host)
            shear/summary.json shear run summary (scene, grains, threads, strength, compaction)
            shear/band.json    the located band (bounds, centre, thickness, fabric)
  optional  cells.json         which cells form the 3 x 3 band block (else all but the host cells)
            shear/scene.json   grain size d50 and settings
            provenance.json    commit, compiler, libraries, machine, threads, date
            calibrate.json     speed against accuracy studies (the calibrate stage; format below)
            fields/*.vti       LBM velocity fields cCC_sSTRAIN_AXIS.vti (VTK ImageData, ASCII, binary or appended)

calibrate.json (written by the calibrate stage; every list present is charted and tabulated, the others read
"not run"; errors and changes are relative, the report shows them in %):
  cell            {box: [x0, y0, z0, x1, y1, z1] m, lbm_cube_edge: m, axis}: the cell the studies cut their cube from
  voxel_measures  [{voxel m, porosity, euler_26, surface_to_pore_volume 1/m, porosity_error, euler_error, sv_error}]:
                  changes against the finest voxel (whose row holds 0)
  lbm_voxel       [{voxel m, k m², k_change (against the finest voxel), steps, wall_s, status, collision, tau,
                  gradient, cube_edge m, voxels, fluid_nodes, max_mach, percolating}]
  lbm_stability   [{sweep: tau | gradient, collision: bgk | trt, tau, gradient, status: converged | not converged |
                  diverged, k, k_error (against the campaign's own solve; both absent when diverged), reason (when
                  diverged), steps, wall_s, max_mach}]
  dem_timestep    [{safety, inertial_number, seeds, status (the worst over the seeds): stable | energy drift | servo
                  did not settle | blow-up, outcomes (text), dt s, energy_error (the largest), peak_ratio,
                  peak_strain, residual_ratio, dilation, servo_error, steps, wall_s (means over the seeds),
                  peak_ratio_std, residual_ratio_std, dilation_std (the seeds' scatter), peak_ratio_change,
                  residual_ratio_change, dilation_change (mean paired change against the reference),
                  peak_ratio_scatter, residual_ratio_scatter, dilation_scatter (the reference's relative
                  scatter s), peak_ratio_bound, residual_ratio_bound, dilation_bound (2 s √(2/n): what chance
                  alone moves a mean of n paired changes by), largest_change, within_scatter (every change
                  within its bound), reference, runs: [the seeds' rows]}]; a row stopped
                  on every seed has no measures, its reason and runs
  dem_rate        the same over the inertial number
  dem_stability   [{safety, inertial_number, status, outcomes}]
  choices         {study: text}: the setting the campaign used and what it costs, written under that study's chart
  campaign        optional {voxel m, tau, gradient, collision, safety, inertial_number}: the campaign's settings, marked in the
                  charts; without it the voxel comes from rev.csv, the safety from shear/summary.json
                  (dt / critical_step), collision, τ and gradient from choices.lbm_stability

provenance.json (written by `shearperm reproduce`): {"commit", "compiler", "libraries": {name: version},
  "machine": {cpu, cores, system}, "threads": {shear, workers}, "date", ...}: every key is shown in the header;
  absent keys read "unknown".

The code is the package shearperm_report/ beside this file (one module per figure in shearperm_report/figures/);
the files and the columns each CSV must hold are declared in shearperm_report/loading.py. A CSV without one of
its columns is refused like a missing file. A NaN or missing value a figure reads is written under that figure,
naming the file and the stage that writes it. The paper's values in the captions come from results.json's
headline entries and shear/summary.json's "paper" objects.

Writes OUT/report/index.html with figNN_*.png (and calib_*.png) beside it. The report is built in a
temporary folder inside OUT/ and renamed into place, so a failed run leaves no half-written report.
Prints the path of index.html on stdout. A missing or unreadable required input, or a CSV without a column
the report reads: one line on stderr naming the file (and the column) and the stage to rerun, exit 2,
nothing written.
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from shearperm_report.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
