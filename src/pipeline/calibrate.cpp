#include "pipeline/calibrate.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/csv_table.hpp"
#include "lbm/permeability.hpp"
#include "pipeline/campaign_settings.hpp"
#include "shear/experiment.hpp"
#include "shear/run_dir.hpp"
#include "pipeline/stage_ledger.hpp"
#include "voxel/morphology.hpp"
#include "voxel/voxelize.hpp"

namespace shearperm::pipeline {
namespace {

namespace fs = std::filesystem;

std::string mm(double m) { return fmt::format("{:g}", m * 1e3); }
std::string geometry_key(double dx) { return "geometry_" + mm(dx) + "mm"; }
std::string lbm_voxel_key(double dx) { return "lbm_voxel_" + mm(dx) + "mm"; }
std::string tau_key(const std::string& collision, double tau) { return fmt::format("lbm_{}_tau{:g}", collision, tau); }
std::string gradient_key(const std::string& collision, double g) { return fmt::format("lbm_{}_gradient{:g}", collision, g); }
std::string dem_key(double safety) { return fmt::format("dem_safety{:g}", safety); }

double finest(const std::vector<double>& voxels) { return *std::min_element(voxels.begin(), voxels.end()); }

voxel::Box centred_cube(const voxel::Box& b, double edge) {
  voxel::Box c;
  for (int a = 0; a < 3; ++a) {
    const double mid = 0.5 * (b.lo[a] + b.hi[a]), half = 0.5 * std::min(edge, b.hi[a] - b.lo[a]);
    c.lo[a] = mid - half, c.hi[a] = mid + half;
  }
  return c;
}

voxel::Image image_of(const CalibrateInputs& in, const voxel::Box& box, double dx) {
  voxel::VoxelizeSpec spec;
  spec.box = box, spec.dx = dx, spec.periodic = {true, false, true}, spec.cell = in.periodic_cell;
  return voxel::voxelize(in.spheres, spec);
}

/// One LBM solve of `image`; a solver stop (divergence, Mach, density) is a result, not an error.
nlohmann::json solve(const voxel::Image& image, const CalibrateLbm& lbm, const std::string& collision, double tau, double gradient, long max_steps) {
  lbm::PermeabilityRequest r;
  r.n = image.grid.n, r.solid = image.data, r.dx = image.grid.dx, r.axis = lbm.axis;
  r.collision = collision == "bgk" ? lbm::Collision::bgk : lbm::Collision::trt, r.tau = tau, r.gradient = gradient;
  r.boundary = lbm.boundary == "periodic" ? lbm::Boundary::periodic : lbm::Boundary::pressure;
  r.tolerance = lbm.tolerance, r.max_steps = max_steps;
  nlohmann::json out = {{"collision", collision}, {"tau", tau}, {"gradient", gradient}, {"voxel", image.grid.dx}, {"voxels", image.data.size()}};
  try {
    const lbm::PermeabilityResult p = lbm::compute_permeability(r);
    out.update({{"status", p.converged ? "converged" : "not converged"}, {"k", p.k}, {"steps", p.steps}, {"wall_s", p.wall_s}, {"max_mach", p.max_mach},
                {"percolating", p.percolating}, {"fluid_nodes", p.fluid_nodes}});
  } catch (const std::runtime_error& e) {
    out.update({{"status", "diverged"}, {"reason", e.what()}});
  }
  return out;
}

/// The short shear's measures from its own files (history.csv, summary.json); a run the World
/// stopped is a blow-up with its message.
nlohmann::json dem_measures(const fs::path& run, double safety) {
  std::ifstream in(shear::RunDir(run).summary());
  const nlohmann::json s = nlohmann::json::parse(in);
  const CsvTable h = read_csv_table(shear::RunDir(run).history());
  const auto &strain = h.column("strain"), &ratio = h.column("stress_ratio"), &balance = h.column("energy_balance"), &work = h.column("external_work");
  // the balance's largest excursion over the run, relative to the work the platen put in by its end
  double drift = 0, work_in = 0, residual = 0;
  int tail = 0;
  for (std::size_t i = 0; i < h.rows(); ++i) {
    drift = std::max(drift, std::abs(balance[i])), work_in = std::max(work_in, std::abs(work[i]));
    if (strain[i] >= 0.75 * strain.back()) residual += ratio[i], ++tail;
  }
  const double error = work_in > 0 ? drift / work_in : 0.0;
  const nlohmann::json& st = s.at("strength");
  return {{"safety", safety},
          {"dt", s.at("dt")},
          {"status", error > 0.01 ? "energy drift" : "stable"},
          {"energy_error", error},
          {"peak_ratio", st.at("peak_stress_ratio")},
          {"peak_strain", st.at("peak_strain")},
          {"residual_ratio", tail ? residual / tail : 0.0},
          {"dilation", st.at("final_volumetric_strain")},
          {"grains", s.at("grains")},
          {"steps", s.at("compaction").at("steps").get<long>() + s.at("shear_steps").get<long>()},
          {"wall_s", s.at("wall_s")}};
}

/// A finished short shear of this very scene (the LBM settings changed, not the DEM's).
bool same_run(const CalibrateInputs& in, const fs::path& run, const std::vector<std::string>& extra) {
  std::ifstream f(shear::RunDir(run).summary());
  if (!f) return false;
  const nlohmann::json s = nlohmann::json::parse(f, nullptr, false);
  std::vector<std::string> all = in.overrides;
  all.insert(all.end(), extra.begin(), extra.end());
  return s.is_object() && fs::exists(shear::RunDir(run).history()) && s.value("scene_fingerprint", "") == fingerprint_of(shear_scene_text(in.scene, all));
}

double relative(double value, double reference) { return reference != 0 ? value / reference - 1 : 0.0; }

}  // namespace

std::vector<CalibrateJob> calibrate_jobs(const CalibrateInputs& in) {
  const CalibrateSettings& s = in.settings;
  std::vector<CalibrateJob> jobs;
  if (!s.on) return jobs;
  const double cell_edge = in.cell_box.hi[0] - in.cell_box.lo[0];
  for (double dx : s.voxels) {
    const double voxels = std::pow(cell_edge / dx, 3), cube_voxels = std::pow(std::min(s.lbm_size, cell_edge) / dx, 3);
    jobs.push_back({geometry_key(dx), 5e-8 * voxels, [&in, dx] { return voxel::to_json(voxel::measure_pore_space(image_of(in, in.cell_box, dx))); }});
    jobs.push_back({lbm_voxel_key(dx), 6.5e-5 * cube_voxels * (in.lbm.voxel / dx), [&in, dx] {
                      return solve(image_of(in, centred_cube(in.cell_box, in.settings.lbm_size), dx), in.lbm, in.lbm.collision, in.lbm.tau, in.lbm.gradient,
                                   in.lbm.max_steps);
                    }});
  }
  const double stability_work = 1e-7 * std::pow(s.lbm_size / in.lbm.voxel, 3) * static_cast<double>(s.stability_steps);
  for (const char* collision : {"bgk", "trt"}) {
    for (double tau : s.taus)
      jobs.push_back({tau_key(collision, tau), stability_work, [&in, collision, tau] {
                        return solve(image_of(in, centred_cube(in.cell_box, in.settings.lbm_size), in.lbm.voxel), in.lbm, collision, tau, in.lbm.gradient,
                                     in.settings.stability_steps);
                      }});
    for (double g : s.gradients)
      jobs.push_back({gradient_key(collision, g), stability_work, [&in, collision, g] {
                        return solve(image_of(in, centred_cube(in.cell_box, in.settings.lbm_size), in.lbm.voxel), in.lbm, collision, in.lbm.tau, g,
                                     in.settings.stability_steps);
                      }});
  }
  for (double safety : s.safeties)
    jobs.push_back({dem_key(safety), 30.0 * 0.3 / safety, [&in, safety] {
                      const fs::path run = in.dem_dir / fmt::format("safety_{:g}", safety);
                      const std::vector<std::string> overrides = {
                          fmt::format("packing.size=[{:.17g}, {:.17g}, {:.17g}]", in.settings.dem_size[0], in.settings.dem_size[1], in.settings.dem_size[2]),
                          fmt::format("shear.strain={:.17g}", in.settings.dem_strain), fmt::format("shear.snapshot_every={:.17g}", in.settings.dem_strain),
                          fmt::format("run.safety={:.17g}", safety)};
                      try {
                        std::vector<std::string> all = in.overrides;
                        all.insert(all.end(), overrides.begin(), overrides.end());
                        if (!same_run(in, run, overrides)) shear::run_experiment({in.scene, all, run, false, true, false});
                      } catch (const std::exception& e) {
                        return nlohmann::json{{"safety", safety}, {"status", "blow-up"}, {"reason", e.what()}};
                      }
                      return dem_measures(run, safety);
                    }});
  return jobs;
}

namespace {

nlohmann::json voxel_rows(const CalibrateInputs& in, const std::function<nlohmann::json(const std::string&)>& result_of) {
  const nlohmann::json ref = result_of(geometry_key(finest(in.settings.voxels)));
  const double p0 = ref.at("porosity"), e0 = ref.at("euler_26"), sv0 = ref.at("surface_to_pore_volume");
  nlohmann::json rows = nlohmann::json::array();
  for (double dx : in.settings.voxels) {
    const nlohmann::json g = result_of(geometry_key(dx));
    rows.push_back({{"voxel", dx}, {"porosity", g.at("porosity")}, {"euler_26", g.at("euler_26")}, {"surface_to_pore_volume", g.at("surface_to_pore_volume")},
                    {"porosity_error", relative(g.at("porosity"), p0)}, {"euler_error", relative(g.at("euler_26"), e0)},
                    {"sv_error", relative(g.at("surface_to_pore_volume"), sv0)}});
  }
  return rows;
}

nlohmann::json lbm_voxel_rows(const CalibrateInputs& in, const std::function<nlohmann::json(const std::string&)>& result_of) {
  const nlohmann::json ref = result_of(lbm_voxel_key(finest(in.settings.voxels)));
  const double k0 = ref.value("k", 0.0);
  nlohmann::json rows = nlohmann::json::array();
  for (double dx : in.settings.voxels) {
    nlohmann::json r = result_of(lbm_voxel_key(dx));
    r["k_change"] = relative(r.value("k", 0.0), k0);
    r["cube_edge"] = in.settings.lbm_size;
    rows.push_back(r);
  }
  return rows;
}

nlohmann::json lbm_stability_rows(const CalibrateInputs& in, const std::function<nlohmann::json(const std::string&)>& result_of) {
  // the reference: the campaign's own solve of the same cube at the campaign voxel (lbm_voxel's row)
  const nlohmann::json ref = result_of(lbm_voxel_key(in.lbm.voxel));
  const double k0 = ref.value("k", 0.0);
  nlohmann::json rows = nlohmann::json::array();
  for (const char* collision : {"bgk", "trt"}) {
    for (double tau : in.settings.taus) {
      nlohmann::json r = result_of(tau_key(collision, tau));
      r["sweep"] = "tau";
      if (r.contains("k")) r["k_error"] = relative(r["k"], k0);
      rows.push_back(r);
    }
    for (double g : in.settings.gradients) {
      nlohmann::json r = result_of(gradient_key(collision, g));
      r["sweep"] = "gradient";
      if (r.contains("k")) r["k_error"] = relative(r["k"], k0);
      rows.push_back(r);
    }
  }
  return rows;
}

nlohmann::json dem_rows(const CalibrateInputs& in, const std::function<nlohmann::json(const std::string&)>& result_of) {
  nlohmann::json rows = nlohmann::json::array();
  for (double safety : in.settings.safeties) rows.push_back(result_of(dem_key(safety)));
  // changes against the smallest step that ran stably
  const auto ref = std::find_if(rows.begin(), rows.end(), [](const nlohmann::json& r) { return r.value("status", "") == "stable"; });
  if (ref == rows.end()) return rows;
  const nlohmann::json base = *ref;
  for (nlohmann::json& r : rows) {
    if (!r.contains("peak_ratio")) continue;
    double worst = 0;
    for (const char* key : {"peak_ratio", "residual_ratio", "dilation"}) {
      const double change = relative(r[key], base[key]);
      r[std::string(key) + "_change"] = change;
      worst = std::max(worst, std::abs(change));
    }
    r["largest_change"] = worst;
    r["within_1pct"] = worst <= 0.01;
  }
  return rows;
}

/// The τ range over which each collision's k stays within 1% of the campaign's own solve, and what
/// failed: a run "converged" by the k-change test at a small τ may have stopped early (its flow
/// develops over ~L²/ν steps), which the error column then shows.
std::string lbm_stability_choice(const CalibrateInputs& in, const nlohmann::json& rows) {
  std::string text = fmt::format("The campaign runs {} at τ = {:g} and a pressure gradient of {:g} (lattice units); errors are against its own solve of the cube.",
                                 in.lbm.collision == "trt" ? "TRT" : "BGK", in.lbm.tau, in.lbm.gradient);
  for (const char* collision : {"trt", "bgk"}) {
    std::vector<double> within;
    for (const auto& r : rows)
      if (r.value("collision", "") == collision && r.value("sweep", "") == "tau" && r.value("status", "") != "diverged" && r.contains("k_error") &&
          std::abs(r["k_error"].get<double>()) <= 0.01)
        within.push_back(r.value("tau", 0.0));
    const std::string name = std::string(collision) == "trt" ? "TRT" : "BGK";
    if (within.empty())
      text += fmt::format(" {}: no τ within 1%.", name);
    else
      text += fmt::format(" {}: within 1% for τ from {:g} to {:g}.", name, *std::min_element(within.begin(), within.end()), *std::max_element(within.begin(), within.end()));
    for (const auto& r : rows)
      if (r.value("collision", "") == collision && r.value("status", "") == "diverged")
        text += fmt::format(" {} stopped at τ = {:g}, gradient {:g}.", name, r.value("tau", 0.0), r.value("gradient", 0.0));
  }
  return text;
}

/// The campaign's step against the short shears: the scatter between steps, the energy balance,
/// and the runs that stopped.
std::string dem_timestep_choice(const CalibrateInputs& in, const nlohmann::json& rows) {
  std::string text = fmt::format("The campaign's shear ran at safety {:.2g} (Δt over the Rayleigh step of the smallest grain).", in.scene_safety);
  double largest_within = 0, reference = 0, worst = 0, energy_low = 1e300, energy_high = 0;
  for (const auto& r : rows) {
    if (r.value("status", "") == "blow-up") {
      text += fmt::format(" Safety {:g} stopped: {}.", r.value("safety", 0.0), r.value("reason", std::string("?")));
      continue;
    }
    if (r.contains("largest_change") && r["largest_change"].get<double>() == 0 && reference == 0) reference = r.value("safety", 0.0);
    if (r.value("within_1pct", false)) largest_within = std::max(largest_within, r.value("safety", 0.0));
    worst = std::max(worst, r.value("largest_change", 0.0));
    energy_low = std::min(energy_low, r.value("energy_error", 0.0)), energy_high = std::max(energy_high, r.value("energy_error", 0.0));
  }
  if (reference > 0)
    text += fmt::format(" Against safety {:g}, the largest change of peak or residual stress ratio or dilation is {:.1f}%{}; the energy balance closes to "
                        "{:.1e}-{:.1e} of the work put in.",
                        reference, 100 * worst,
                        largest_within > reference ? fmt::format(" (the largest safety within 1%: {:g})", largest_within)
                                                   : std::string(" (no larger safety within 1%: a shear's trajectory is chaotic, and another step is another run)"),
                        energy_low, energy_high);
  return text;
}

/// What the campaign used from each study, and what that costs in accuracy.
nlohmann::json choices(const CalibrateInputs& in, const nlohmann::json& out) {
  nlohmann::json c = nlohmann::json::object();
  const auto at_voxel = [&](const nlohmann::json& rows, double dx) -> nlohmann::json {
    for (const auto& r : rows)
      if (std::abs(r.value("voxel", 0.0) / dx - 1) < 1e-9) return r;
    return nlohmann::json::object();
  };
  const double f = finest(in.settings.voxels);
  const nlohmann::json g = at_voxel(out["voxel_measures"], in.lbm.voxel), l = at_voxel(out["lbm_voxel"], in.lbm.voxel), l0 = at_voxel(out["lbm_voxel"], f);
  if (!g.empty())
    c["voxel_measures"] = fmt::format("The campaign voxel is {} mm: against {} mm its porosity is {:+.2f}%, its Euler number {:+.1f}% and its S/V {:+.1f}% off "
                                      "(the discretisation error of the cells' pore measures).",
                                      mm(in.lbm.voxel), mm(f), 100 * g.value("porosity_error", 0.0), 100 * g.value("euler_error", 0.0), 100 * g.value("sv_error", 0.0));
  if (!l.empty() && !l0.empty() && l0.value("wall_s", 0.0) > 0)
    c["lbm_voxel"] = fmt::format("The campaign voxel is {} mm: its k is {:+.1f}% off the {} mm k of the same {} mm cube, at {:.0f}x less wall time ({:.2g} s "
                                 "against {:.3g} s at one thread): the discretisation error of the cells' k.",
                                 mm(in.lbm.voxel), 100 * l.value("k_change", 0.0), mm(f), mm(in.settings.lbm_size), l0.value("wall_s", 0.0) / std::max(l.value("wall_s", 1e-9), 1e-9),
                                 l.value("wall_s", 0.0), l0.value("wall_s", 0.0));
  c["lbm_stability"] = lbm_stability_choice(in, out["lbm_stability"]);
  c["dem_timestep"] = dem_timestep_choice(in, out["dem_timestep"]);
  return c;
}

}  // namespace

nlohmann::json calibrate_summary(const CalibrateInputs& in, const std::function<nlohmann::json(const std::string& key)>& result_of) {
  nlohmann::json out = nlohmann::json::object();
  if (!in.settings.on) return out;
  out["cell"] = {{"box", {in.cell_box.lo[0], in.cell_box.lo[1], in.cell_box.lo[2], in.cell_box.hi[0], in.cell_box.hi[1], in.cell_box.hi[2]}},
                 {"lbm_cube_edge", in.settings.lbm_size}, {"axis", std::string(1, static_cast<char>('x' + in.lbm.axis))}};
  out["campaign"] = {{"voxel", in.lbm.voxel}, {"collision", in.lbm.collision}, {"tau", in.lbm.tau}, {"gradient", in.lbm.gradient}, {"safety", in.scene_safety}};
  out["voxel_measures"] = voxel_rows(in, result_of);
  out["lbm_voxel"] = lbm_voxel_rows(in, result_of);
  out["lbm_stability"] = lbm_stability_rows(in, result_of);
  out["dem_timestep"] = dem_rows(in, result_of);
  nlohmann::json stability = nlohmann::json::array();
  for (const auto& r : out["dem_timestep"]) stability.push_back({{"safety", r.value("safety", 0.0)}, {"status", r.value("status", "")}});
  out["dem_stability"] = stability;
  out["choices"] = choices(in, out);
  return out;
}

}  // namespace shearperm::pipeline
