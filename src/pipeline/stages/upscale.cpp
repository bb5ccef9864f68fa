// The upscale stage: the FEM Darcy solve of the 3 x 3 x 1 band block at every strain and axis
// beside the volume averages (OUT/upscale.csv), and each zone's k_y / k_x (OUT/anisotropy.csv).
#include <algorithm>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "pipeline/stages/common.hpp"
#include "pipeline/headline.hpp"
#include "upscale/averages.hpp"

namespace shearperm::pipeline {

namespace {

/// k_y / k_x per zone (mean over its cells with both k > 0), when both axes were solved.
std::string anisotropy_csv(const Context& c) {
  std::string an = "strain,zone,anisotropy_mean,cells\n";
  const std::vector<int>& axes = c.settings.axes;
  if (!std::count(axes.begin(), axes.end(), 0) || !std::count(axes.begin(), axes.end(), 1)) return an;
  const std::vector<Cell>& cells = c.cells();
  for (double strain : c.settings.strains) {
    const std::vector<double> kx = cell_permeabilities(c, strain, 0), ky = cell_permeabilities(c, strain, 1);
    for (const char* zone : {"shear band", "upper transition", "lower transition", "host matrix"}) {
      double sum = 0;
      int count = 0;
      for (std::size_t i = 0; i < cells.size(); ++i)
        if (cells[i].zone == zone && kx[i] > 0 && ky[i] > 0) sum += upscale::band_anisotropy(kx[i], ky[i]), ++count;
      an += fmt::format("{:.3f},{},{:.6g},{}\n", strain, zone, count ? sum / count : 0.0, count);
    }
  }
  return an;
}

}  // namespace

Stage upscale_stage() {
  StageDecl d{"upscale", {"band", "perm"}, {"campaign.refine", "campaign.strains", "campaign.axes"}, {"core", "upscale", "pipeline/headline", "stages/upscale"},
              {"upscale.csv", "anisotropy.csv"}};
  return {d, [](Context& c) {
            std::string csv = "strain,axis,k_fem,k_arithmetic,k_geometric,k_harmonic,closest_average,flux_mismatch,open_path\n";
            for (double strain : c.settings.strains)
              for (int axis : c.settings.axes) {
                const upscale::DarcyResult r = band_block_fem(c, strain, axis);
                csv += fmt::format("{:.3f},{},{:.9g},{:.9g},{:.9g},{:.9g},{},{:.3g},{}\n", strain, kAxisName[axis], r.k_eff, r.averages.arithmetic,
                                   r.averages.geometric, r.averages.harmonic, closest_average(r.k_eff, r.averages), r.flux_mismatch, r.open_path ? 1 : 0);
              }
            write_file_atomic(c.request.out / "upscale.csv", [&](std::ostream& os) { os << csv; });
            const std::string an = anisotropy_csv(c);
            write_file_atomic(c.request.out / "anisotropy.csv", [&](std::ostream& os) { os << an; });
            return JobCounts{1, 0};
          }};
}

}  // namespace shearperm::pipeline
