#include "core/paper.hpp"

#include <stdexcept>
#include <string>

namespace shearperm::paper {
namespace {

// Sections as the code cites them elsewhere: the compaction in Sect. 2.1.2, the shear test's
// results in Sect. 3.1 (band: 3.1.2-3.1.3, Figs. 8-9), the unit cells in Sect. 3.2 (Table 1), the
// pore measures and permeabilities in Sects. 3.2-3.3 (Figs. 11-12).
const Value kTable[] = {
    {"mean_stress", 416e3, "Pa", "Sect. 2.1.2: the compaction's target mean stress, held as sigma_yy in the shear"},
    {"compacted_porosity", 0.337, "1", "Sect. 2.1.2: porosity after the isotropic compaction"},
    {"compacted_coordination", 5.52, "1", "Sect. 2.1.2: coordination number after the compaction"},
    {"peak_friction_angle_deg", 33.6, "deg", "Sect. 3.1: peak friction angle, atan(277 kPa / 416 kPa)"},
    {"peak_strain", 0.044, "1", "Sect. 3.1: shear strain at the peak"},
    {"residual_friction_angle_deg", 22.2, "deg", "Sect. 3.1: residual friction angle (9% to 20% strain)"},
    {"band_thickness_d50_low", 13, "D50", "Sect. 3.1.2: shear band thickness, lower end"},
    {"band_thickness_d50_high", 16, "D50", "Sect. 3.1.2: shear band thickness, upper end"},
    {"band_thickness_d50", 14.5, "D50", "Sect. 3.1.2: the middle of the 13-16 D50 band thickness"},
    {"band_centre_height_fraction", 0.75, "1", "Sect. 3.1.2, Fig. 8: the band's centre as a fraction of the sample height"},
    {"porosity_band", 0.40, "1", "Sect. 3.1.2, Fig. 8: porosity inside the band"},
    {"porosity_host", 0.342, "1", "Sect. 3.1.2, Fig. 8: porosity outside the band"},
    {"k_band_over_host_y", 2.25, "1", "Sect. 3.3: k_y in the band over the host's, the middle of 2-2.5"},
    {"kc_k0_darcy", 5231, "darcy", "Sect. 3.3: Kozeny-Carman k0 along y (95% bounds 5122-5340)"},
    {"kc_r2", 0.939, "1", "Sect. 3.3: R^2 of the Kozeny-Carman fit"},
    {"kc_d_mm", 0.964, "mm", "Sect. 3.3: grain diameter sqrt(180 k0) implied by k0"},
    {"euler_26_min", -500, "1", "Sect. 3.2, Fig. 12: lowest Euler number ('around -500')"},
    {"euler_26_max", -250, "1", "Sect. 3.2, Fig. 12: highest Euler number ('around -250')"},
    {"surface_to_pore_volume_min", 10e3, "1/m", "Sect. 3.2, Fig. 12: lowest S/V (~10 mm^-1, in the band)"},
    {"surface_to_pore_volume_max", 12.5e3, "1/m", "Sect. 3.2, Fig. 12: highest S/V (~12.5 mm^-1)"},
    {"mean_anisotropy_ky_over_kx", 1.0, "1", "Sect. 3.3: k_y / k_x of the cells (under 20% either way)"},
};

}  // namespace

std::span<const Value> values() { return kTable; }

const Value& entry(std::string_view name) {
  for (const Value& v : kTable)
    if (name == v.name) return v;
  throw std::out_of_range("no paper value named " + std::string(name));
}

double value(std::string_view name) { return entry(name).value; }

}  // namespace shearperm::paper
