#pragma once
// RUN/profile_history.csv: the shear's height profiles against time, to see its compression waves (the
// oscillation of Eq. 3's σ_yy, the stress gradient between the platens). Each record is one row per
// slab of the free height: Eq. 3 σ_yy and σ_xy over the contacts whose contact point lies in the
// slab (over the slab's volume), the free grains' mean v_y and their kinetic energy density of v_y;
// each row also holds the step, time, strain, the platen's σ_yy and the servo's wave speed.
#include <string>

#include "dem/simple_shear.hpp"

namespace shearperm::shear {

std::string profile_header();

/// One record: `slabs` rows (slabs >= 1) over [bottom_face, top_face) of `shear`.
/// Throws std::invalid_argument for slabs < 1.
std::string profile_rows(const dem::SimpleShear& shear, int slabs);

}  // namespace shearperm::shear
