// The rev stage: the normalized dissipation of growing sub-cubes of a band and a host cell at the
// REV strains (the paper's Fig. 11, OUT/rev.csv), and the velocity field of the last strain's
// solves for ParaView and the report (OUT/fields/*.vti, the paper's Fig. 13).
#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "lbm/vti_writer.hpp"
#include "pipeline/rev.hpp"
#include "pipeline/stages/common.hpp"
#include "voxel/metaimage_io.hpp"

namespace shearperm::pipeline {

namespace {

nlohmann::json rev_job(const Context& c, const Cell& cell, double strain) {
  const CampaignSettings& s = c.settings;
  const int axis = s.axes.front();
  // the solve of the perm stage again, keeping its dissipation field
  const voxel::Image image = voxel::read_metaimage(image_path(c, cell, strain));
  const lbm::PermeabilityResult p = solve_permeability(image, axis, s);
  if (p.percolating && strain == s.rev_strains.back())
    lbm::write_velocity_vti(c.request.out / "fields" / (perm_key(cell, strain, axis) + ".vti"), p.n, image.grid.dx, image.grid.origin, p.voxel_of_node, p.flow.ux,
                            p.flow.uy, p.flow.uz, p.velocity_scale);
  nlohmann::json curve = nlohmann::json::array();
  if (p.percolating)
    for (const RevPoint& q : rev_curve(p, s.rev_points))
      curve.push_back({{"edge_voxels", q.edge_voxels}, {"edge_m", static_cast<double>(q.edge_voxels) * image.grid.dx}, {"edge_fraction", q.edge_fraction},
                       {"normalized_dissipation", q.normalized_dissipation}});
  return {{"curve", curve}, {"k", p.k}, {"converged", p.converged}};
}

}  // namespace

Stage rev_stage() {
  StageDecl d{"rev", {"band", "voxelize"}, lbm_parameters(), {"core", "voxel", "lbm", "pipeline/rev", "stages/rev"}, {"rev.csv"}};
  d.parameters.insert(d.parameters.end(), {"campaign.axes", "campaign.rev_points", "campaign.rev_strains"});
  return {d, [](Context& c) {
            const CampaignSettings& s = c.settings;
            const int axis = s.axes.front();
            const std::vector<Cell> pair = rev_cells(c.cells());
            const std::size_t n = pair.size() * s.rev_strains.size();
            std::filesystem::create_directories(c.request.out / "fields");
            const auto cell_of = [&](std::size_t i) -> const Cell& { return pair[i % pair.size()]; };
            const auto strain_of = [&](std::size_t i) { return s.rev_strains[i / pair.size()]; };
            const JobCounts counts = cached_jobs(c, "rev", n, c.work.lbm_cell, [&](std::size_t i) { return perm_key(cell_of(i), strain_of(i), axis); },
                                                 [&](std::size_t i) { return rev_job(c, cell_of(i), strain_of(i)); });
            std::string csv = "cell,zone,strain,axis,edge_voxels,edge_m,edge_fraction,normalized_dissipation\n";
            for (std::size_t i = 0; i < n; ++i) {
              const nlohmann::json result = job_result(c, "rev", perm_key(cell_of(i), strain_of(i), axis));  // kept alive over the loop
              for (const auto& q : result.at("curve"))
                csv += fmt::format("{},{},{:.3f},{},{},{:.9g},{:.6g},{:.6g}\n", cell_of(i).id, cell_of(i).zone, strain_of(i), kAxisName[axis],
                                   q.at("edge_voxels").get<long>(), q.at("edge_m").get<double>(), q.at("edge_fraction").get<double>(),
                                   q.at("normalized_dissipation").get<double>());
            }
            write_file_atomic(c.request.out / "rev.csv", [&](std::ostream& os) { os << csv; });
            return counts;
          }};
}

}  // namespace shearperm::pipeline
