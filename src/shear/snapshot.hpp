#pragma once
// The shear's snapshot files: RunDir::snapshot(S) (grains with cumulative rotations and the
// metadata the micro stage reads), snapshot_vtp(S) (ParaView), contacts(S) (force on j = fn + ft).
#include "dem/simple_shear.hpp"
#include "micro/band_analysis.hpp"
#include "shear/run_dir.hpp"

namespace shearperm::shear {

/// The three files of the snapshot at nominal strain `label`, written atomically; `d50` goes into
/// the metadata for the micro stage.
void write_snapshot(const RunDir& run, const dem::SimpleShear& shear, double label, double d50);

/// The grains and contacts of the snapshot at `label`. Throws InputError (one line) for a missing
/// or damaged snapshot.
micro::ShearState read_snapshot(const RunDir& run, double label);

}  // namespace shearperm::shear
