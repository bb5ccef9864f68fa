// shearperm shear SCENE.toml -o RUN/ [--set section.key=value ...] [--resume]
// The paper's simple shear test in its phases: packing, frictionless isotropic compaction,
// platens and settling under the vertical servo, shear to the final strain, then the micro stage
// (profiles, fabric, band.json). Writes RUN/packing.csv (compacted), compaction.json, history.csv,
// snapshots/, summary.json, and RUN/checkpoint.bin while shearing (for --resume).
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "common.hpp"
#include "core/atomic_file.hpp"
#include "core/code_version.hpp"
#include "core/csv_table.hpp"
#include "core/error.hpp"
#include "pipeline/campaign_settings.hpp"
#include "pipeline/stage_ledger.hpp"
#include <fmt/format.h>
#include "dem/shear_scene.hpp"
#include "shear_output.hpp"

namespace shearperm::app {
namespace {

namespace fs = std::filesystem;

/// Progress on stderr: rewritten in place on a terminal; otherwise (a log file, a batch job) one
/// line every 30 s, so that long runs in the background still show where they are.
struct Progress {
  bool on = false;
  bool tty = false;
  mutable std::chrono::steady_clock::time_point last{};
  void operator()(const std::string& line) const {
    if (!on) return;
    if (tty) {
      std::fprintf(stderr, "\r%s   ", line.c_str());
    } else {
      const auto now = std::chrono::steady_clock::now();
      if (last != std::chrono::steady_clock::time_point{} && now - last < std::chrono::seconds(30)) return;
      last = now;
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
  }
  void done() const {
    if (on && tty) std::fputc('\n', stderr);
  }
};

voxel::Packing packing_of(const dem::World& w) {
  voxel::Packing out;
  const PeriodicBox& b = w.box();
  out.box = voxel::Box{{b.lo[0], b.lo[1], b.lo[2]}, {b.hi[0], b.hi[1], b.hi[2]}};
  out.periodic = {true, true, true};
  for (std::size_t id = 0; id < w.particles().size(); ++id) {
    const std::size_t i = w.index_of(id);
    const dem::Vec3& x = w.particles().position[i];
    out.spheres.push_back({x[0], x[1], x[2], w.particles().radius[i]});
  }
  return out;
}

const char* name_of(dem::TangentialModel m) { return m == dem::TangentialModel::mindlin ? "mindlin" : "thornton-randall"; }

/// Every setting the run uses, resolved (defaults, --set, derived rates, the time step), for the
/// cross-checking codes (yade_scripts/) and the record.
nlohmann::json resolved_scene(const dem::ShearScene& sc, const std::vector<std::string>& overrides, double dt) {
  const dem::Material& m = sc.material;
  const dem::CompactionSettings& c = sc.compaction;
  const dem::ShearSettings& sh = sc.shear;
  const dem::Settings& st = sc.settings;
  const char* components = st.damping.normal && st.damping.tangential ? "normal+tangential" : st.damping.normal ? "normal" : st.damping.tangential ? "tangential" : "none";
  return {{"scene", sc.source},
          {"overrides", overrides},
          {"threads", omp_get_max_threads()},
          {"material", {{"name", m.name}, {"shear_modulus", m.shear_modulus}, {"young", 2 * m.shear_modulus * (1 + m.poisson)}, {"poisson", m.poisson},
                        {"density", m.density}, {"friction", m.friction}, {"damping", m.damping}}},
          {"packing", {{"d50", sc.psd.d50}, {"d10", sc.psd.quantile_by_volume(0.1)}, {"sigma_ln", sc.psd.sigma_ln}, {"size", {sc.size[0], sc.size[1], sc.size[2]}},
                       {"sparse_solid_fraction", sc.sparse_solid_fraction}, {"seed", sc.seed}}},
          {"compaction", {{"mean_stress", c.target_mean_stress}, {"gas_rate", c.gas_rate}, {"quasi_static_from", c.quasi_static_from},
                          {"inertial_number", sc.compaction_inertial_number}, {"quasi_static_rate", c.quasi_static_rate}, {"gain", c.gain},
                          {"max_unbalanced", c.max_unbalanced}, {"max_kinetic_to_elastic", c.max_kinetic_to_elastic},
                          {"stress_tolerance", c.stress_tolerance}, {"measure_every", c.measure_every}, {"max_steps", c.max_steps},
                          {"hold_steps", c.hold_steps}, {"fire_max_step", c.fire_max_step},
                          {"relax", dem::CompactionSettings::name(c.relax)},
                          {"relax_gain", c.relax_gain}, {"early_restrain", c.early_restrain},
                          {"drift_limit", c.drift_limit}, {"aim_fraction", c.aim_fraction}}},
          {"shear", {{"vertical_stress", sh.vertical_stress}, {"inertial_number", sc.inertial_number}, {"shear_rate", sh.shear_rate},
                     {"strain", sc.final_strain}, {"platen_thickness", sh.platen_thickness}, {"snapshot_every", sc.snapshot_every},
                     {"ramp_strain", sh.ramp_strain}, {"servo_gain", sh.servo_gain}, {"integral_fraction", sh.integral_fraction},
                     {"stiffness_every", sh.stiffness_every}, {"settle_tolerance", sc.settle_tolerance}, {"settle_hold", sc.settle_hold}}},
          {"run", {{"dt", dt}, {"safety", st.safety}, {"tangential", name_of(st.tangential)}, {"damping_components", components},
                   {"damping_mass", st.damping_mass == dem::DampingMass::reduced ? "reduced" : "lighter"}, {"mass_damping", st.mass_damping},
                   {"skin", st.skin}}}};
}

/// Phase 1-2: sparse random grains (RUN/sparse.csv) compacted without friction to static
/// equilibrium at the target stress; the compacted assembly goes to RUN/packing.csv (17 digits:
/// read back bit for bit by --resume).
nlohmann::json compact(const dem::ShearScene& sc, const std::vector<std::string>& overrides, const fs::path& run_dir, const Progress& progress) {
  const PeriodicBox cell = sc.sparse_cell();
  dem::Particles sparse = dem::sparse_random_packing(sc.psd, cell, sc.sparse_solid_fraction, 0, sc.material.density, sc.seed);
  dem::Material frictionless = sc.material;
  frictionless.friction = 0;  // the paper's compaction (Sect. 2.1.2, after Thornton 2000)
  dem::World w(sparse, {frictionless}, {}, cell, sc.settings);
  voxel::write_particles_csv(run_dir / "sparse.csv", packing_of(w));
  write_file_atomic(run_dir / "scene.json", [&](std::ostream& os) { os << resolved_scene(sc, overrides, w.dt()).dump(1) << "\n"; });
  dem::CompactionSettings cs = sc.compaction;
  cs.progress = [&](const dem::CompactionSettings::Progress& p) {
    if (p.step % 1000 == 0)
      progress(fmt::format("shear: compaction step {} ({}), solid fraction {:.4f}, mean stress {:.0f} Pa, unbalanced {:.1e}, kinetic/elastic {:.1e}",
                           p.step, p.phase, p.solid_fraction, p.mean_stress, p.unbalanced, p.kinetic_to_elastic));
  };
  const auto start = std::chrono::steady_clock::now();
  const dem::CompactionResult r = dem::compact_isotropic(w, cs);
  progress.done();
  if (!r.reached)
    throw RuntimeError(sc.source + fmt::format(": the compaction reached no equilibrium within {} steps (unbalanced force {:.2e}, kinetic/elastic {:.2e}, "
                                               "largest normal stress error {:.2f}%); raise compaction.max_steps",
                                               r.steps, r.unbalanced, r.kinetic_to_elastic, 100 * r.largest_stress_deviation));
  voxel::write_particles_csv(run_dir / "packing.csv", packing_of(w));
  const PeriodicBox& b = w.box();
  return {{"grains", w.particles().size()},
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
          {"paper", {{"porosity", 0.337}, {"coordination", 5.52}, {"mean_stress", 416e3}}},
          {"wall_s", seconds_since(start)}};
}

/// The compacted grains as the shear phase builds them, from RUN/packing.csv (fresh runs too, so
/// that a resumed run starts from the very same numbers).
std::pair<dem::Particles, PeriodicBox> read_compacted(const fs::path& path, const dem::ShearScene& sc) {
  const voxel::Packing pk = voxel::read_particles_csv(path);
  if (!pk.box) throw InputError(path.string(), 0, "no '# box:' line", "delete the run directory to start afresh");
  dem::Particles p;
  for (const voxel::Sphere& s : pk.spheres) p.add(dem::Vec3(s.x, s.y, s.z), s.r, 0, sc.material.density);
  PeriodicBox cell;
  cell.lo = dem::Vec3(pk.box->lo[0], pk.box->lo[1], pk.box->lo[2]);
  cell.hi = dem::Vec3(pk.box->hi[0], pk.box->hi[1], pk.box->hi[2]);
  cell.periodic = {true, true, true};
  return {p, cell};
}

struct Checkpoint {
  std::uint64_t history_bytes = 0;
  std::int64_t next_snapshot = 0;
  double wall_before = 0;
};

void save_checkpoint(const fs::path& path, const dem::SimpleShear& sh, std::uint64_t print, const Checkpoint& c) {
  write_checkpoint(path, "SPSHEAR1", print, [&](std::ostream& os) {
    os.write(reinterpret_cast<const char*>(&c), sizeof c);
    sh.save(os);
  });
}

Checkpoint load_checkpoint(const fs::path& path, dem::SimpleShear& sh, std::uint64_t print) {
  Checkpoint c;
  read_checkpoint(path, "SPSHEAR1", print, [&](std::istream& is) {
    if (!is.read(reinterpret_cast<char*>(&c), sizeof c)) throw std::runtime_error("checkpoint truncated");
    sh.load(is);
  });
  return c;
}

/// Peak and residual strength from history.csv: φ = atan(τ/σ_yy) (the paper's 33.6° = atan(277/416)).
nlohmann::json strength(const fs::path& history_path, double final_strain) {
  const CsvTable h = read_csv_table(history_path);
  const auto& strain = h.column("strain");
  const auto& ratio = h.column("stress_ratio");
  const auto& dilation = h.column("volumetric_strain");
  const auto& servo = h.column("platen_sigma_yy");
  std::size_t peak = 0;
  for (std::size_t k = 0; k < h.rows(); ++k)
    if (ratio[k] > ratio[peak]) peak = k;
  // residual: the mean over the last quarter of the strain (the paper's residual holds from 9% to 20%)
  double sum = 0, n = 0, servo_error = 0;
  for (std::size_t k = 0; k < h.rows(); ++k) {
    if (strain[k] >= 0.75 * final_strain) sum += ratio[k], n += 1;
    if (strain[k] >= 0.01) servo_error = std::max(servo_error, std::abs(servo[k] / h.number("vertical_stress") - 1));
  }
  const double residual = n > 0 ? sum / n : ratio.back();
  double max_dilation = 0;
  for (double d : dilation) max_dilation = std::max(max_dilation, d);
  const double deg = 180 / M_PI;
  return {{"peak_stress_ratio", ratio[peak]},
          {"peak_friction_angle_deg", std::atan(ratio[peak]) * deg},
          {"peak_strain", strain[peak]},
          {"residual_stress_ratio", residual},
          {"residual_friction_angle_deg", std::atan(residual) * deg},
          {"residual_strain_range", {0.75 * final_strain, final_strain}},
          {"max_volumetric_strain", max_dilation},
          {"final_volumetric_strain", dilation.back()},
          {"servo_max_error_after_1pct", servo_error},
          {"paper", {{"peak_friction_angle_deg", 33.6}, {"peak_strain", 0.044}, {"residual_friction_angle_deg", 22.2}}}};
}

/// The hashes of the code the shear ran (core/code_version.hpp): with the scene's fingerprint, what
/// lets `reproduce` adopt this run.
nlohmann::json shear_code() {
  nlohmann::json code = nlohmann::json::object();
  for (const char* unit : {"core", "dem", "micro", "shear", "particles_io"}) code[unit] = unit_hash(source_hashes(), unit);
  return code;
}

}  // namespace

nlohmann::json run_shear(const ShearOptions& opt, bool quiet) {
  const auto start = std::chrono::steady_clock::now();
  const dem::ShearScene sc = dem::load_shear_scene(opt.scene, opt.overrides);
  const fs::path run(opt.output);
  std::error_code ec;
  fs::create_directories(run, ec);
  if (ec) throw InputError(run.string(), 0, "cannot create the run directory: " + ec.message(), "choose a writable -o");
  const Progress progress{!quiet, ::isatty(STDERR_FILENO) == 1};
  const std::uint64_t print = run_fingerprint(opt.scene, opt.overrides, omp_get_max_threads());
  const fs::path checkpoint = run / "checkpoint.bin", history_path = run / "history.csv";
  const bool resuming = opt.resume && fs::exists(checkpoint);
  // a run stopped after its compaction (or --compaction-only) continues from RUN/packing.csv, which
  // is what the shear reads in an uninterrupted run too
  const bool compacted = opt.resume && !resuming && !opt.compaction_only && fs::exists(run / "compaction.json") && fs::exists(run / "packing.csv");

  nlohmann::json compaction;
  if (compacted) {
    std::ifstream in(run / "compaction.json");
    compaction = nlohmann::json::parse(in, nullptr, false);
    if (!compaction.is_object()) throw InputError((run / "compaction.json").string(), 0, "unreadable", "delete the run directory to start afresh");
  } else if (!resuming) {
    try {
      compaction = compact(sc, opt.overrides, run, progress);
    } catch (const std::invalid_argument& e) {
      throw InputError(sc.source, 0, e.what());
    }
    write_file_atomic(run / "compaction.json", [&](std::ostream& os) { os << compaction.dump(1) << "\n"; });
    if (opt.compaction_only) {
      compaction["run"] = run.string();
      return compaction;
    }
  } else {
    std::ifstream in(run / "compaction.json");
    compaction = nlohmann::json::parse(in, nullptr, false);
  }
  auto [grains, cell] = read_compacted(run / "packing.csv", sc);
  std::unique_ptr<dem::SimpleShear> shear;
  try {
    shear = std::make_unique<dem::SimpleShear>(grains, std::vector<dem::Material>{sc.material}, cell, sc.settings, sc.shear);
  } catch (const std::invalid_argument& e) {
    throw InputError(sc.source, 0, e.what());
  }
  dem::SimpleShear& sh = *shear;
  const double rate_dt = sc.shear.shear_rate * sh.world().dt();  // strain per step
  const long history_every = sc.history_every > 0 ? sc.history_every : std::max(1L, std::lround(1e-3 / rate_dt));
  const long checkpoint_every = sc.checkpoint_every > 0 ? sc.checkpoint_every : std::max(1L, std::lround(1e-2 / rate_dt));
  const std::string meta = "# vertical_stress: " + std::to_string(sc.shear.vertical_stress) + "\n# shear_rate: " + std::to_string(sc.shear.shear_rate) + "\n";

  std::string history;
  Checkpoint state;
  if (resuming) {
    state = load_checkpoint(checkpoint, sh, print);
    std::ifstream in(history_path, std::ios::binary);
    history.assign(static_cast<std::size_t>(state.history_bytes), '\0');
    if (!in.read(history.data(), static_cast<std::streamsize>(state.history_bytes)))
      throw InputError(history_path.string(), 0, "shorter than the checkpoint recorded", "delete the run directory to start afresh");
  } else {
    const bool settled = sh.settle(sc.settle_tolerance, sc.settle_hold, 50 * sc.settle_hold + 100000);
    if (!settled) throw RuntimeError(sc.source + ": the vertical servo did not settle the platen; lower shear.servo_gain");
    IntervalMean start_row;
    history = meta + history_header() + history_row(sh, start_row, 0.0);
    write_snapshot(run, sh, 0.0, sc.psd.d50);
    state.next_snapshot = 1;
  }
  const auto loop_start = std::chrono::steady_clock::now();
  const long first_step = sh.world().steps();
  const auto wall = [&] { return state.wall_before + seconds_since(start); };
  const auto label = [&](std::int64_t k) { return static_cast<double>(k) * sc.snapshot_every; };
  // rows are means over their interval (IntervalMean); checkpoints follow a row, so that no
  // partial interval needs saving
  const long sample_every = std::max(1L, history_every / 10);
  IntervalMean interval;
  long last_checkpoint = sh.shear_steps();
  while (sh.strain() < sc.final_strain) {
    sh.step();
    const long step = sh.shear_steps();
    if (step % 1000 == 0) {
      try {
        sh.world().check_stability();
      } catch (const std::runtime_error& e) {
        throw RuntimeError(sc.source + ": " + e.what());
      }
    }
    interval.add_platen(sh.platen_normal_stress(), sh.platen_shear_stress());
    if (step % sample_every == 0) interval.add(measure(sh));
    const bool snapshot = sh.strain() >= label(state.next_snapshot) - 1e-12 && label(state.next_snapshot) <= sc.final_strain + 1e-12;
    const bool row = step % history_every == 0 || snapshot || sh.strain() >= sc.final_strain;
    if (row) history += history_row(sh, interval, wall());
    if (snapshot) write_snapshot(run, sh, label(state.next_snapshot++), sc.psd.d50);
    if (row && step - last_checkpoint >= checkpoint_every && sh.strain() < sc.final_strain) {
      write_file_atomic(history_path, [&](std::ostream& os) { os << history; });
      Checkpoint c = state;
      c.history_bytes = history.size();
      c.wall_before = wall();
      save_checkpoint(checkpoint, sh, print, c);
      last_checkpoint = step;
    }
    if (step % 500 == 0)
      progress("shear: strain " + std::to_string(sh.strain()).substr(0, 6) + " of " + std::to_string(sc.final_strain).substr(0, 5) + ", step " +
               std::to_string(step));
  }
  progress.done();
  const double loop_s = seconds_since(loop_start);
  write_file_atomic(history_path, [&](std::ostream& os) { os << history; });
  const long steps_run = sh.world().steps() - first_step;
  nlohmann::json summary = {{"scene", sc.source},
                            {"grains", sh.world().particles().size()},
                            {"compaction", compaction},
                            {"dt", sh.world().dt()},
                            {"critical_step", sh.world().critical_step()},
                            {"inertial_number", sc.inertial_number},
                            {"shear_rate", sc.shear.shear_rate},
                            {"initial_height", sh.initial_height()},
                            {"final_strain", sh.strain()},
                            {"shear_steps", sh.shear_steps()},
                            {"strength", strength(history_path, sc.final_strain)},
                            {"wall_s", wall()},
                            {"shear_loop_s", loop_s},
                            {"seconds_per_step", steps_run > 0 ? loop_s / static_cast<double>(steps_run) : 0.0},
                            {"particle_steps_per_s", loop_s > 0 ? static_cast<double>(sh.world().particles().size() * static_cast<std::size_t>(steps_run)) / loop_s : 0.0},
                            {"threads", omp_get_max_threads()},
                            // the scene as run (overrides applied, [campaign] left out): lets `reproduce` adopt this run
                            {"scene_fingerprint", pipeline::fingerprint_of(pipeline::shear_scene_text(opt.scene, opt.overrides))},
                            {"code", shear_code()}};
  try {
    summary["band"] = analyse_shear_run(run, MicroOptions{});
  } catch (const std::exception& e) {
    summary["band"] = {{"error", e.what()}};  // too small an assembly or too little strain: the shear results still stand
  }
  write_file_atomic(run / "summary.json", [&](std::ostream& os) { os << summary.dump(1) << "\n"; });
  fs::remove(checkpoint, ec);
  summary["run"] = run.string();
  return summary;
}

Subcommand add_shear(CLI::App& root, const GlobalOptions& global) {
  auto opt = std::make_shared<ShearOptions>();
  CLI::App* cmd = root.add_subcommand("shear", "the paper's simple shear test: packing, compaction, platens, shear, snapshots, band");
  cmd->add_option("scene", opt->scene, "scene file SCENE.toml")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->output, "run directory RUN/")->required();
  cmd->add_option("--set", opt->overrides, "override a scene key, e.g. --set shear.strain=0.1");
  cmd->add_flag("--compaction-only", opt->compaction_only, "stop after the compaction (RUN/sparse.csv, scene.json, compaction.json, packing.csv)");
  cmd->add_flag("--resume", opt->resume, "continue from RUN/checkpoint.bin (same scene, --set and threads): the same history as an uninterrupted run; without a checkpoint, shear RUN/packing.csv of a finished compaction");
  return {cmd, [opt, &global] { emit_json(run_shear(*opt, global.quiet), ""); }};
}

}  // namespace shearperm::app
