#include "pipeline/calibrate.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/csv_table.hpp"
#include "lbm/permeability.hpp"
#include "pipeline/campaign_settings.hpp"
#include "shear/experiment.hpp"
#include "shear/run_dir.hpp"
#include "pipeline/stage_ledger.hpp"
#include "voxel/morphology.hpp"
#include "voxel/periodic_images.hpp"
#include "voxel/surface_reference.hpp"
#include "voxel/voxelize.hpp"

namespace shearperm::pipeline {
namespace {

namespace fs = std::filesystem;

std::string mm(double m) { return fmt::format("{:g}", m * 1e3); }
std::string geometry_key(double dx) { return "geometry_" + mm(dx) + "mm"; }
const char* const kExactKey = "geometry_exact";  // the cell's measures from its spheres
std::string lbm_voxel_key(double dx) { return "lbm_voxel_" + mm(dx) + "mm"; }
std::string tau_key(const std::string& collision, double tau) { return fmt::format("lbm_{}_tau{:g}", collision, tau); }
std::string gradient_key(const std::string& collision, double g) { return fmt::format("lbm_{}_gradient{:g}", collision, g); }
/// One short shear of the DEM studies: the seed's packing at one (safety, inertial number).
struct DemPoint {
  int seed = 1;
  double safety = 0, inertial_number = 0;
};
std::string dem_key(const DemPoint& p) { return fmt::format("dem_seed{}_safety{:g}_inertial{:g}", p.seed, p.safety, p.inertial_number); }
bool same_setting(double a, double b) { return std::abs(a / b - 1) < 1e-9; }

/// The study's settings (the safeties at the scene's inertial number, or the inertial numbers at
/// the scene's safety) as points of one seed.
std::vector<DemPoint> sweep_points(const CalibrateInputs& in, const std::string& study, int seed) {
  std::vector<DemPoint> out;
  if (study == "safety")
    for (double x : in.settings.safeties) out.push_back({seed, x, in.scene_inertial_number});
  else
    for (double i : in.settings.inertial_numbers) out.push_back({seed, in.scene_safety, i});
  return out;
}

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

/// The short shear's measures from its own files (history.csv, summary.json).
nlohmann::json dem_measures(const fs::path& run, const DemPoint& p) {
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
  return {{"seed", p.seed},
          {"safety", p.safety},
          {"inertial_number", p.inertial_number},
          {"dt", s.at("dt")},
          {"status", error > 0.01 ? "energy drift" : "stable"},
          {"energy_error", error},
          {"servo_error", st.at("servo_max_error_after_1pct")},
          {"peak_ratio", st.at("peak_stress_ratio")},
          {"peak_strain", st.at("peak_strain")},
          {"residual_ratio", tail ? residual / tail : 0.0},
          {"dilation", st.at("final_volumetric_strain")},
          {"grains", s.at("grains")},
          {"steps", s.at("shear_steps")},
          {"wall_s", s.at("wall_s")}};
}

/// The campaign's shear overrides followed by `extra`.
std::vector<std::string> with_overrides(const CalibrateInputs& in, const std::vector<std::string>& extra) {
  std::vector<std::string> all = in.overrides;
  all.insert(all.end(), extra.begin(), extra.end());
  return all;
}

/// A finished run in `run` of this very scene with `extra` overrides (the LBM settings changed, not the DEM's).
bool same_run(const CalibrateInputs& in, const fs::path& run, const std::vector<std::string>& extra) {
  std::ifstream f(shear::RunDir(run).summary());
  if (!f) return false;
  const nlohmann::json s = nlohmann::json::parse(f, nullptr, false);
  return s.is_object() && fs::exists(shear::RunDir(run).history()) &&
         s.value("scene_fingerprint", "") == fingerprint_of(shear_scene_text(in.scene, with_overrides(in, extra)));
}

fs::path seed_dir(const CalibrateInputs& in, int seed) { return in.dem_dir / fmt::format("seed_{}", seed); }
fs::path packing_dir(const CalibrateInputs& in, int seed) { return seed_dir(in, seed) / "packing"; }

std::vector<std::string> packing_overrides(const CalibrateInputs& in, int seed) {
  const auto& size = in.settings.dem_size;
  return {fmt::format("packing.size=[{:.17g}, {:.17g}, {:.17g}]", size[0], size[1], size[2]), fmt::format("packing.seed={}", seed),
          fmt::format("shear.strain={:.17g}", in.settings.dem_strain), fmt::format("shear.snapshot_every={:.17g}", in.settings.dem_strain)};
}

/// The seed's compacted packing (at the scene's own safety) in packing_dir, made once and reused
/// while its record names the same scene.
void seed_packing(const CalibrateInputs& in, int seed) {
  const fs::path dir = packing_dir(in, seed);
  const std::vector<std::string> overrides = with_overrides(in, packing_overrides(in, seed));
  const std::string key = fingerprint_of(shear_scene_text(in.scene, overrides));
  const fs::path record = dir / "packing_scene.txt";
  std::ifstream old(record);
  std::string recorded;
  if (old >> recorded && recorded == key && fs::exists(shear::RunDir(dir).packing())) return;
  std::error_code ec;
  fs::remove_all(dir, ec);
  shear::run_experiment({in.scene, overrides, dir, false, true, true});
  write_file_atomic(record, [&](std::ostream& os) { os << key << "\n"; });
}

/// One short shear: the seed's packing copied into its own folder, sheared at the point's
/// settings; a stop is a result: "servo did not settle" or "blow-up" with the message.
nlohmann::json dem_run(const CalibrateInputs& in, const DemPoint& p, std::once_flag& packed) {
  const fs::path run = seed_dir(in, p.seed) / fmt::format("safety_{:g}_inertial_{:g}", p.safety, p.inertial_number);
  std::vector<std::string> extra = packing_overrides(in, p.seed);
  extra.insert(extra.end(), {fmt::format("run.safety={:.17g}", p.safety), fmt::format("shear.inertial_number={:.17g}", p.inertial_number)});
  try {
    if (!same_run(in, run, extra)) {
      std::call_once(packed, [&] { seed_packing(in, p.seed); });
      const fs::path packing = packing_dir(in, p.seed);
      std::error_code ec;
      fs::remove_all(run, ec);
      fs::create_directories(run);
      for (const char* name : {"compaction.json", "packing.csv", "scene.json", "sparse.csv"})
        if (fs::exists(packing / name)) fs::copy_file(packing / name, run / name);
      shear::run_experiment({in.scene, with_overrides(in, extra), run, true, true, false});
    }
  } catch (const std::exception& e) {
    const std::string what = e.what();
    return nlohmann::json{{"seed", p.seed}, {"safety", p.safety}, {"inertial_number", p.inertial_number},
                          {"status", what.find("did not settle") != std::string::npos ? "servo did not settle" : "blow-up"}, {"reason", what}};
  }
  return dem_measures(run, p);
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
    if (dx == s.voxels.front())  // once: the reference every voxel is held against
      jobs.push_back({kExactKey, 1.0, [&in] {
                        const auto spheres = voxel::spheres_meeting_box(in.spheres, in.cell_box, {true, false, true}, in.periodic_cell);
                        return voxel::to_json(voxel::sphere_pore_measures(spheres, in.cell_box, 20000, 160, 1));
                      }});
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
  // the DEM studies: each seed's packing is compacted once, by whichever of its shears runs first
  auto packed = std::make_shared<std::map<int, std::once_flag>>();
  for (int seed : s.dem_seeds) (*packed)[seed];
  std::vector<DemPoint> points;
  for (int seed : s.dem_seeds)
    for (const char* study : {"safety", "rate"})
      for (const DemPoint& p : sweep_points(in, study, seed))
        if (std::none_of(points.begin(), points.end(), [&](const DemPoint& q) {
              return q.seed == p.seed && same_setting(q.safety, p.safety) && same_setting(q.inertial_number, p.inertial_number);
            }))
          points.push_back(p);
  for (const DemPoint& p : points)
    jobs.push_back({dem_key(p), 8.0 * (in.scene_safety / p.safety) * (1e-3 / p.inertial_number), [&in, p, packed] { return dem_run(in, p, packed->at(p.seed)); }});
  return jobs;
}

namespace {

nlohmann::json voxel_rows(const CalibrateInputs& in, const std::function<nlohmann::json(const std::string&)>& result_of) {
  const nlohmann::json ref = result_of(geometry_key(finest(in.settings.voxels))), exact = result_of(kExactKey);
  const double p0 = ref.at("porosity"), e0 = ref.at("euler_26"), sv0 = ref.at("surface_to_pore_volume");
  nlohmann::json rows = nlohmann::json::array();
  for (double dx : in.settings.voxels) {
    const nlohmann::json g = result_of(geometry_key(dx));
    rows.push_back({{"voxel", dx}, {"porosity", g.at("porosity")}, {"euler_26", g.at("euler_26")}, {"surface_to_pore_volume", g.at("surface_to_pore_volume")},
                    {"porosity_error", relative(g.at("porosity"), p0)}, {"euler_error", relative(g.at("euler_26"), e0)},
                    {"sv_error", relative(g.at("surface_to_pore_volume"), sv0)},
                    {"porosity_exact_error", relative(g.at("porosity"), exact.at("porosity"))},
                    {"sv_exact_error", relative(g.at("surface_to_pore_volume"), exact.at("surface_to_pore_volume"))}});
  }
  return rows;
}

/// The cell's exact measures from its spheres, and the voxel measures extrapolated to dx -> 0 from
/// the two finest voxels by Richardson's rule for a first-order error, m0 = m_f + (m_f - m_c) h_f /
/// (h_c - h_f) (S/V's bias near contacts is first order: test_surface_area.cpp; the Euler number's
/// order is not known, so its value is a first-order estimate to read beside the exact S/V's check).
nlohmann::json voxel_limit(const CalibrateInputs& in, const std::function<nlohmann::json(const std::string&)>& result_of) {
  nlohmann::json out{{"exact", result_of(kExactKey)}};
  std::vector<double> v = in.settings.voxels;
  std::sort(v.begin(), v.end());
  if (v.size() < 2) return out;
  const nlohmann::json fine = result_of(geometry_key(v[0])), coarse = result_of(geometry_key(v[1]));
  const double w = v[0] / (v[1] - v[0]);
  const auto extrapolate = [&](const char* key) { return fine.at(key).get<double>() + (fine.at(key).get<double>() - coarse.at(key).get<double>()) * w; };
  const double sv = extrapolate("surface_to_pore_volume");
  out["extrapolated"] = {{"from_voxels", {v[0], v[1]}}, {"surface_to_pore_volume", sv}, {"euler_26", extrapolate("euler_26")}, {"porosity", extrapolate("porosity")},
                         {"sv_against_exact", relative(sv, out["exact"].at("surface_to_pore_volume"))}};
  return out;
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

constexpr const char* kDemMeasures[] = {"peak_ratio", "residual_ratio", "dilation"};

/// The worst of the seeds' outcomes (a stop before a drift before stable).
std::string worst_status(const std::vector<nlohmann::json>& runs) {
  static const std::vector<std::string> order = {"stable", "energy drift", "servo did not settle", "blow-up"};
  std::size_t worst = 0;
  for (const auto& r : runs) {
    const auto at = std::find(order.begin(), order.end(), r.value("status", std::string("blow-up")));
    worst = std::max(worst, static_cast<std::size_t>(at - order.begin()));
  }
  return order[std::min(worst, order.size() - 1)];
}

double mean_of(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

/// Sample standard deviation (n - 1); 0 for fewer than two values.
double std_of(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean_of(v);
  double sum = 0;
  for (double x : v) sum += (x - m) * (x - m);
  return std::sqrt(sum / static_cast<double>(v.size() - 1));
}

/// One row per setting of the study ("safety" or "rate"): the seeds' runs, their means and scatter;
/// against the most careful setting (the first whose every seed has measures), each measure's
/// change as the mean of the seeds' paired relative changes, and whether every change lies within
/// what chance alone gives: two standard errors of a difference of two n-seed means, 2 s √(2/n),
/// s the most careful setting's relative seed scatter.
nlohmann::json sweep_rows(const CalibrateInputs& in, const std::function<nlohmann::json(const std::string&)>& result_of, const std::string& study) {
  const std::size_t settings = study == "safety" ? in.settings.safeties.size() : in.settings.inertial_numbers.size();
  std::vector<std::vector<nlohmann::json>> runs(settings);
  for (int seed : in.settings.dem_seeds) {
    const std::vector<DemPoint> points = sweep_points(in, study, seed);
    for (std::size_t k = 0; k < settings; ++k) runs[k].push_back(result_of(dem_key(points[k])));
  }
  const std::vector<DemPoint> first_seed = sweep_points(in, study, in.settings.dem_seeds.front());
  const auto measured = [](const nlohmann::json& r) { return r.contains("peak_ratio"); };
  std::size_t ref = settings;
  for (std::size_t k = 0; k < settings && ref == settings; ++k)
    if (std::all_of(runs[k].begin(), runs[k].end(), measured)) ref = k;
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t k = 0; k < settings; ++k) {
    const DemPoint& setting = first_seed[k];
    nlohmann::json row = {{"safety", setting.safety}, {"inertial_number", setting.inertial_number}, {"seeds", runs[k].size()}, {"status", worst_status(runs[k])}};
    std::map<std::string, int> outcomes;
    for (const auto& r : runs[k]) ++outcomes[r.value("status", std::string("?"))];
    std::string said;
    for (const auto& [status, n] : outcomes) said += (said.empty() ? "" : ", ") + fmt::format("{} {}", n, status);
    row["outcomes"] = said;
    std::vector<nlohmann::json> ok;
    for (const auto& r : runs[k])
      if (measured(r)) ok.push_back(r);
    if (ok.empty()) {
      row["reason"] = runs[k].front().value("reason", std::string());
      row["runs"] = runs[k];
      rows.push_back(row);
      continue;
    }
    const auto values = [&](const std::vector<nlohmann::json>& rs, const char* key) {
      std::vector<double> v;
      for (const auto& r : rs) v.push_back(r.value(key, 0.0));
      return v;
    };
    for (const char* key : {"peak_ratio", "peak_strain", "residual_ratio", "dilation", "wall_s", "steps", "servo_error"}) row[key] = mean_of(values(ok, key));
    for (const char* key : kDemMeasures) row[std::string(key) + "_std"] = std_of(values(ok, key));
    const std::vector<double> energy = values(ok, "energy_error");
    row["energy_error"] = *std::max_element(energy.begin(), energy.end());
    row["dt"] = ok.front().at("dt"), row["grains"] = ok.front().at("grains");
    if (ref < settings) {
      double largest = 0;
      bool within = true;
      for (const char* key : kDemMeasures) {
        std::vector<double> paired, reference;
        for (std::size_t seed = 0; seed < runs[k].size(); ++seed)
          if (measured(runs[k][seed])) paired.push_back(relative(runs[k][seed].value(key, 0.0), runs[ref][seed].value(key, 0.0)));
        for (const auto& r : runs[ref]) reference.push_back(r.value(key, 0.0));
        // a shear is chaotic: another setting is another trajectory, so with no effect at all the mean
        // of n paired changes still scatters by ~ scatter √(2/n); within: inside two of those
        const double change = mean_of(paired), scatter = std_of(reference) / std::abs(mean_of(reference));
        const double bound = 2 * scatter * std::sqrt(2.0 / static_cast<double>(std::max<std::size_t>(1, paired.size())));
        row[std::string(key) + "_change"] = change;
        row[std::string(key) + "_scatter"] = scatter;
        row[std::string(key) + "_bound"] = bound;
        largest = std::max(largest, std::abs(change));
        within = within && std::abs(change) <= bound;
      }
      row["largest_change"] = largest;
      row["within_scatter"] = within && row["status"] == "stable";
      row["reference"] = k == ref;
    }
    row["runs"] = runs[k];
    rows.push_back(row);
  }
  return rows;
}

/// Every (safety, inertial number) the studies ran, with its worst outcome over the seeds.
nlohmann::json stability_rows(const nlohmann::json& timestep, const nlohmann::json& rate) {
  nlohmann::json rows = nlohmann::json::array();
  for (const nlohmann::json* study : {&timestep, &rate})
    for (const auto& r : *study) {
      const bool seen = std::any_of(rows.begin(), rows.end(), [&](const nlohmann::json& q) {
        return same_setting(q.at("safety"), r.at("safety")) && same_setting(q.at("inertial_number"), r.at("inertial_number"));
      });
      if (!seen) rows.push_back({{"safety", r.at("safety")}, {"inertial_number", r.at("inertial_number")}, {"status", r.at("status")}, {"outcomes", r.at("outcomes")}});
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

/// The campaign's setting of one DEM study against its most careful setting: each setting's effect
/// beside the seed scatter, the cheapest setting within it, and what stopped.
std::string dem_choice(const CalibrateInputs& in, const nlohmann::json& rows, const std::string& study) {
  const bool safety = study == "safety";
  const char* key = safety ? "safety" : "inertial_number";
  const double campaign = safety ? in.scene_safety : in.scene_inertial_number;
  const auto name = [&](double x) { return safety ? fmt::format("safety {:g}", x) : fmt::format("I = {:g}", x); };
  std::string text = fmt::format("The campaign's shear ran at {} ({} seeds of one packing each).", name(campaign), in.settings.dem_seeds.size());
  const auto ref = std::find_if(rows.begin(), rows.end(), [](const nlohmann::json& r) { return r.value("reference", false); });
  if (ref == rows.end()) return text + " No setting ran on every seed: no reference.";
  text += fmt::format(" Against the most careful, {} (seed scatter: peak ±{:.1f}%, residual ±{:.1f}%, dilation ±{:.1f}%; chance alone moves a"
                      " mean of the seeds' changes by up to ±{:.1f}%, ±{:.1f}%, ±{:.1f}%):",
                      name((*ref)[key]), 100 * ref->value("peak_ratio_scatter", 0.0), 100 * ref->value("residual_ratio_scatter", 0.0),
                      100 * ref->value("dilation_scatter", 0.0), 100 * ref->value("peak_ratio_bound", 0.0), 100 * ref->value("residual_ratio_bound", 0.0),
                      100 * ref->value("dilation_bound", 0.0));
  double cheapest = 0;
  bool campaign_within = false;
  for (const auto& r : rows) {
    const double x = r[key];
    if (r.value("reference", false)) continue;
    if (!r.contains("largest_change")) {
      text += fmt::format(" {} {} ({});", name(x), r.value("status", std::string("?")), r.value("outcomes", std::string()));
      continue;
    }
    text += fmt::format(" {} changes peak {:+.1f}%, residual {:+.1f}%, dilation {:+.1f}% ({});", name(x), 100 * r.value("peak_ratio_change", 0.0),
                        100 * r.value("residual_ratio_change", 0.0), 100 * r.value("dilation_change", 0.0),
                        r.value("within_scatter", false) ? "within chance" : "beyond it");
    if (r.value("within_scatter", false)) cheapest = std::max(cheapest, x);
    if (same_setting(x, campaign)) campaign_within = r.value("within_scatter", false);
  }
  if (!text.empty() && text.back() == ';') text.back() = '.';
  text += cheapest > 0 ? fmt::format(" The cheapest within chance: {}.", name(cheapest)) : std::string(" No cheaper setting within chance.");
  if (!same_setting((*ref)[key], campaign)) text += campaign_within ? " The campaign's setting is within it." : " The campaign's setting is not within it.";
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
    c["voxel_measures"] = fmt::format("The campaign voxel is {} mm: against {} mm its porosity is {:+.2f}%, its Euler number {:+.1f}% and its S/V {:+.1f}% off; "
                                      "against the spheres' exact values its porosity is {:+.2f}% and its S/V {:+.1f}% off "
                                      "(the discretisation error of the cells' pore measures).",
                                      mm(in.lbm.voxel), mm(f), 100 * g.value("porosity_error", 0.0), 100 * g.value("euler_error", 0.0), 100 * g.value("sv_error", 0.0),
                                      100 * g.value("porosity_exact_error", 0.0), 100 * g.value("sv_exact_error", 0.0));
  if (!l.empty() && !l0.empty() && l0.value("wall_s", 0.0) > 0)
    c["lbm_voxel"] = fmt::format("The campaign voxel is {} mm: its k is {:+.1f}% off the {} mm k of the same {} mm cube, at {:.0f}x less wall time ({:.2g} s "
                                 "against {:.3g} s at one thread): the discretisation error of the cells' k.",
                                 mm(in.lbm.voxel), 100 * l.value("k_change", 0.0), mm(f), mm(in.settings.lbm_size), l0.value("wall_s", 0.0) / std::max(l.value("wall_s", 1e-9), 1e-9),
                                 l.value("wall_s", 0.0), l0.value("wall_s", 0.0));
  c["lbm_stability"] = lbm_stability_choice(in, out["lbm_stability"]);
  c["dem_timestep"] = dem_choice(in, out["dem_timestep"], "safety");
  c["dem_rate"] = dem_choice(in, out["dem_rate"], "rate");
  return c;
}

}  // namespace

nlohmann::json calibrate_summary(const CalibrateInputs& in, const std::function<nlohmann::json(const std::string& key)>& result_of) {
  nlohmann::json out = nlohmann::json::object();
  if (!in.settings.on) return out;
  out["cell"] = {{"box", {in.cell_box.lo[0], in.cell_box.lo[1], in.cell_box.lo[2], in.cell_box.hi[0], in.cell_box.hi[1], in.cell_box.hi[2]}},
                 {"lbm_cube_edge", in.settings.lbm_size}, {"axis", std::string(1, static_cast<char>('x' + in.lbm.axis))}};
  out["campaign"] = {{"voxel", in.lbm.voxel},         {"collision", in.lbm.collision}, {"tau", in.lbm.tau},
                     {"gradient", in.lbm.gradient}, {"safety", in.scene_safety},     {"inertial_number", in.scene_inertial_number}};
  out["voxel_measures"] = voxel_rows(in, result_of);
  out["voxel_limit"] = voxel_limit(in, result_of);
  out["lbm_voxel"] = lbm_voxel_rows(in, result_of);
  out["lbm_stability"] = lbm_stability_rows(in, result_of);
  out["dem_timestep"] = sweep_rows(in, result_of, "safety");
  out["dem_rate"] = sweep_rows(in, result_of, "rate");
  out["dem_stability"] = stability_rows(out["dem_timestep"], out["dem_rate"]);
  out["choices"] = choices(in, out);
  return out;
}

}  // namespace shearperm::pipeline
