// The block stage: a direct LBM solve of the whole 3 x 3 x 1 band block (beyond the paper) at the
// block strains and axes, the ground truth of its FEM upscaling and the means (OUT/block.csv).
#include <map>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "pipeline/headline.hpp"
#include "pipeline/stages/common.hpp"

namespace shearperm::pipeline {

Stage block_stage() {
  StageDecl d{"block", {"shear", "band", "perm"}, lbm_parameters(), {"core", "voxel", "lbm", "upscale", "pipeline/headline", "stages/block"}, {"block.csv"}};
  d.parameters.insert(d.parameters.end(), {"campaign.voxel", "campaign.refine", "campaign.block", "campaign.block_strains", "campaign.block_axes"});
  return {d, [](Context& c) {
            const CampaignSettings& s = c.settings;
            const std::size_t n = s.block ? s.block_strains.size() * s.block_axes.size() : 0;
            const auto strain_of = [&](std::size_t i) { return s.block_strains[i / s.block_axes.size()]; };
            const auto axis_of = [&](std::size_t i) { return s.block_axes[i % s.block_axes.size()]; };
            const auto key = [&](std::size_t i) { return fmt::format("s{}_{}", strain_label(strain_of(i)), kAxisName[axis_of(i)]); };
            std::map<double, Snapshot> snapshots;
            for (std::size_t i = 0; i < n; ++i)
              if (!c.ledger.job("block", key(i), c.fingerprint.at("block")) && !snapshots.count(strain_of(i)))
                snapshots.emplace(strain_of(i), read_snapshot(c.run, strain_of(i)));
            const JobCounts counts = cached_jobs(
                c, "block", n, c.work.block, key,
                [&](std::size_t i) {
                  const Snapshot& snap = snapshots.at(strain_of(i));
                  return permeability_of(voxel::voxelize(snap.spheres, snapshot_spec(block_box(c.cells()), snap, s.voxel)), axis_of(i), s,
                                         c.over_ranks() ? c.request.ranks : nullptr);
                },
                Spread::all_ranks);  // over ranks, one solve split over all of them; in one process the LBM's k does not depend on the thread count
            std::string csv = "strain,axis,k_block,k_fem,k_arithmetic,k_geometric,k_harmonic,fem_over_block,closest_to_block,converged,steps\n";
            for (std::size_t i = 0; i < n; ++i) {
              const nlohmann::json b = job_result(c, "block", key(i));
              const upscale::DarcyResult r = band_block_fem(c, strain_of(i), axis_of(i));
              const double kb = b.at("k").get<double>();
              csv += fmt::format("{:.3f},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{},{},{}\n", strain_of(i), kAxisName[axis_of(i)], kb, r.k_eff,
                                 r.averages.arithmetic, r.averages.geometric, r.averages.harmonic, kb > 0 ? r.k_eff / kb : 0.0, closest_average(kb, r.averages),
                                 b.at("converged").get<bool>() ? 1 : 0, b.at("steps").get<long>());
            }
            write_file_atomic(c.request.out / "block.csv", [&](std::ostream& os) { os << csv; });
            return counts;
          }};
}

}  // namespace shearperm::pipeline
