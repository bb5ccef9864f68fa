#include "pipeline/campaign_settings.hpp"

#include <algorithm>
#include <set>
#include <cmath>
#include <sstream>

#include "dem/scene_toml.hpp"
#include "dem/shear_scene.hpp"

namespace shearperm::pipeline {
namespace {

using dem::scene_toml::Reader;

std::vector<double> number_list(const Reader& rd, const toml::table& t, const std::string& key, std::vector<double> fallback) {
  const toml::node* n = t.get(key);
  if (!n) return fallback;
  const toml::array* a = n->as_array();
  if (!a || a->empty()) rd.fail(*n, "'" + key + "' must be a non-empty array of numbers");
  std::vector<double> out;
  for (const toml::node& e : *a) {
    const auto v = e.value<double>();
    if (!v || !std::isfinite(*v)) rd.fail(*n, "'" + key + "' must hold finite numbers");
    out.push_back(*v);
  }
  return out;
}

std::vector<int> axis_list(const Reader& rd, const toml::table& t, const std::string& key, std::vector<int> fallback) {
  const toml::node* n = t.get(key);
  if (!n) return fallback;
  const toml::array* a = n->as_array();
  if (!a || a->empty() || a->size() > 3) rd.fail(*n, "'" + key + "' must be an array of \"x\", \"y\", \"z\"", "the paper's: axes = [\"y\", \"x\"]");
  std::vector<int> out;
  for (const toml::node& e : *a) {
    const auto v = e.value<std::string>();
    if (!v || v->size() != 1 || (*v)[0] < 'x' || (*v)[0] > 'z') rd.fail(*n, "'" + key + "' must hold \"x\", \"y\" or \"z\"");
    out.push_back((*v)[0] - 'x');
  }
  return out;
}

void check_strains(const Reader& rd, const toml::table& root, const toml::table& t, const std::vector<double>& strains) {
  const toml::table* shear = root.get_as<toml::table>("shear");
  const double every = shear && shear->get("snapshot_every") ? shear->get("snapshot_every")->value<double>().value_or(0.02) : 0.02;
  const double final_strain = shear && shear->get("strain") ? shear->get("strain")->value<double>().value_or(0.2) : 0.2;
  const toml::node& where = t.get("strains") ? *t.get("strains") : static_cast<const toml::node&>(t);
  for (double s : strains) {
    const double k = s / every;
    if (s < 0 || std::abs(k - std::round(k)) > 1e-6 || s > final_strain + 1e-9)
      rd.fail(where, "campaign strain " + std::to_string(s) + " is not a snapshot of the shear run",
              "use multiples of shear.snapshot_every (" + std::to_string(every) + ") up to shear.strain (" + std::to_string(final_strain) + ")");
  }
}

/// A list of numbers each of which `ok` accepts; `what` says what they must be.
std::vector<double> checked_list(const Reader& rd, const toml::table& t, const std::string& key, std::vector<double> fallback, bool (*ok)(double),
                                 const std::string& what) {
  std::vector<double> v = number_list(rd, t, key, std::move(fallback));
  for (double x : v)
    if (!ok(x)) rd.fail(*t.get(key), "'" + key + "' must hold " + what);
  return v;
}

void read_calibrate(const Reader& rd, const toml::table& t, CampaignSettings& c) {
  CalibrateSettings& k = c.calibrate;
  k.on = rd.flag(t, "calibrate").value_or(k.on);
  k.voxels = checked_list(rd, t, "calibrate_voxels", k.voxels, [](double x) { return x > 0; }, "positive voxel edges (m)");
  if (k.on && std::none_of(k.voxels.begin(), k.voxels.end(), [&](double x) { return std::abs(x / c.voxel - 1) < 1e-9; }))
    rd.fail(t.get("calibrate_voxels") ? *t.get("calibrate_voxels") : static_cast<const toml::node&>(t), "the campaign voxel is not among calibrate_voxels",
            "add campaign.voxel to calibrate_voxels: the charts must show the setting the campaign used");
  k.lbm_size = rd.number(t, "calibrate_lbm_size").value_or(k.lbm_size);
  if (!(k.lbm_size > 0)) rd.fail(*t.get("calibrate_lbm_size"), "'calibrate_lbm_size' must be a positive length (m)");
  k.taus = checked_list(rd, t, "calibrate_taus", k.taus, [](double x) { return x > 0.5; }, "relaxation times above 0.5");
  k.gradients = checked_list(rd, t, "calibrate_gradients", k.gradients, [](double x) { return x > 0; }, "positive pressure gradients (lattice units)");
  const double steps = rd.number(t, "calibrate_stability_steps").value_or(static_cast<double>(k.stability_steps));
  if (!(steps >= 1) || steps != std::floor(steps)) rd.fail(*t.get("calibrate_stability_steps"), "'calibrate_stability_steps' must be a whole number >= 1");
  k.stability_steps = static_cast<long>(steps);
  k.safeties = checked_list(rd, t, "calibrate_safeties", k.safeties, [](double x) { return x > 0 && x <= 1; }, "time-step safety factors in (0, 1]");
  k.inertial_numbers = checked_list(rd, t, "calibrate_inertial_numbers", k.inertial_numbers, [](double x) { return x > 0 && x <= 0.1; },
                                    "inertial numbers in (0, 0.1] (quasi-static: <= 1e-3)");
  const std::vector<double> seeds = checked_list(rd, t, "calibrate_dem_seeds", std::vector<double>(k.dem_seeds.begin(), k.dem_seeds.end()),
                                                 [](double x) { return x >= 1 && x == std::floor(x) && x < 2e9; }, "whole-number seeds >= 1");
  if (seeds.empty() || std::set<double>(seeds.begin(), seeds.end()).size() != seeds.size())
    rd.fail(*t.get("calibrate_dem_seeds"), "'calibrate_dem_seeds' must hold one or more different seeds");
  k.dem_seeds.assign(seeds.begin(), seeds.end());
  const std::vector<double> size = checked_list(rd, t, "calibrate_dem_size", {k.dem_size[0], k.dem_size[1], k.dem_size[2]}, [](double x) { return x > 0; },
                                                "three positive lengths (m)");
  if (size.size() != 3) rd.fail(*t.get("calibrate_dem_size"), "'calibrate_dem_size' must hold three lengths x, y, z (m)");
  k.dem_size = {size[0], size[1], size[2]};
  k.dem_strain = rd.number(t, "calibrate_dem_strain").value_or(k.dem_strain);
  if (!(k.dem_strain > 0 && k.dem_strain <= 1)) rd.fail(*t.get("calibrate_dem_strain"), "'calibrate_dem_strain' must be a strain in (0, 1]");
}

}  // namespace

CampaignSettings load_campaign_settings(const std::filesystem::path& scene, const std::vector<std::string>& overrides) {
  const Reader rd{scene.string()};
  const toml::table root = dem::scene_toml::parse_with_overrides(scene, overrides);
  CampaignSettings c;
  const toml::node* node = root.get("campaign");
  const toml::table empty;
  if (node && !node->as_table()) rd.fail(*node, "'campaign' must be a [campaign] table");
  const toml::table& t = node ? *node->as_table() : empty;
  rd.only_keys(t, "campaign", {"strains", "voxel", "axes", "collision", "tau", "boundary", "tolerance", "max_steps", "refine", "kc_space", "jobs", "rev_strains", "rev_points", "block", "block_strains", "block_axes", "crosschecks", "cell_offset",
                               "specimen", "specimen_voxel", "specimen_tau", "specimen_max_steps",
                               "calibrate", "calibrate_voxels", "calibrate_lbm_size", "calibrate_taus", "calibrate_gradients", "calibrate_stability_steps",
                               "calibrate_safeties", "calibrate_inertial_numbers", "calibrate_dem_seeds", "calibrate_dem_size", "calibrate_dem_strain"});
  c.strains = number_list(rd, t, "strains", c.strains);
  check_strains(rd, root, t, c.strains);
  c.voxel = rd.number(t, "voxel").value_or(c.voxel);
  if (!(c.voxel > 0)) rd.fail(*t.get("voxel"), "'voxel' must be a positive length (m)", "the paper's: voxel = 0.05e-3");
  c.axes = axis_list(rd, t, "axes", c.axes);
  c.collision = rd.text(t, "collision").value_or(c.collision);
  if (c.collision != "trt" && c.collision != "bgk") rd.fail(*t.get("collision"), "'collision' must be \"trt\" or \"bgk\"");
  c.tau = rd.number(t, "tau").value_or(c.tau);
  if (!(c.tau > 0.5)) rd.fail(*t.get("tau"), "'tau' must be above 0.5");
  c.boundary = rd.text(t, "boundary").value_or(c.boundary);
  if (c.boundary != "pressure" && c.boundary != "periodic") rd.fail(*t.get("boundary"), "'boundary' must be \"pressure\" or \"periodic\"");
  c.tolerance = rd.number(t, "tolerance").value_or(c.tolerance);
  if (!(c.tolerance > 0)) rd.fail(*t.get("tolerance"), "'tolerance' must be positive");
  const double steps = rd.number(t, "max_steps").value_or(static_cast<double>(c.max_steps));
  if (!(steps >= 1) || steps != std::floor(steps)) rd.fail(*t.get("max_steps"), "'max_steps' must be a whole number >= 1");
  c.max_steps = static_cast<long>(steps);
  const double refine = rd.number(t, "refine").value_or(c.refine);
  if (!(refine >= 1 && refine <= 256) || refine != std::floor(refine)) rd.fail(*t.get("refine"), "'refine' must be a whole number in 1..256");
  c.refine = static_cast<int>(refine);
  c.kc_space = rd.text(t, "kc_space").value_or(c.kc_space);
  if (c.kc_space != "linear" && c.kc_space != "log") rd.fail(*t.get("kc_space"), "'kc_space' must be \"linear\" or \"log\"");
  const double jobs = rd.number(t, "jobs").value_or(0.0);
  if (jobs < 0 || jobs != std::floor(jobs)) rd.fail(*t.get("jobs"), "'jobs' must be a whole number >= 0 (0: one per core)");
  c.jobs = static_cast<int>(jobs);
  c.rev_strains = number_list(rd, t, "rev_strains", {c.strains.front(), c.strains[c.strains.size() / 2], c.strains.back()});
  for (double r : c.rev_strains)
    if (std::none_of(c.strains.begin(), c.strains.end(), [&](double s) { return std::abs(s - r) < 1e-9; }))
      rd.fail(*t.get("rev_strains"), "rev strain " + std::to_string(r) + " is not among the campaign strains", "give rev_strains from 'strains'");
  std::sort(c.rev_strains.begin(), c.rev_strains.end());
  c.rev_strains.erase(std::unique(c.rev_strains.begin(), c.rev_strains.end()), c.rev_strains.end());
  const double points = rd.number(t, "rev_points").value_or(c.rev_points);
  if (!(points >= 1 && points <= 64) || points != std::floor(points)) rd.fail(*t.get("rev_points"), "'rev_points' must be a whole number in 1..64");
  c.rev_points = static_cast<int>(points);
  c.cell_offset = number_list(rd, t, "cell_offset", c.cell_offset);
  if (c.cell_offset.size() != 2) rd.fail(*t.get("cell_offset"), "'cell_offset' must be [dx, dz] in m", "e.g. cell_offset = [2e-3, 0.0]");
  c.block = rd.flag(t, "block").value_or(c.block);
  c.block_strains = number_list(rd, t, "block_strains", {c.strains.back()});
  for (double b : c.block_strains)
    if (std::none_of(c.strains.begin(), c.strains.end(), [&](double s) { return std::abs(s - b) < 1e-9; }))
      rd.fail(*t.get("block_strains"), "block strain " + std::to_string(b) + " is not among the campaign strains", "give block_strains from 'strains'");
  c.block_axes = axis_list(rd, t, "block_axes", {c.axes.front()});
  for (int a : c.block_axes)
    if (std::find(c.axes.begin(), c.axes.end(), a) == c.axes.end())
      rd.fail(*t.get("block_axes"), "block axis is not among the campaign axes", "give block_axes from 'axes' (the FEM upscaling needs the cells' k along it)");
  if (const toml::node* n = t.get("crosschecks")) {
    const toml::array* a = n->as_array();
    if (!a) rd.fail(*n, "'crosschecks' must be an array of \"openvdb\", \"cgal\", \"openfoam\"");
    c.crosschecks.clear();
    for (const toml::node& e : *a) {
      const auto v = e.value<std::string>();
      if (!v || (*v != "openvdb" && *v != "cgal" && *v != "openfoam")) rd.fail(*n, "'crosschecks' must hold \"openvdb\", \"cgal\" or \"openfoam\"", "crosschecks = [] for none");
      c.crosschecks.push_back(*v);
    }
  }
  c.specimen = rd.flag(t, "specimen").value_or(c.specimen);
  c.specimen_voxel = rd.number(t, "specimen_voxel").value_or(c.voxel);
  if (!(c.specimen_voxel > 0)) rd.fail(*t.get("specimen_voxel"), "'specimen_voxel' must be a positive length (m)", "e.g. specimen_voxel = 0.1e-3");
  c.specimen_tau = rd.number(t, "specimen_tau").value_or(c.specimen_tau);
  if (!(c.specimen_tau > 0.5)) rd.fail(*t.get("specimen_tau"), "'specimen_tau' must be above 0.5");
  const double specimen_steps = rd.number(t, "specimen_max_steps").value_or(static_cast<double>(c.specimen_max_steps));
  if (!(specimen_steps >= 1) || specimen_steps != std::floor(specimen_steps))
    rd.fail(*t.get("specimen_max_steps"), "'specimen_max_steps' must be a whole number >= 1");
  c.specimen_max_steps = static_cast<long>(specimen_steps);
  read_calibrate(rd, t, c);
  return c;
}

std::string shear_scene_text(const std::filesystem::path& scene, const std::vector<std::string>& overrides) {
  return dem::shear_scene_text(scene, overrides);  // the shear's own (src/dem), so that src/shear needs no pipeline
}

}  // namespace shearperm::pipeline
