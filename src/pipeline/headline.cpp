#include "pipeline/headline.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "core/paper.hpp"
#include "core/parse.hpp"

namespace shearperm::pipeline {
namespace {

/// The tolerance table: what counts as reproducing each of the paper's numbers. The bands are the
/// paper's own spread where it gives one (its k0 bounds, the 13-16 D50 band, the 2-2.5 ratio) and
/// otherwise the scatter a 14,000-grain sample shows between seeds and thread counts (README,
/// "Shear test"): friction angles ±3°, porosities ±0.01-0.02.
struct Tolerance {
  const char* name;
  const char* paper;  // its entry in the paper's table (core/paper.hpp)
  double low, high;
  const char* what;
};
const Tolerance kTable[] = {
    {"peak_friction_angle_deg", "peak_friction_angle_deg", 30.6, 36.6, "peak friction angle (±3°)"},
    {"peak_strain", "peak_strain", 0.02, 0.07, "strain at the peak"},
    {"residual_friction_angle_deg", "residual_friction_angle_deg", 19.2, 25.2, "residual friction angle (±3°)"},
    {"compacted_porosity", "compacted_porosity", 0.327, 0.347, "porosity after compaction (the paper's ±0.01)"},
    {"compacted_coordination", "compacted_coordination", 5.02, 6.02, "coordination after compaction (±0.5)"},
    {"band_thickness_d50", "band_thickness_d50", 13.0, 16.0, "band thickness in D50 (the paper's 13-16)"},
    {"porosity_band_cells", "porosity_band", 0.38, 0.42, "mean porosity of the three band cells at the last strain (±0.02)"},
    {"porosity_host_cells", "porosity_host", 0.322, 0.362, "mean porosity of the three host cells at the last strain (±0.02)"},
    {"k_band_over_host_y", "k_band_over_host_y", 2.0, 2.5, "mean k_y of the band cells over the host cells' at the last strain (the paper's 2-2.5)"},
    {"kc_k0_darcy", "kc_k0_darcy", 5122, 5340, "Kozeny-Carman k0 along y in darcy (the paper's 95% bounds)"},
    {"kc_r2", "kc_r2", 0.9, 1.0, "R² of the Kozeny-Carman fit along y"},
    {"kc_d_mm", "kc_d_mm", 0.9, 1.03, "grain diameter √(180 k0) in mm"},
    // read off the paper's text on Fig. 12 ("from around -500 to -250"; S/V "11.5 to 12" in the
    // host, "12.5 to 10" mm^-1 in the band): ±100 and ±1 mm^-1, the precision of "around"
    {"euler_26_min", "euler_26_min", -600, -400, "lowest Euler number of any cell and strain (the paper's 'around -500')"},
    {"euler_26_max", "euler_26_max", -350, -150, "highest Euler number of any cell and strain (the paper's 'around -250')"},
    {"surface_to_pore_volume_min", "surface_to_pore_volume_min", 9e3, 11e3, "lowest surface / pore volume in 1/m (the paper's ~10 mm^-1 in the band)"},
    {"surface_to_pore_volume_max", "surface_to_pore_volume_max", 11.5e3, 13.5e3, "highest surface / pore volume in 1/m (the paper's ~12.5 mm^-1)"},
    {"exact_surface_to_pore_volume_min", "surface_to_pore_volume_min", 9e3, 11e3, "lowest S/V in 1/m of the cells' spheres, exact geometry (what the voxel S/V estimates)"},
    {"exact_surface_to_pore_volume_max", "surface_to_pore_volume_max", 11.5e3, 13.5e3, "highest S/V in 1/m of the cells' spheres, exact geometry"},
    {"mean_anisotropy_ky_over_kx", "mean_anisotropy_ky_over_kx", 0.8, 1.2, "mean k_y / k_x of the cells at the last strain (the paper: under 20% either way)"},
};

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? std::numeric_limits<double>::quiet_NaN() : s / static_cast<double>(v.size());
}

/// Mean of `value(cell)` over the cells of `zone`.
template <class F>
double zone_mean(const CampaignData& d, const std::string& zone, F&& value) {
  std::vector<double> v;
  for (std::size_t i = 0; i < d.zones.size(); ++i)
    if (d.zones[i] == zone) v.push_back(value(i));
  return mean_of(v);
}

nlohmann::json entry(const std::string& name, double value) {
  for (const Tolerance& t : kTable)
    if (name == t.name) {
      const nlohmann::json within = std::isfinite(value) ? nlohmann::json(value >= t.low && value <= t.high) : nlohmann::json(nullptr);
      return {{"name", name}, {"value", std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr)}, {"paper", paper::value(t.paper)}, {"low", t.low},
              {"high", t.high}, {"within", within}, {"what", t.what}};
    }
  return {{"name", name}, {"value", std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr)}, {"paper", nullptr}, {"within", nullptr}};
}

double number_at(const nlohmann::json& j, const std::vector<std::string>& path) {
  const nlohmann::json* p = &j;
  for (const std::string& key : path) {
    if (!p->is_object() || !p->contains(key)) return std::numeric_limits<double>::quiet_NaN();
    p = &(*p)[key];
  }
  return p->is_number() ? p->get<double>() : std::numeric_limits<double>::quiet_NaN();
}

