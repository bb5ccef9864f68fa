// The results stage: the headline numbers beside the paper's, each with its tolerance
// (OUT/results.json, pipeline/headline.hpp), from the shear, the cells and the upscaling.
#include "core/atomic_file.hpp"
#include "pipeline/headline.hpp"
#include "pipeline/stages/common.hpp"

namespace shearperm::pipeline {

Stage results_stage() {
  StageDecl d{"results", {"shear", "band", "morph", "spheres", "perm", "upscale", "kc", "block"}, {"campaign.strains", "campaign.axes"},
              {"core", "pipeline/headline", "stages/results"}, {"results.json"}};
  return {d, [](Context& c) {
            CampaignData d;
            d.summary = read_json(c.run / "summary.json");
            d.band = read_json(c.run / "band.json");
            d.kc = read_json(c.request.out / "kc.json");
            d.strains = c.settings.strains;
            for (const Cell& cell : c.cells()) d.zones.push_back(cell.zone);
            for (double strain : c.settings.strains) {
              std::vector<nlohmann::json> m, e;
              for (const Cell& cell : c.cells()) m.push_back(job_result(c, "morph", cell_key(cell, strain))), e.push_back(job_result(c, "spheres", cell_key(cell, strain)));
              d.morph.push_back(m);
              d.spheres.push_back(e);
              for (int axis : c.settings.axes) d.k[{strain, axis}] = cell_permeabilities(c, strain, axis);
            }
            d.upscale_csv = c.request.out / "upscale.csv";
            d.block_csv = c.request.out / "block.csv";
            const nlohmann::json results = headline_results(d);
            write_file_atomic(c.request.out / "results.json", [&](std::ostream& os) { os << results.dump(1) << "\n"; });
            return JobCounts{1, 0};
          }};
}

}  // namespace shearperm::pipeline
