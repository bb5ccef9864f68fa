// Phases 1-2 of the experiment (the paper's Sect. 2.1.2): sparse random grains, then the
// frictionless isotropic compaction (dem::IsotropicCompaction) run by the time loop with a
// checkpoint every compaction_checkpoint_every steps, so that a killed compaction resumes.
#include <fstream>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/paper.hpp"
#include "core/seconds_since.hpp"
#include "dem/packing.hpp"
#include "shear/checkpoint.hpp"
#include "shear/grains_io.hpp"
#include "shear/phases.hpp"
#include "shear/time_loop.hpp"

namespace shearperm::shear {
namespace {

namespace fs = std::filesystem;

// RUN/compaction.bin: magic, fingerprint, f64 wall time so far, the loop's state, the World's
const char* const kMagic = "SPCOMPK1";
const char* const kHint = "delete RUN/compaction.bin to compact afresh";

void save(const fs::path& path, std::uint64_t print, double wall, const dem::IsotropicCompaction& c, const dem::World& w) {
  write_checkpoint(path, kMagic, print, [&](std::ostream& os) {
    os.write(reinterpret_cast<const char*>(&wall), sizeof wall);
    c.save(os);
    w.save(os);
  });
}

/// Restores the compaction and its World; returns the wall time spent before the checkpoint.
double load(const fs::path& path, std::uint64_t print, dem::IsotropicCompaction& c, dem::World& w) {
  double wall = 0;
  read_checkpoint(
      path, kMagic, print,
      [&](std::istream& is) {
        if (!is.read(reinterpret_cast<char*>(&wall), sizeof wall)) throw std::runtime_error("checkpoint truncated");
        c.load(is);
        w.load(is);
      },
      kHint);
  return wall;
}

/// The compaction's checkpoint after every `every` steps (none once it has finished: its result follows).
class CompactionCheckpoint : public Observer {
public:
  CompactionCheckpoint(const Experiment& x, const dem::IsotropicCompaction& c, const dem::World& w, long every, double wall_before)
      : x_(x), c_(c), w_(w), every_(every), wall_before_(wall_before) {}
  void after_step(long step) override {
    if (step % every_ != 0 || step == last_ || c_.finished()) return;
    save(x_.run.compaction_checkpoint(), x_.fingerprint, wall_before_ + seconds_since(x_.start), c_, w_);
    last_ = step;
  }

private:
  const Experiment& x_;
  const dem::IsotropicCompaction& c_;
  const dem::World& w_;
  long every_, last_ = -1;
  double wall_before_;
};

dem::CompactionSettings settings_with_progress(Experiment& x) {
  dem::CompactionSettings cs = x.scene.compaction;
  cs.progress = [&x](const dem::CompactionSettings::Progress& p) {
    if (p.step % 1000 == 0)
      x.progress(fmt::format("shear: compaction step {} ({}), solid fraction {:.4f}, mean stress {:.0f} Pa, unbalanced {:.1e}, kinetic/elastic {:.1e}",
                             p.step, p.phase, p.solid_fraction, p.mean_stress, p.unbalanced, p.kinetic_to_elastic));
  };
  return cs;
}

nlohmann::json record(const Experiment& x, const dem::World& w, const dem::CompactionResult& r, double wall) {
  const dem::ShearScene& sc = x.scene;
  const PeriodicBox& b = w.box();
  std::vector<double> diameters;
  for (double r : w.particles().radius) diameters.push_back(2 * r);
  return {{"grains", w.particles().size()},
          {"gradation", {{"distribution", to_json(summarize(sc.psd))}, {"sample", to_json(summarize_sample(diameters))}}},
          {"steps", r.steps},
          {"phase_steps", {{"gas", r.gas_steps}, {"approach", r.approach_steps}, {"relax", r.relax_steps}}},
          {"restrains", r.restrains},
          {"dt", w.dt()},
          {"mean_stress", r.mean_stress},
          {"stress_diagonal", {r.stress(0, 0), r.stress(1, 1), r.stress(2, 2)}},
          {"stress_anisotropy", r.largest_stress_deviation},
          {"porosity", 1 - r.solid_fraction},
          {"coordination", r.network.coordination},
          {"mechanical_coordination", r.network.mechanical_coordination},
          {"rattler_fraction", r.network.rattler_fraction},
          {"unbalanced_force", r.unbalanced},
          {"kinetic_to_elastic", r.kinetic_to_elastic},
          {"inertial_number", sc.compaction_inertial_number},
          {"quasi_static_rate", sc.compaction.quasi_static_rate},
          {"cell", {b.length(0), b.length(1), b.length(2)}},
          {"paper",
           {{"porosity", paper::value("compacted_porosity")}, {"coordination", paper::value("compacted_coordination")}, {"mean_stress", paper::value("mean_stress")}}},
          {"wall_s", wall}};
}

}  // namespace

nlohmann::json compact(Experiment& x) {
  const dem::ShearScene& sc = x.scene;
  const PeriodicBox cell = sc.sparse_cell();
  dem::Particles sparse = dem::sparse_random_packing(sc.psd, cell, sc.sparse_solid_fraction, 0, sc.material.density, sc.seed);
  dem::Material frictionless = sc.material;
  frictionless.friction = 0;  // the paper's compaction (Sect. 2.1.2, after Thornton 2000)
  dem::World w(sparse, {frictionless}, {}, cell, sc.settings);
  voxel::write_particles_csv(x.run.sparse(), packing_of(w));
  write_file_atomic(x.run.scene(), [&](std::ostream& os) { os << resolved_scene(sc, x.overrides, w.dt()).dump(1) << "\n"; });
  dem::IsotropicCompaction c(w, settings_with_progress(x));
  const bool resuming = x.resume && fs::exists(x.run.compaction_checkpoint());
  const double wall_before = resuming ? load(x.run.compaction_checkpoint(), x.fingerprint, c, w) : 0.0;
  const long every = sc.compaction_checkpoint_every > 0 ? sc.compaction_checkpoint_every : dem::kCompactionCheckpointEvery;
  CompactionCheckpoint checkpoint(x, c, w, every, wall_before);
  run_loop([&] { return c.finished(); }, [&] { c.advance(); return c.steps(); }, {&checkpoint});
  const dem::CompactionResult r = c.finish();
  x.progress.done();
  if (!r.reached)
    throw RuntimeError(sc.source + fmt::format(": the compaction reached no equilibrium within {} steps (unbalanced force {:.2e}, kinetic/elastic {:.2e}, "
                                               "largest normal stress error {:.2f}%); raise compaction.max_steps",
                                               r.steps, r.unbalanced, r.kinetic_to_elastic, 100 * r.largest_stress_deviation));
  voxel::write_particles_csv(x.run.packing(), packing_of(w));
  const nlohmann::json out = record(x, w, r, wall_before + seconds_since(x.start));
  write_file_atomic(x.run.compaction(), [&](std::ostream& os) { os << out.dump(1) << "\n"; });
  std::error_code ec;
  fs::remove(x.run.compaction_checkpoint(), ec);
  return out;
}

}  // namespace shearperm::shear
