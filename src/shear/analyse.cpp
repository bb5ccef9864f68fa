// The experiment's last phase, also `shearperm micro`: the band analysis (micro::analyse_band) of
// two of the run's snapshots, written to profiles.csv, fabric.csv and band.json.
#include <filesystem>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "micro/band_analysis.hpp"
#include "shear/experiment.hpp"
#include "shear/snapshot.hpp"

namespace shearperm::shear {
namespace {

namespace fs = std::filesystem;

/// The two snapshots to compare: the requested ones, else the last two the run has.
std::pair<double, double> window(const RunDir& run, const MicroOptions& o) {
  if (fs::exists(run.snapshot(o.to)) && fs::exists(run.snapshot(o.from))) return {o.from, o.to};
  const std::vector<double> labels = run.snapshot_strains();
  if (labels.size() < 2) throw InputError(run.root().string(), 0, "fewer than two snapshots", "shear to at least two snapshot strains");
  return {labels[labels.size() - 2], labels.back()};
}

}  // namespace

nlohmann::json analyse_run(const RunDir& run, const MicroOptions& o) {
  const auto [from, to] = window(run, o);
  const micro::ShearState a = read_snapshot(run, from), b = read_snapshot(run, to), initial = read_snapshot(run, 0.0);
  const micro::BandAnalysis r = micro::analyse_band(initial, a, b, micro::BandOptions{o.slab, o.cell, o.bins});
  write_file_atomic(run.profiles(), [&](std::ostream& os) { micro::write_profiles(os, r); });
  write_file_atomic(run.fabric(), [&](std::ostream& os) { micro::write_fabric(os, r, o.bins); });
  write_file_atomic(run.band(), [&](std::ostream& os) { os << r.summary.dump(1) << "\n"; });
  return r.summary;
}

}  // namespace shearperm::shear
