#include "pipeline/stages/common.hpp"

#include <algorithm>
#include <fstream>

#include <fmt/format.h>
#include <omp.h>

#include "core/csv_table.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"
#include "upscale/cell_field.hpp"

namespace shearperm::pipeline {

namespace fs = std::filesystem;

std::string strain_label(double s) { return fmt::format("{:.3f}", s); }
std::string cell_key(const Cell& c, double strain) { return fmt::format("c{:02d}_s{}", c.id, strain_label(strain)); }
std::string perm_key(const Cell& cell, double strain, int axis) { return cell_key(cell, strain) + "_" + kAxisName[axis]; }
fs::path image_path(const Context& c, const Cell& cell, double strain) { return c.request.out / "images" / (cell_key(cell, strain) + ".mhd"); }

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, "missing", "rerun the stage that writes it (shearperm reproduce --from shear)");
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) throw InputError(path.string(), 0, "not valid JSON", "rerun the stage that writes it");
  return j;
}

nlohmann::json job_result(const Context& c, const std::string& stage_name, const std::string& key) {
  auto r = c.ledger.job(stage_name, key, c.fingerprint.at(stage_name));
  if (!r) throw InputError((c.request.out / "jobs" / stage_name / (key + ".json")).string(), 0, "missing or from other settings",
                           "run `shearperm reproduce --from " + stage_name + "`");
  return *r;
}

int Context::cores() const { return request.usable_cores(); }

namespace {

/// How many jobs a rank runs at once, and their threads.
FarmSpec farm_spec(const Context& c, Spread spread) {
  FarmSpec f;
  f.slots = c.settings.jobs > 0 ? c.settings.jobs : c.cores();
  f.threads_per_job = spread == Spread::one_core_each ? 1 : std::max(1, c.cores() / f.slots);
  return f;
}

/// Every rank solves each job of `todo` together, with this rank's cores.
void solve_together(const Context& c, const std::vector<std::size_t>& todo, const std::function<nlohmann::json(std::size_t)>& job,
                    const std::function<void(std::size_t, const nlohmann::json&)>& store) {
  const int threads_before = omp_get_max_threads();
  omp_set_num_threads(c.cores());
  for (std::size_t i : todo) store(i, job(i));
  omp_set_num_threads(threads_before);
}

}  // namespace

std::vector<long> lead_jobs(Context& c, const std::string& stage_name, const std::vector<std::size_t>& todo, Spread spread,
                            const std::function<nlohmann::json(std::size_t)>& job, const std::function<void(std::size_t, const nlohmann::json&)>& store) {
  lbm::Communicator& ranks = *c.request.ranks;
  const nlohmann::json order{{"stage", stage_name}, {"todo", todo}};
  for (int r = 1; r < ranks.size(); ++r) ranks.send_text(r, order.dump());
  if (spread != Spread::all_ranks) return farm_jobs(ranks, todo, farm_spec(c, spread), job, store);
  solve_together(c, todo, job, store);
  return {};
}

void serve_jobs(Context& c, Spread spread, const std::function<nlohmann::json(std::size_t)>& job) {
  if (spread == Spread::all_ranks)
    solve_together(c, c.order.at("todo").get<std::vector<std::size_t>>(), job, [](std::size_t, const nlohmann::json&) {});
  else
    farm_jobs(*c.request.ranks, {}, farm_spec(c, spread), job, {});
  throw FollowerShareDone{};
}

const std::vector<Cell>& Context::cells() const {
  if (cells_loaded_) return cells_;
  cells_.clear();
  const fs::path path = request.out / "cells.json";
  const nlohmann::json file = fs::exists(path) ? read_json(path) : nlohmann::json{{"cells", nlohmann::json::array()}};  // alive over the loop
  for (const auto& e : file.at("cells")) {
    Cell cell;
    cell.id = e.at("id"), cell.zone = e.at("zone"), cell.size = e.at("size");
    for (int a = 0; a < 3; ++a) cell.centre[a] = e.at("centre")[a];
    cell.block_i = e.at("block")[0], cell.block_j = e.at("block")[1];
    cells_.push_back(cell);
  }
  cells_loaded_ = true;
  return cells_;
}

Snapshot read_snapshot(const fs::path& run, double strain) {
  const fs::path path = run / "snapshots" / ("strain_" + strain_label(strain) + ".csv");
  if (!fs::exists(path)) throw InputError(path.string(), 0, "no snapshot at this campaign strain", "shear further or choose [campaign] strains among the snapshots");
  const CsvTable t = read_csv_table(path);
  Snapshot s;
  const auto &x = t.column("x"), &y = t.column("y"), &z = t.column("z"), &r = t.column("r");
  for (std::size_t g = 0; g < t.rows(); ++g) s.spheres.push_back({x[g], y[g], z[g], r[g]});
  const auto b = parse_double_list<6>(t.metadata.at("box"), ',', SourcePos{path.string(), 0}, "box");
  s.box.lo = {b[0], b[1], b[2]}, s.box.hi = {b[3], b[4], b[5]};
  const auto number_or = [&](const char* key, double fallback) {
    const auto it = t.metadata.find(key);
    return it == t.metadata.end() ? fallback : parse_finite_double(it->second, SourcePos{path.string(), 0}, key);
  };
  s.bottom_face = number_or("bottom_face", s.box.lo[1]), s.top_face = number_or("top_face", s.box.hi[1]), s.d50 = number_or("d50", 0.0);
  return s;
}

