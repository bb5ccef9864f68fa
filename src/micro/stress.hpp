#pragma once
// Eq. 3 (the homogenized contact stress) for src/micro: it lives in core (core/contact_stress.hpp),
// where the DEM's compaction servo uses it too.
#include "core/contact_stress.hpp"

namespace shearperm::micro {

using ContactForce = shearperm::BranchForce;
using shearperm::contact_stress;
using shearperm::mean_stress;

}  // namespace shearperm::micro