/// How often each mean was the closest to the FEM (upscale.csv, column 6) or to the block solve
/// (block.csv, column 8) over the rows.
nlohmann::json closest_counts(const std::filesystem::path& csv, std::size_t column) {
  std::ifstream in(csv);
  if (!in) return nullptr;
  std::string line;
  std::getline(in, line);  // header
  std::map<std::string, int> count{{"arithmetic", 0}, {"geometric", 0}, {"harmonic", 0}};
  while (std::getline(in, line)) {
    const auto f = split(line, ',');
    if (f.size() > column) ++count[std::string(f[column])];
  }
  int rows = 0;
  for (const auto& [name, n] : count) rows += n;
  if (rows == 0) return nullptr;  // nothing solved (e.g. block = false)
  int most = 0;
  for (const auto& [name, n] : count) most = std::max(most, n);
  std::string best;  // every mean chosen `most` times, "a/b" for a tie (no tie-break toward the paper)
  for (const auto& [name, n] : count)
    if (n == most) best += (best.empty() ? "" : "/") + name;
  return {{"counts", count}, {"most_often", best}, {"paper", "geometric"}, {"within", best == "geometric"}};
}

}  // namespace

std::string closest_average(double k_fem, const upscale::CellAverages& a) {
  if (!(k_fem > 0)) return "none";
  const auto miss = [&](double mean) { return mean > 0 ? std::abs(std::log(mean / k_fem)) : std::numeric_limits<double>::infinity(); };
  const double ea = miss(a.arithmetic), eg = miss(a.geometric), eh = miss(a.harmonic);
  if (eg <= ea && eg <= eh) return "geometric";
  return ea <= eh ? "arithmetic" : "harmonic";
}

nlohmann::json headline_results(const CampaignData& d) {
  nlohmann::json rows = nlohmann::json::array();
  const auto& strength = d.summary["strength"];
  rows.push_back(entry("peak_friction_angle_deg", number_at(strength, {"peak_friction_angle_deg"})));
  rows.push_back(entry("peak_strain", number_at(strength, {"peak_strain"})));
  rows.push_back(entry("residual_friction_angle_deg", number_at(strength, {"residual_friction_angle_deg"})));
  rows.push_back(entry("compacted_porosity", number_at(d.summary, {"compaction", "porosity"})));
  rows.push_back(entry("compacted_coordination", number_at(d.summary, {"compaction", "coordination"})));
  rows.push_back(entry("band_thickness_d50", number_at(d.band, {"thickness_d50"})));
  const std::size_t last = d.strains.size() - 1;
  const auto porosity = [&](std::size_t i) { return d.morph[last][i].at("porosity").get<double>(); };
  rows.push_back(entry("porosity_band_cells", zone_mean(d, "shear band", porosity)));
  rows.push_back(entry("porosity_host_cells", zone_mean(d, "host matrix", porosity)));
  const auto ky = d.k.find({d.strains[last], 1});
  double ratio = std::numeric_limits<double>::quiet_NaN();
  if (ky != d.k.end()) {
    const auto k = [&](std::size_t i) { return ky->second[i]; };
    ratio = zone_mean(d, "shear band", k) / zone_mean(d, "host matrix", k);
  }
  rows.push_back(entry("k_band_over_host_y", ratio));
  rows.push_back(entry("kc_k0_darcy", number_at(d.kc, {"y", "k0_darcy"})));
  rows.push_back(entry("kc_r2", number_at(d.kc, {"y", "r2"})));
  rows.push_back(entry("kc_d_mm", 1e3 * number_at(d.kc, {"y", "d"})));
  // ranges over every cell and strain (the paper's Figs. 12-13 span them)
  double e_lo = 1e300, e_hi = -1e300, sv_lo = 1e300, sv_hi = -1e300;
  for (const auto& per_strain : d.morph)
    for (const auto& m : per_strain) {
      e_lo = std::min(e_lo, m.at("euler_26").get<double>()), e_hi = std::max(e_hi, m.at("euler_26").get<double>());
      sv_lo = std::min(sv_lo, m.at("surface_to_pore_volume").get<double>()), sv_hi = std::max(sv_hi, m.at("surface_to_pore_volume").get<double>());
    }
  rows.push_back(entry("euler_26_min", e_lo));
  rows.push_back(entry("euler_26_max", e_hi));
  rows.push_back(entry("surface_to_pore_volume_min", sv_lo));
  rows.push_back(entry("surface_to_pore_volume_max", sv_hi));
  double exact_lo = 1e300, exact_hi = -1e300;
  for (const auto& per_strain : d.spheres)
    for (const auto& e : per_strain)
      exact_lo = std::min(exact_lo, e.at("surface_to_pore_volume").get<double>()), exact_hi = std::max(exact_hi, e.at("surface_to_pore_volume").get<double>());
  if (!d.spheres.empty()) {
    rows.push_back(entry("exact_surface_to_pore_volume_min", exact_lo));
    rows.push_back(entry("exact_surface_to_pore_volume_max", exact_hi));
  }
  const auto kx = d.k.find({d.strains[last], 0});
  if (kx != d.k.end() && ky != d.k.end()) {
    std::vector<double> a;
    for (std::size_t i = 0; i < d.zones.size(); ++i)
      if (kx->second[i] > 0 && ky->second[i] > 0) a.push_back(ky->second[i] / kx->second[i]);
    rows.push_back(entry("mean_anisotropy_ky_over_kx", mean_of(a)));
  }
  return {{"headline", rows}, {"closest_average_to_fem", closest_counts(d.upscale_csv, 6)}, {"closest_average_to_block", closest_counts(d.block_csv, 8)}, {"last_strain", d.strains[last]},
          {"tolerances", "src/pipeline/headline.cpp kTable: the paper's own spread where it gives one, else the sample-to-sample scatter"}};
}

}  // namespace shearperm::pipeline
