// The values of the parameters a stage may declare, as canonical text: what a stage's fingerprint
// holds of its settings. Numbers round-trip exactly, so that any change of value is a change
// of text, and the same value always the same text (the shortest that reads back as it).
#include <fmt/format.h>

#include "pipeline/stages/common.hpp"

namespace shearperm::pipeline {

namespace {

std::string number(double v) { return fmt::format("{}", v); }  // the shortest text that reads back as v

std::string numbers(const std::vector<double>& list) {
  std::string t;
  for (double v : list) t += (t.empty() ? "" : ",") + number(v);
  return t;
}

std::string axes(const std::vector<int>& list) {
  std::string t;
  for (int a : list) t += kAxisName[a];
  return t;
}

}  // namespace

std::map<std::string, std::string> campaign_parameters(const CampaignSettings& s, const std::string& scene_text) {
  std::string codes;
  for (const std::string& code : s.crosschecks) codes += (codes.empty() ? "" : ",") + code;
  const CalibrateSettings& k = s.calibrate;
  // campaign.jobs is absent: how many solves run at once changes no result
  return {{"scene", scene_text},
          {"campaign.strains", numbers(s.strains)},
          {"campaign.voxel", number(s.voxel)},
          {"campaign.axes", axes(s.axes)},
          {"campaign.collision", s.collision},
          {"campaign.tau", number(s.tau)},
          {"campaign.boundary", s.boundary},
          {"campaign.tolerance", number(s.tolerance)},
          {"campaign.max_steps", std::to_string(s.max_steps)},
          {"campaign.refine", std::to_string(s.refine)},
          {"campaign.kc_space", s.kc_space},
          {"campaign.rev_strains", numbers(s.rev_strains)},
          {"campaign.rev_points", std::to_string(s.rev_points)},
          {"campaign.block", s.block ? "true" : "false"},
          {"campaign.block_strains", numbers(s.block_strains)},
          {"campaign.block_axes", axes(s.block_axes)},
          {"campaign.crosschecks", codes},
          {"campaign.cell_offset", numbers(s.cell_offset)},
          {"campaign.specimen", s.specimen ? "true" : "false"},
          {"campaign.specimen_voxel", number(s.specimen_voxel)},
          {"campaign.specimen_tau", number(s.specimen_tau)},
          {"campaign.specimen_max_steps", std::to_string(s.specimen_max_steps)},
          {"campaign.calibrate", k.on ? "true" : "false"},
          {"campaign.calibrate_voxels", numbers(k.voxels)},
          {"campaign.calibrate_lbm_size", number(k.lbm_size)},
          {"campaign.calibrate_taus", numbers(k.taus)},
          {"campaign.calibrate_gradients", numbers(k.gradients)},
          {"campaign.calibrate_stability_steps", std::to_string(k.stability_steps)},
          {"campaign.calibrate_safeties", numbers(k.safeties)},
          {"campaign.calibrate_inertial_numbers", numbers(k.inertial_numbers)},
          {"campaign.calibrate_dem_seeds", numbers(std::vector<double>(k.dem_seeds.begin(), k.dem_seeds.end()))},
          {"campaign.calibrate_dem_size", numbers({k.dem_size[0], k.dem_size[1], k.dem_size[2]})},
          {"campaign.calibrate_dem_strain", number(k.dem_strain)}};
}

}  // namespace shearperm::pipeline
