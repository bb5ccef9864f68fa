// The band stage: the 12 unit cells of the shear run's band.json (the paper's Table 1) as
// OUT/cells.json, each with its place in the 3 x 3 x 1 band block, moved by campaign.cell_offset
// along x and z.
#include <map>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "pipeline/stages/common.hpp"

namespace shearperm::pipeline {

Stage band_stage() {
  StageDecl d{"band", {"shear"}, {"campaign.cell_offset"}, {"stages/band"}, {"cells.json"}};
  return {d, [](Context& c) {
            const std::filesystem::path band_path = c.run / "band.json";
            const nlohmann::json band = read_json(band_path);
            if (!band.contains("unit_cells") || band["unit_cells"].empty())
              throw InputError(band_path.string(), 0, "no unit cells: " + band.value("unit_cells_error", std::string("the band was not located")),
                               "use a taller sample (the band block and the host row need 4 cells of height between the platens)");
            nlohmann::json out = nlohmann::json::array();
            std::map<std::string, int> seen;
            const std::map<std::string, int> block_row = {{"lower transition", 0}, {"shear band", 1}, {"upper transition", 2}};
            int id = 0;
            for (const auto& u : band["unit_cells"]) {
              const std::string zone = u.at("zone");
              const auto row = block_row.find(zone);
              const int i = seen[zone]++;
              std::vector<double> centre = u.at("centre");
              centre.at(0) += c.settings.cell_offset[0], centre.at(2) += c.settings.cell_offset[1];
              out.push_back({{"id", id++}, {"zone", zone}, {"centre", centre}, {"size", u.at("size")},
                             {"block", {row == block_row.end() ? -1 : i, row == block_row.end() ? -1 : row->second}}});
            }
            write_file_atomic(c.request.out / "cells.json", [&](std::ostream& os) { os << nlohmann::json{{"cells", out}, {"band", band_path.string()}, {"cell_offset", c.settings.cell_offset}}.dump(1) << "\n"; });
            c.forget_cells();
            plan_progress(c);
            return JobCounts{1, 0};
          }};
}

}  // namespace shearperm::pipeline
