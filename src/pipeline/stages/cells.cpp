// The cells stage: OUT/cells.csv, one row per cell, strain and axis with every pore measure (the
// morph stage's, from the image, and the spheres stage's, exact), and the LBM's k and validity
// (the perm stage's). It reads the three stages' results, so a new morph reaches the table (and the
// Kozeny-Carman fit and the report after it).
#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "pipeline/stages/common.hpp"

namespace shearperm::pipeline {

namespace {

std::string cells_row(const Cell& cell, double strain, int a, const nlohmann::json& m, const nlohmann::json& p, const nlohmann::json& e) {
  return fmt::format("{},{},{:.3f},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{},{:.3g},{:.3g},{:.3g},{},{:.3f},{:.9g},{:.9g},{:.9g},{:.9g}\n",
                     cell.id, cell.zone, strain, kAxisName[a], cell.centre[0], cell.centre[1], cell.centre[2], cell.size, m.at("porosity").get<double>(),
                     m.at(std::string("percolating_porosity_") + kAxisName[a]).get<double>(), m.at("euler_6").get<long>(), m.at("euler_26").get<long>(),
                     m.at("surface_area").get<double>(), m.at("surface_to_pore_volume").get<double>(), p.at("k").get<double>(), p.at("k_darcy").get<double>(),
                     p.at("k_dissipation").get<double>(), p.at("percolating").get<bool>() ? 1 : 0, p.at("converged").get<bool>() ? 1 : 0,
                     p.at("flux_mismatch").get<double>(), p.at("max_mach").get<double>(), p.at("reynolds").get<double>(), p.at("steps").get<long>(),
                     p.at("wall_s").get<double>(), m.at("surface_density").get<double>(), e.at("porosity").get<double>(), e.at("surface_area").get<double>(),
                     e.at("surface_to_pore_volume").get<double>());
}

}  // namespace

Stage cells_stage() {
  StageDecl d{"cells", {"band", "morph", "spheres", "perm"}, {"campaign.strains", "campaign.axes"}, {"core", "stages/cells"}, {"cells.csv"}};
  return {d, [](Context& c) {
            std::string csv =
                "cell,zone,strain,axis,centre_x,centre_y,centre_z,size,porosity,percolating_porosity,euler_6,euler_26,surface_area,surface_to_pore_volume,"
                "k,k_darcy,k_dissipation,percolating,converged,flux_mismatch,max_mach,reynolds,steps,lbm_wall_s,surface_density,exact_porosity,"
                "exact_surface_area,exact_surface_to_pore_volume\n";
            for (double strain : c.settings.strains)
              for (const Cell& cell : c.cells()) {
                const nlohmann::json m = job_result(c, "morph", cell_key(cell, strain)), e = job_result(c, "spheres", cell_key(cell, strain));
                for (int a : c.settings.axes) csv += cells_row(cell, strain, a, m, job_result(c, "perm", perm_key(cell, strain, a)), e);
              }
            write_file_atomic(c.request.out / "cells.csv", [&](std::ostream& os) { os << csv; });
            return JobCounts{1, 0};
          }};
}

}  // namespace shearperm::pipeline
