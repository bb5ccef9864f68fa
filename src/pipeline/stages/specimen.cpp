// The specimen stage (with [campaign] specimen = true; beyond the paper): the whole sheared specimen
// between the platens at the last strain, the ground truth of the paper's upscaling, solved
// directly (over every MPI rank together): k_y across the band between pressure faces at the
// platens, x and z wrapping; k_x along the band by a body force, x and z wrapping, the platens
// walls. Beside them (a) the FEM Darcy solve of the grid of cells of the specimen_cells stage (the
// paper's method applied to the whole specimen) and the cells' three means, (b) the layer models
// from the height profile: Kozeny-Carman through each slab's porosity (slabs one D50 thick, k0
// fitted to the grid's own cells), in series across the slabs for k_y and in parallel along them
// for k_x, and the same with the cell rows' mean k. OUT/specimen.json, OUT/specimen.csv, and the
// speed on the x-y mid-plane of each direct solve, OUT/specimen_speed_AXIS.csv (the report's figure).
#include <cmath>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "pipeline/stages/specimen_grid.hpp"
#include "upscale/cell_field.hpp"
#include "upscale/kozeny_carman.hpp"

namespace shearperm::pipeline {
namespace {

const char* const kDirectKeys[2] = {"y", "x"};  // the direct solves: across the band, then along it

/// The direct solve of the specimen along y (pressure faces at the platens, x and z wrap) or x (a
/// body force, z wraps, the platens walls), over every rank when there are several.
lbm::PermeabilityResult solve_specimen(const Context& c, const voxel::Image& image, int axis) {
  const CampaignSettings& s = c.settings;
  lbm::PermeabilityRequest r = permeability_request(image, axis, at_specimen_tau(s));
  r.boundary = axis == 1 ? lbm::Boundary::pressure : lbm::Boundary::periodic;
  r.lateral_periodic = axis == 1 ? std::array<bool, 2>{true, true} : std::array<bool, 2>{false, true};  // lateral axes (axis + 1, axis + 2)
  r.max_steps = s.specimen_max_steps;
  lbm::SerialCommunicator one;
  lbm::Communicator& ranks = c.over_ranks() ? *c.request.ranks : one;
  const auto base = c.request.out / "jobs" / "specimen" / (std::string("direct_") + kAxisName[axis] + ".ck");
  r.checkpoint = lbm::checkpoint_of_rank(base.string(), ranks), r.resume = true;  // a killed campaign continues the solve it stopped in
  lbm::PermeabilityResult p = lbm::compute_permeability_over_ranks(r, ranks);  // one rank: the plain solve
  // solved: the checkpoints (this rank's, both generations) are no longer needed
  std::error_code ec;
  for (const std::string& f : {r.checkpoint, r.checkpoint + ".prev"}) std::filesystem::remove(f, ec);
  return p;
}

/// The speed on the x-y mid-plane of a direct solve, as OUT/specimen_speed_AXIS.csv (rank 0 writes).
void write_mid_plane(const Context& c, const lbm::PermeabilityResult& p, const voxel::Image& image, int axis) {
  std::vector<double> plane = lbm::speed_on_plane(p, 2, p.n[2] / 2);
  if (c.over_ranks()) c.request.ranks->sum(plane);  // each voxel from one rank, zeros elsewhere: exact
  if (c.follower()) return;
  write_file_atomic(c.request.out / fmt::format("specimen_speed_{}.csv", kAxisName[axis]), [&](std::ostream& os) {
    os << fmt::format("# flow_axis: {}\n# dims: {} {}\n# dx: {:.9g}\n# origin: {:.9g} {:.9g}\n# z: {:.9g}\n", kAxisName[axis], p.n[0], p.n[1], image.grid.dx,
                      image.grid.origin[0], image.grid.origin[1], image.grid.origin[2] + (static_cast<double>(p.n[2] / 2) + 0.5) * image.grid.dx);
    os << "# speed per unit pressure gradient over viscosity (m^2), one row per y layer from the bottom platen, x along the row\n";
    for (std::int64_t j = 0; j < p.n[1]; ++j)
      for (std::int64_t i = 0; i < p.n[0]; ++i) os << fmt::format("{:.6g}{}", plane[static_cast<std::size_t>(i + p.n[0] * j)], i + 1 < p.n[0] ? "," : "\n");
  });
}

/// The pore fraction of each voxel layer along y.
std::vector<double> layer_porosity(const voxel::Image& image) {
  const std::array<std::int64_t, 3>& n = image.grid.n;
  std::vector<double> fraction;
  for (std::int64_t pores : lbm::pores_per_layer(n, image.data, 1)) fraction.push_back(static_cast<double>(pores) / static_cast<double>(n[0] * n[2]));
  return fraction;
}

nlohmann::json direct_solve(const Context& c, const SpecimenGrid& g, const Snapshot& snap, int axis) {
  const voxel::Image image = voxel::voxelize(snap.spheres, snapshot_spec(g.box, snap, c.settings.specimen_voxel));
  const lbm::PermeabilityResult p = solve_specimen(c, image, axis);
  if (p.percolating) write_mid_plane(c, p, image, axis);
  return {{"k", p.k}, {"k_darcy", p.k / lbm::kDarcy}, {"percolating", p.percolating}, {"converged", p.converged}, {"steps", p.steps},
          {"porosity", p.porosity}, {"fluid_nodes", p.fluid_nodes}, {"max_mach", p.max_mach}, {"flux_mismatch", p.flux_mismatch}, {"mflups", p.mflups},
          {"wall_s", p.wall_s}, {"ranks", c.over_ranks() ? c.request.ranks->size() : 1}, {"dims", p.n}, {"layer_porosity", layer_porosity(image)}};
}

/// Series (across) and parallel (along) means of `k` over layers of thickness `weight`.
double series(const std::vector<double>& k, const std::vector<double>& weight) {
  double w = 0, r = 0;
  for (std::size_t i = 0; i < k.size(); ++i) w += weight[i], r += weight[i] / k[i];
  return w / r;
}
double parallel(const std::vector<double>& k, const std::vector<double>& weight) {
  double w = 0, s = 0;
  for (std::size_t i = 0; i < k.size(); ++i) w += weight[i], s += weight[i] * k[i];
  return s / w;
}

/// The table: each direct k beside the grid's FEM, its means and the layer models.
nlohmann::json specimen_table(const Context& c, const SpecimenGrid& g, const Snapshot& snap) {
  const CampaignSettings& s = c.settings;
  // the grid as the FEM sees it: each cell with its k along x, y and z
  upscale::CellField field = upscale::uniform_field(g.cells, g.mean_cell(), Eigen::Matrix3d::Zero());
  std::vector<double> porosity(g.count());
  std::array<std::vector<double>, 3> k;
  for (std::size_t i = 0; i < g.count(); ++i) {
    const std::array<int, 3> p = g.position(i);
    for (int a = 0; a < 3; ++a) {
      const nlohmann::json r = job_result(c, "specimen_cells", grid_key(g, i, a));
      k[a].push_back(r.at("k").get<double>());
      field.k[field.index(p[0], p[1], p[2])](a, a) = k[a].back();
      if (a == 0) porosity[i] = r.at("porosity").get<double>();  // the cell's image, the same along every axis
    }
  }
  upscale::validate(field, (c.request.out / "jobs" / "specimen_cells").string());
  upscale::DarcyOptions fem_options;
  fem_options.refine = {4, 4, 4};  // elements per cell edge: the FEM of a grid of diagonal cells within 1e-3 of its 8x8x8 value
  const nlohmann::json direct_y = job_result(c, "specimen", "y");
  const std::vector<double> layers = direct_y.at("layer_porosity").get<std::vector<double>>();
  // slabs one D50 thick: Kozeny-Carman describes a packing, not a slice through grains
  const int per_slab = std::max(1, static_cast<int>(std::lround((snap.d50 > 0 ? snap.d50 : g.mean_cell()[1] / 4) / s.specimen_voxel)));
  std::vector<double> slab_porosity, slab_weight;
  for (std::size_t j = 0; j < layers.size(); j += static_cast<std::size_t>(per_slab)) {
    const std::size_t end = std::min(layers.size(), j + static_cast<std::size_t>(per_slab));
    double sum = 0;
    for (std::size_t q = j; q < end; ++q) sum += layers[q];
    slab_porosity.push_back(sum / static_cast<double>(end - j)), slab_weight.push_back(static_cast<double>(end - j));
  }
  nlohmann::json rows = nlohmann::json::array();
  std::string csv = "axis,k_direct,k_fem,k_arithmetic,k_geometric,k_harmonic,k_layers_kc,k_rows,layer_model,kc_k0_grid,direct_converged,direct_steps\n";
  for (int axis : {1, 0}) {
    const nlohmann::json d = job_result(c, "specimen", kAxisName[axis]);
    const upscale::DarcyResult fem = upscale::solve_darcy(field, axis, fem_options);
    const double k0 = upscale::fit_kozeny_carman(porosity, k[axis]).k0;  // the grid's own cells: the same voxel and τ as the direct solve
    std::vector<double> k_slab;
    for (double phi : slab_porosity) k_slab.push_back(k0 * upscale::kozeny_carman_factor(phi));
    std::vector<double> k_row(static_cast<std::size_t>(g.cells[1]), 0.0), row_weight;
    for (std::size_t i = 0; i < g.count(); ++i) k_row[static_cast<std::size_t>(g.position(i)[1])] += k[axis][i] / (g.cells[0] * g.cells[2]);
    for (int j = 0; j < g.cells[1]; ++j) row_weight.push_back(static_cast<double>(g.bound(1, j + 1) - g.bound(1, j)));
    const bool across = axis == 1;  // across the layers: in series; along them: in parallel
    const double k_layers = across ? series(k_slab, slab_weight) : parallel(k_slab, slab_weight);
    const double k_rows = across ? series(k_row, row_weight) : parallel(k_row, row_weight);
    const double kd = d.at("k").get<double>();
    rows.push_back({{"axis", kAxisName[axis]}, {"k_direct", kd}, {"k_fem", fem.k_eff}, {"k_arithmetic", fem.averages.arithmetic},
                    {"k_geometric", fem.averages.geometric}, {"k_harmonic", fem.averages.harmonic}, {"k_layers_kc", k_layers}, {"k_rows", k_rows},
                    {"layer_model", across ? "series" : "parallel"}, {"kc_k0_grid", k0}, {"fem_over_direct", kd > 0 ? fem.k_eff / kd : 0.0},
                    {"direct_converged", d.at("converged")}, {"direct_steps", d.at("steps")}, {"direct_wall_s", d.at("wall_s")}, {"ranks", d.at("ranks")}});
    csv += fmt::format("{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{:.9g},{},{}\n", kAxisName[axis], kd, fem.k_eff, fem.averages.arithmetic,
                       fem.averages.geometric, fem.averages.harmonic, k_layers, k_rows, across ? "series" : "parallel", k0,
                       d.at("converged").get<bool>() ? 1 : 0, d.at("steps").get<long>());
  }
  write_file_atomic(c.request.out / "specimen.csv", [&](std::ostream& os) { os << csv; });
  return {{"on", true}, {"strain", s.strains.back()}, {"box", {g.box.lo[0], g.box.lo[1], g.box.lo[2], g.box.hi[0], g.box.hi[1], g.box.hi[2]}},
          {"cells", g.cells}, {"voxels", g.voxels}, {"cell_size", {g.mean_cell()[0], g.mean_cell()[1], g.mean_cell()[2]}}, {"voxel", s.specimen_voxel}, {"tau", s.specimen_tau}, {"porosity", direct_y.at("porosity")},
          {"slab_voxels", per_slab}, {"rows", rows}};
}

}  // namespace

Stage specimen_stage() {
  StageDecl d{"specimen", {"shear", "band", "specimen_cells"}, specimen_parameters(), {"core", "voxel", "lbm", "upscale", "stages/specimen_grid", "stages/specimen"}, {"specimen.json"}};
  return {d, [](Context& c) {
            const CampaignSettings& s = c.settings;
            if (!s.specimen) {
              write_file_atomic(c.request.out / "specimen.json", [](std::ostream& os) { os << nlohmann::json{{"on", false}}.dump(1) << "\n"; });
              return JobCounts{};
            }
            const Snapshot snap = read_snapshot(c.run, s.strains.back());
            const SpecimenGrid g = specimen_grid(snap, c.cells().front().size, s.specimen_voxel, (c.request.out / "cells.json").string());
            std::filesystem::create_directories(c.request.out / "jobs" / "specimen");  // the direct solves' checkpoints
            const JobCounts counts = cached_jobs(
                c, "specimen", 2, c.work.specimen, [](std::size_t i) { return std::string(kDirectKeys[i]); },
                [&](std::size_t i) { return direct_solve(c, g, snap, i == 0 ? 1 : 0); }, Spread::all_ranks);
            const nlohmann::json table = specimen_table(c, g, snap);
            write_file_atomic(c.request.out / "specimen.json", [&](std::ostream& os) { os << table.dump(1) << "\n"; });
            return counts;
          }};
}

}  // namespace shearperm::pipeline