voxel::Box cell_box(const Cell& cell) {
  voxel::Box b;
  for (int a = 0; a < 3; ++a) b.lo[a] = cell.centre[a] - 0.5 * cell.size, b.hi[a] = cell.centre[a] + 0.5 * cell.size;
  return b;
}

voxel::Box block_box(const std::vector<Cell>& cells) {
  voxel::Box b;
  b.lo = {1e300, 1e300, 1e300}, b.hi = {-1e300, -1e300, -1e300};
  for (const Cell& cell : cells)
    if (cell.block_i >= 0)
      for (int a = 0; a < 3; ++a) b.lo[a] = std::min(b.lo[a], cell.centre[a] - 0.5 * cell.size), b.hi[a] = std::max(b.hi[a], cell.centre[a] + 0.5 * cell.size);
  return b;
}

voxel::VoxelizeSpec snapshot_spec(const voxel::Box& box, const Snapshot& snap, double dx) {
  voxel::VoxelizeSpec spec;
  spec.box = box, spec.dx = dx, spec.periodic = {true, false, true}, spec.cell = snap.box;
  return spec;
}

std::vector<Cell> rev_cells(const std::vector<Cell>& cells) {
  std::vector<Cell> out;
  for (const char* zone : {"shear band", "host matrix"}) {
    std::vector<Cell> row;
    for (const Cell& c : cells)
      if (c.zone == zone) row.push_back(c);
    if (!row.empty()) out.push_back(row[row.size() / 2]);
  }
  return out;
}

lbm::PermeabilityRequest permeability_request(const voxel::Image& image, int axis, const CampaignSettings& s) {
  lbm::PermeabilityRequest r;
  r.n = image.grid.n, r.solid = image.data, r.dx = image.grid.dx, r.axis = axis;
  r.collision = s.collision == "bgk" ? lbm::Collision::bgk : lbm::Collision::trt, r.tau = s.tau;
  r.boundary = s.boundary == "periodic" ? lbm::Boundary::periodic : lbm::Boundary::pressure;
  r.tolerance = s.tolerance, r.max_steps = s.max_steps;
  return r;
}

lbm::PermeabilityResult solve_permeability(const voxel::Image& image, int axis, const CampaignSettings& s, lbm::Communicator* ranks) {
  const lbm::PermeabilityRequest r = permeability_request(image, axis, s);
  return ranks ? lbm::compute_permeability_over_ranks(r, *ranks) : lbm::compute_permeability(r);
}

nlohmann::json permeability_of(const voxel::Image& image, int axis, const CampaignSettings& s, lbm::Communicator* ranks) {
  const lbm::PermeabilityResult p = solve_permeability(image, axis, s, ranks);
  return {{"k", p.k}, {"k_darcy", p.k / lbm::kDarcy}, {"k_dissipation", p.k_dissipation}, {"percolating", p.percolating}, {"converged", p.converged},
          {"flux_mismatch", p.flux_mismatch}, {"max_mach", p.max_mach}, {"reynolds", p.reynolds}, {"steps", p.steps}, {"wall_s", p.wall_s}};
}

std::vector<double> cell_permeabilities(const Context& c, double strain, int axis) {
  std::vector<double> k;
  for (const Cell& cell : c.cells()) k.push_back(job_result(c, "perm", perm_key(cell, strain, axis)).at("k").get<double>());
  return k;
}

upscale::DarcyResult band_block_fem(const Context& c, double strain, int axis) {
  const std::vector<Cell>& cells = c.cells();
  if (cells.empty()) throw InputError((c.request.out / "cells.json").string(), 0, "no unit cells", "run `shearperm reproduce --from band`");
  upscale::CellField field = upscale::uniform_field({3, 3, 1}, Eigen::Vector3d::Constant(cells.front().size), Eigen::Matrix3d::Zero());
  const std::vector<double> k = cell_permeabilities(c, strain, axis);
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (cells[i].block_i >= 0) field.k[field.index(cells[i].block_i, cells[i].block_j, 0)] = k[i] * Eigen::Matrix3d::Identity();
  upscale::validate(field, (c.request.out / "cells.csv").string());
  upscale::DarcyOptions o;
  o.refine = {c.settings.refine, c.settings.refine, 1};
  return upscale::solve_darcy(field, axis, o);
}

bool wants(const CampaignSettings& s, const std::string& code) { return std::find(s.crosschecks.begin(), s.crosschecks.end(), code) != s.crosschecks.end(); }

}  // namespace shearperm::pipeline
