// shearperm dem SCENE.toml -o RUN/ [--set section.key=value ...] [--resume]
// Runs a verification scene and writes RUN/summary.json (contacts, particles, energy), RUN/history.csv
// (energy terms over time) and RUN/checkpoint.bin (for --resume, removed when the run completes).
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "common.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "dem/scene.hpp"

namespace shearperm::app {
namespace {

namespace fs = std::filesystem;

struct DemOptions {
  std::string scene, output;
  std::vector<std::string> overrides;
  bool resume = false;
};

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

void save_checkpoint(const fs::path& path, const dem::World& w, std::uint64_t fingerprint, std::uint64_t history_bytes) {
  write_checkpoint(path, "SPDEMCK1", fingerprint, [&](std::ostream& os) {
    os.write(reinterpret_cast<const char*>(&history_bytes), sizeof history_bytes);
    w.save(os);
  });
}

/// Restores `w` from the checkpoint; returns the length of history.csv it was written with.
std::uint64_t load_checkpoint(const fs::path& path, dem::World& w, std::uint64_t fingerprint) {
  std::uint64_t history_bytes = 0;
  read_checkpoint(path, "SPDEMCK1", fingerprint, [&](std::istream& is) {
    if (!is.read(reinterpret_cast<char*>(&history_bytes), sizeof history_bytes)) throw std::runtime_error("checkpoint truncated");
    w.load(is);
  });
  return history_bytes;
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

Subcommand add_dem(CLI::App& root, const GlobalOptions& global) {
  auto opt = std::make_shared<DemOptions>();
  CLI::App* cmd = root.add_subcommand("dem", "run a DEM verification scene (TOML): Hertz-Mindlin contacts, leap-frog");
  cmd->add_option("scene", opt->scene, "scene file SCENE.toml")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->output, "run directory RUN/ (summary.json, history.csv, checkpoint.bin)")->required();
  cmd->add_option("--set", opt->overrides, "override a scene key, e.g. --set run.duration=1e-3 or --set material[0].friction=0.3");
  cmd->add_flag("--resume", opt->resume, "continue from RUN/checkpoint.bin (same scene, --set and threads): the same history as an uninterrupted run");
  return {cmd, [opt, &global] {
    const auto start = std::chrono::steady_clock::now();
    dem::Scene scene = dem::load_scene(opt->scene, opt->overrides, read_packing_rows);
    const fs::path run_dir(opt->output);
    std::error_code ec;
    fs::create_directories(run_dir, ec);
    if (ec) throw InputError(run_dir.string(), 0, "cannot create the run directory: " + ec.message(), "choose a writable -o");
    std::unique_ptr<dem::World> world;
    try {
      world = std::make_unique<dem::World>(scene.particles, scene.materials, scene.planes, scene.box, scene.settings, scene.bodies);
    } catch (const std::invalid_argument& e) {
      throw InputError(scene.source, 0, e.what());
    }
    dem::World& w = *world;
    const long total = static_cast<long>(std::ceil(scene.duration / w.dt() - 1e-9));
    const long history_every = scene.history_every > 0 ? scene.history_every : std::max(1L, total / 1000);
    const long checkpoint_every = scene.checkpoint_every > 0 ? scene.checkpoint_every : std::max(1L, total / 20);
    const fs::path history_path = run_dir / "history.csv", checkpoint_path = run_dir / "checkpoint.bin";
    const std::uint64_t fingerprint = run_fingerprint(opt->scene, opt->overrides, omp_get_max_threads());

    std::string history = "step,time,kinetic,elastic,friction,viscous,mass_damping,external_work,balance,contacts\n";
    if (opt->resume && fs::exists(checkpoint_path)) {
      const std::uint64_t bytes = load_checkpoint(checkpoint_path, w, fingerprint);
      std::ifstream in(history_path, std::ios::binary);
      history.assign(static_cast<std::size_t>(bytes), '\0');
      if (!in.read(history.data(), static_cast<std::streamsize>(bytes)))
        throw InputError(history_path.string(), 0, "shorter than the checkpoint recorded", "delete the run directory to start afresh");
    } else {
      history += history_row(w);
    }
    const long first = w.steps();
    const auto loop_start = std::chrono::steady_clock::now();
    const bool progress = !global.quiet && ::isatty(STDERR_FILENO) == 1;
    for (long s = w.steps(); s < total; ++s) {
      w.step();
      if (w.steps() % 100 == 0) {
        try {
          w.check_stability();
        } catch (const std::runtime_error& e) {
          throw RuntimeError(scene.source + ": " + e.what());
        }
      }
      if (w.steps() % history_every == 0 || w.steps() == total) history += history_row(w);
      if (w.steps() % checkpoint_every == 0 && w.steps() < total) {
        write_file_atomic(history_path, [&](std::ostream& os) { os << history; });
        save_checkpoint(checkpoint_path, w, fingerprint, history.size());
      }
      if (progress && w.steps() % 1000 == 0) {
        std::fprintf(stderr, "\rdem: step %ld of %ld (t = %.3e s)   ", w.steps(), total, w.time());
        std::fflush(stderr);
      }
    }
    if (progress) std::fputc('\n', stderr);
    const double loop_s = seconds_since(loop_start);
    w.check_stability();
    const double wall = seconds_since(start);
    write_file_atomic(history_path, [&](std::ostream& os) { os << history; });
    const nlohmann::json summary = summary_json(w, scene, wall, loop_s, w.steps() - first);
    write_file_atomic(run_dir / "summary.json", [&](std::ostream& os) { os << summary.dump(1) << "\n"; });
    fs::remove(checkpoint_path, ec);
    nlohmann::json brief = summary;
    brief.erase("contacts"), brief.erase("particles");
    brief["particles"] = w.particles().size();
    brief["contacts_recorded"] = summary["contacts"].size();
    brief["run"] = run_dir.string();
    emit_json(brief, "");
  }};
}

}  // namespace shearperm::app
