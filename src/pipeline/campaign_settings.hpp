#pragma once
// The [campaign] section of a shear scene: what `shearperm reproduce` measures on the shear run
// (the paper's Sects. 3.2-3.3). Every default lives here (docs/formats.md lists them).
#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/calibrate.hpp"

namespace shearperm::pipeline {

struct CampaignSettings {
  std::vector<double> strains{0.0, 0.02, 0.04, 0.06, 0.08, 0.10, 0.12};  // snapshots the cells are cut from
  double voxel = 0.1e-3;            // m; the paper's is 0.05e-3 (8x the voxels, ~2x the LBM steps)
  std::vector<int> axes{1, 0};      // LBM flow axes: y (normal to the band), x (parallel)
  std::string collision = "trt";    // "trt" or "bgk"
  double tau = 1.0;
  std::string boundary = "pressure";  // "pressure" (the paper's) or "periodic"
  double tolerance = 1e-6;          // relative change of k between LBM checks
  long max_steps = 200000;
  int refine = 16;                  // Q1 elements per cell edge in x and y (one through z) of the band block
  std::string kc_space = "linear";  // Kozeny-Carman least squares of k ("linear") or ln k ("log")
  int jobs = 0;                     // concurrent single-threaded solves; 0: one per core
  std::vector<double> rev_strains;  // REV curves at these strains (among `strains`); empty: first, middle, last
  int rev_points = 8;               // sub-cubes per REV curve
  bool block = true;                // direct LBM solve of the whole band block at block_strains along block_axes
  std::vector<double> block_strains;  // among `strains`; the scene's default: the last strain
  std::vector<int> block_axes;        // among `axes`; the scene's default: the first axis
  std::vector<std::string> crosschecks{"openvdb", "cgal", "openfoam"};  // external codes on a subset of cells
  // m, [along x, along z]: the 12 cells moved together from the paper's placement (Table 1: the
  // band's most-rotated grain, the host row below it), to measure what the placement alone changes;
  // the assembly is periodic in x and z, so any offset cuts whole cells
  std::vector<double> cell_offset{0.0, 0.0};
  // the whole specimen between the platens at the last strain, solved directly along x and y beside
  // the FEM of the grid of cells covering it and the layer models (stages/specimen.cpp)
  bool specimen = false;
  double specimen_voxel = 0;        // m; 0: the campaign voxel
  double specimen_tau = 0.6;        // the specimen's pressure settles as c_s² k / (ν φ): a small ν settles it far sooner
  long specimen_max_steps = 400000;
  CalibrateSettings calibrate;      // the calibrate stage's studies (calibrate, calibrate_* keys)
};

/// Reads [campaign] from `scene` with `--set campaign.key=value` overrides; a scene without the
/// section gets the defaults. Throws InputError (file, line, what to do) for an unknown key, a
/// value out of range, or a strain that is not a snapshot of the shear run (a multiple of
/// shear.snapshot_every up to shear.strain).
CampaignSettings load_campaign_settings(const std::filesystem::path& scene, const std::vector<std::string>& overrides);

/// The scene as the shear run sees it (overrides applied, [campaign] left out), as canonical TOML
/// text: the shear stage's fingerprint, so that campaign settings never rerun the shear.
std::string shear_scene_text(const std::filesystem::path& scene, const std::vector<std::string>& overrides);

}  // namespace shearperm::pipeline
