#pragma once
// The campaign's `calibrate` stage: speed against accuracy, and where the methods fail, measured on
// this campaign's own grains (docs/formats.md, calibrate.json). Each study is a list of independent
// jobs (cached by the campaign's ledger like every other stage's), and calibrate.json is assembled
// from their results:
//  voxel_measures  the calibration cell (the middle band cell at the last strain) voxelized at each
//                  `voxels` edge: porosity, Euler number (26-connected pores), surface / pore volume,
//                  each against the finest edge's;
//  lbm_voxel       the centred `lbm_size` cube of that cell at each edge, solved with the campaign's
//                  LBM settings along its first axis: k against the finest edge's, steps, wall time;
//  lbm_stability   the same cube at the campaign voxel, BGK and TRT over `taus` at the campaign's
//                  pressure gradient, and over `gradients` at the campaign's τ: converged, not
//                  converged within `stability_steps`, or diverged (the solver's own Mach/NaN stop),
//                  and the k error against TRT at the campaign's τ and gradient;
//  dem_timestep    short shears (to `dem_strain`) of one `dem_size` box of the scene's grains per
//                  seed of `dem_seeds`, compacted once and sheared at each time-step safety (at the
//                  scene's inertial number): energy-balance error, peak and residual stress ratio,
//                  dilation, wall time; per setting the mean over the seeds, the seeds' scatter, and
//                  its change against the most careful setting (the smallest safety) as the mean of
//                  the seeds' paired changes, within or beyond what chance alone gives (two
//                  standard errors of a difference of two n-seed means, 2 s √(2/n), s that
//                  setting's relative seed scatter);
//  dem_rate        the same packings sheared at each inertial number (at the scene's safety),
//                  against the smallest (the most quasi-static);
//  dem_stability   every (safety, inertial number) run's outcome over the seeds: stable, energy
//                  drift (balance error over 1%), servo did not settle, or blow-up.
// Every list comes with the setting the campaign used and what it costs in accuracy ("choices").
#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "voxel/geometry.hpp"

namespace shearperm::pipeline {

struct CalibrateSettings {
  bool on = true;
  std::vector<double> voxels{0.1e-3, 0.05e-3, 0.025e-3};  // m, voxel edges of the geometry and LBM studies
  double lbm_size = 2e-3;                                  // m, edge of the centred cube the LBM studies solve
  std::vector<double> taus{0.51, 0.6, 0.8, 1.0, 1.5, 3.0};
  std::vector<double> gradients{1e-6, 1e-5, 1e-4, 1e-3, 1e-2};  // lattice units (pressure gradient = body force density)
  long stability_steps = 20000;
  std::vector<double> safeties{0.15, 0.3, 0.45, 0.6, 0.8};
  std::vector<double> inertial_numbers{2.5e-4, 5e-4, 1e-3, 2e-3};
  std::vector<int> dem_seeds{1, 2, 3};  // one compacted packing each, sheared at every setting
  std::array<double, 3> dem_size{6e-3, 12e-3, 6e-3};  // m, the packing box of the short shears
  double dem_strain = 0.04;
};

/// The campaign's LBM settings the studies start from (CampaignSettings' own).
struct CalibrateLbm {
  std::string collision = "trt", boundary = "pressure";
  double tau = 1.0, gradient = 1e-5, tolerance = 1e-6, voxel = 0.1e-3;
  long max_steps = 200000;
  int axis = 1;
};

struct CalibrateInputs {
  CalibrateSettings settings;
  CalibrateLbm lbm;
  std::vector<voxel::Sphere> spheres;  // the snapshot of the calibration cell
  voxel::Box cell_box, periodic_cell;  // the cell, and the snapshot's periodic box (x and z periodic)
  double scene_safety = 0.3;           // the shear run's step over the Rayleigh step
  double scene_inertial_number = 1e-3; // the shear run's
  std::filesystem::path dem_dir;       // the short shears' run folders go here
  std::filesystem::path scene;         // the shear scene and its overrides: a short shear already in
  std::vector<std::string> overrides;  // dem_dir of the same scene is adopted, not rerun
};

struct CalibrateJob {
  std::string key;  // result file name
  double work = 0;  // estimated seconds of one core (progress bar only)
  std::function<nlohmann::json()> run;
};

/// The jobs of every study the settings ask for.
std::vector<CalibrateJob> calibrate_jobs(const CalibrateInputs& in);

/// calibrate.json from the jobs' results (`result_of(key)`).
nlohmann::json calibrate_summary(const CalibrateInputs& in, const std::function<nlohmann::json(const std::string& key)>& result_of);

}  // namespace shearperm::pipeline
