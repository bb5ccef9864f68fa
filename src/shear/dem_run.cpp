#include "shear/dem_run.hpp"

#include <omp.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"
#include "core/seconds_since.hpp"
#include "dem/scene.hpp"
#include "shear/checkpoint.hpp"
#include "shear/run_dir.hpp"
#include "shear/time_loop.hpp"
#include "voxel/particles_io.hpp"

namespace shearperm::shear {
namespace {

namespace fs = std::filesystem;

// RUN/checkpoint.bin: magic, fingerprint, u64 length of history.csv, the World's state (format 2:
// it ends with the cell's stretch)
const char* const kMagic = "SPDEMCK2";
const char* const kHint = "delete RUN/checkpoint.bin to start afresh";

std::vector<std::array<double, 4>> read_packing_rows(const fs::path& path) {
  const voxel::Packing p = voxel::read_particles_csv(path);
  std::vector<std::array<double, 4>> rows;
  for (const auto& s : p.spheres) rows.push_back({s.x, s.y, s.z, s.r});
  return rows;
}

nlohmann::json vec_json(const dem::Vec3& v) { return {v[0], v[1], v[2]}; }

nlohmann::json energy_json(const dem::Energy& e) {
  return {{"kinetic", e.kinetic}, {"elastic", e.elastic}, {"friction", e.friction}, {"viscous", e.viscous},
          {"mass_damping", e.mass_damping}, {"external_work", e.external_work}, {"initial", e.initial}, {"balance", e.balance()}};
}

std::string history_row(const dem::World& w) {
  const dem::Energy e = w.energy();
  char line[512];
  std::snprintf(line, sizeof line, "%ld,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%zu\n", w.steps(), w.time(), e.kinetic, e.elastic,
                e.friction, e.viscous, e.mass_damping, e.external_work, e.balance(), w.touching());
  return line;
}

const char* const kHeader = "step,time,kinetic,elastic,friction,viscous,mass_damping,external_work,balance,contacts\n";

/// A history row every `every` steps and at the last; a checkpoint every `checkpoint_every` steps
/// before the last, after its row.
class EnergyHistory : public Observer {
public:
  EnergyHistory(const dem::World& w, const fs::path& checkpoint, std::uint64_t print, std::string& history, const fs::path& history_path, long every,
                long checkpoint_every, long total)
      : w_(w), checkpoint_(checkpoint), print_(print), history_(history), history_path_(history_path), every_(every), checkpoint_every_(checkpoint_every),
        total_(total) {}
  void after_step(long step) override {
    if (step % every_ == 0 || step == total_) history_ += history_row(w_);
    if (step % checkpoint_every_ != 0 || step >= total_) return;
    write_file_atomic(history_path_, [&](std::ostream& os) { os << history_; });
    const std::uint64_t bytes = history_.size();
    write_checkpoint(checkpoint_, kMagic, print_, [&](std::ostream& os) {
      os.write(reinterpret_cast<const char*>(&bytes), sizeof bytes);
      w_.save(os);
    });
  }

private:
  const dem::World& w_;
  fs::path checkpoint_;
  std::uint64_t print_;
  std::string& history_;
  fs::path history_path_;
  long every_, checkpoint_every_, total_;
};

/// history.csv's text as the checkpoint left it, the World restored.
std::string resume(const fs::path& checkpoint, const fs::path& history_path, dem::World& w, std::uint64_t print) {
  std::uint64_t bytes = 0;
  read_checkpoint(
      checkpoint, kMagic, print,
      [&](std::istream& is) {
        if (!is.read(reinterpret_cast<char*>(&bytes), sizeof bytes)) throw std::runtime_error("checkpoint truncated");
        w.load(is);
      },
      kHint);
  std::ifstream in(history_path, std::ios::binary);
  std::string history(static_cast<std::size_t>(bytes), '\0');
  if (!in.read(history.data(), static_cast<std::streamsize>(bytes)))
    throw InputError(history_path.string(), 0, "shorter than the checkpoint recorded", "delete the run directory to start afresh");
  return history;
}

std::unique_ptr<dem::World> build_world(const dem::Scene& scene) {
  try {
    return std::make_unique<dem::World>(scene.particles, scene.materials, scene.planes, scene.box, scene.settings, scene.bodies);
  } catch (const std::invalid_argument& e) {
    throw InputError(scene.source, 0, e.what());
  }
}

nlohmann::json summary_json(const dem::World& w, const dem::Scene& scene, double wall_s, double loop_s, long steps_run) {
  nlohmann::json contacts = nlohmann::json::array();
  for (const dem::ContactRecord& r : w.contact_records())
    contacts.push_back({{"i", r.i},
                        {"j", r.j >= 0 ? nlohmann::json(r.j) : nlohmann::json("plane:" + std::to_string(-1 - r.j))},
                        {"first_time", r.first_time},
                        {"duration", r.duration},
                        {"max_overlap", r.max_overlap},
                        {"max_normal_force", r.max_normal_force}});
  nlohmann::json particles = nlohmann::json::array();
  for (std::size_t id = 0; id < w.particles().size(); ++id) {
    const std::size_t i = w.index_of(id);
    particles.push_back({{"id", id},
                         {"position", vec_json(w.particles().position[i])},
                         {"velocity", vec_json(w.synchronized_velocity(i))},
                         {"angular_velocity", vec_json(w.synchronized_angular_velocity(i))}});
  }
  return {{"scene", scene.source},
          {"time", w.time()},
          {"steps", w.steps()},
          {"dt", w.dt()},
          {"critical_step", w.critical_step()},
          {"tangential", scene.settings.tangential == dem::TangentialModel::mindlin ? "mindlin" : "thornton-randall"},
          {"energy", energy_json(w.energy())},
          {"wall_s", wall_s},
          {"loop_s", loop_s},
          {"particle_steps_per_s", loop_s > 0 ? static_cast<double>(w.particles().size()) * static_cast<double>(steps_run) / loop_s : 0.0},
          {"contacts", contacts},
          {"particles", particles}};
}

}  // namespace

nlohmann::json run_dem_scene(const DemRequest& r) {
  const auto start = std::chrono::steady_clock::now();
  const dem::Scene scene = dem::load_scene(r.scene, r.overrides, read_packing_rows);
  const RunDir run(r.run);  // a `dem` run uses summary.json, history.csv and checkpoint.bin of the layout
  run.create();
  const std::unique_ptr<dem::World> world = build_world(scene);
  dem::World& w = *world;
  const long total = static_cast<long>(std::ceil(scene.duration / w.dt() - 1e-9));
  const long history_every = scene.history_every > 0 ? scene.history_every : std::max(1L, total / 1000);
  const long checkpoint_every = scene.checkpoint_every > 0 ? scene.checkpoint_every : std::max(1L, total / 20);
  const fs::path history_path = run.history(), checkpoint_path = run.checkpoint();
  const std::uint64_t print = run_fingerprint(r.scene, r.overrides, omp_get_max_threads());
  std::string history = r.resume && fs::exists(checkpoint_path) ? resume(checkpoint_path, history_path, w, print) : kHeader + history_row(w);

  const long first = w.steps();
  const auto loop_start = std::chrono::steady_clock::now();
  Progress progress(!r.quiet);
  StabilityCheck stability(w, 100, scene.source);
  EnergyHistory rows(w, checkpoint_path, print, history, history_path, history_every, checkpoint_every, total);
  ProgressLine line(progress, 1000, [&](long step) { return fmt::format("dem: step {} of {} (t = {:.3e} s)", step, total, w.time()); });
  run_loop([&] { return w.steps() >= total; }, [&] { w.step(); return w.steps(); }, {&stability, &rows, &line});
  progress.done();
  const double loop_s = seconds_since(loop_start);
  w.check_stability();
  const double wall = seconds_since(start);
  write_file_atomic(history_path, [&](std::ostream& os) { os << history; });
  const nlohmann::json summary = summary_json(w, scene, wall, loop_s, w.steps() - first);
  write_file_atomic(run.summary(), [&](std::ostream& os) { os << summary.dump(1) << "\n"; });
  std::error_code ec;
  fs::remove(checkpoint_path, ec);
  nlohmann::json brief = summary;
  brief.erase("contacts"), brief.erase("particles");
  brief["particles"] = w.particles().size();
  brief["contacts_recorded"] = summary["contacts"].size();
  brief["run"] = r.run.string();
  return brief;
}

}  // namespace shearperm::shear
