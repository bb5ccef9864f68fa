// The kc stage: the Kozeny-Carman fit k = k0 φ³/(1-φ)² over every cell and strain with flow, per
// axis (OUT/kc.json), from the morph stage's porosities and the perm stage's k.
#include "core/atomic_file.hpp"
#include "pipeline/stages/common.hpp"
#include "upscale/kozeny_carman.hpp"

namespace shearperm::pipeline {

Stage kc_stage() {
  StageDecl d{"kc", {"band", "morph", "perm"}, {"campaign.kc_space", "campaign.strains", "campaign.axes"}, {"core", "upscale", "stages/kc"}, {"kc.json"}};
  return {d, [](Context& c) {
            const std::vector<Cell>& cells = c.cells();
            nlohmann::json out = nlohmann::json::object();
            for (int axis : c.settings.axes) {
              std::vector<double> porosity, k;
              for (double strain : c.settings.strains) {
                const std::vector<double> ks = cell_permeabilities(c, strain, axis);
                for (std::size_t i = 0; i < cells.size(); ++i)
                  if (ks[i] > 0) porosity.push_back(job_result(c, "morph", cell_key(cells[i], strain)).at("porosity").get<double>()), k.push_back(ks[i]);
              }
              if (porosity.size() < 2) {
                out[kAxisName[axis]] = {{"error", "fewer than 2 cells with flow"}};
                continue;
              }
              const upscale::KozenyCarmanFit f =
                  upscale::fit_kozeny_carman(porosity, k, c.settings.kc_space == "log" ? upscale::FitSpace::log : upscale::FitSpace::linear);
              out[kAxisName[axis]] = {{"k0", f.k0}, {"k0_darcy", f.k0 / lbm::kDarcy}, {"ci95", {f.ci95_low, f.ci95_high}},
                                      {"ci95_darcy", {f.ci95_low / lbm::kDarcy, f.ci95_high / lbm::kDarcy}}, {"standard_error", f.standard_error},
                                      {"r2", f.r2}, {"r2_uncentred", f.r2_uncentred}, {"d", f.diameter}, {"n", f.n}, {"space", c.settings.kc_space}};
            }
            write_file_atomic(c.request.out / "kc.json", [&](std::ostream& os) { os << out.dump(1) << "\n"; });
            return JobCounts{1, 0};
          }};
}

}  // namespace shearperm::pipeline
