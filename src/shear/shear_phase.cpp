// Phases 3-4 of the experiment: the platens settle under the vertical servo, then the shear
// (dem::SimpleShear) runs to the final strain in the time loop, observed by the stability check,
// the history recorder (rows and snapshots), the checkpoint and the progress line.
#include <omp.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <numeric>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/csv_table.hpp"
#include "core/error.hpp"
#include "core/hash.hpp"
#include "core/paper.hpp"
#include "core/seconds_since.hpp"
#include "shear/checkpoint.hpp"
#include "shear/grains_io.hpp"
#include "shear/history.hpp"
#include "shear/experiment.hpp"
#include "shear/phases.hpp"
#include "shear/profile_recorder.hpp"
#include "shear/snapshot.hpp"
#include "shear/time_loop.hpp"

namespace shearperm::shear {
namespace {

namespace fs = std::filesystem;

// RUN/checkpoint.bin: magic, fingerprint, State, the shear driver's and the World's state. Format 3:
// the driver's state ends with the servo's wave speed and bulk density (format 2 lacks them; format 1,
// before the compaction checkpoint, also the World's cell stretch)
const char* const kMagic = "SPSHEAR3";
const char* const kHint = "delete RUN/checkpoint.bin to shear again from RUN/packing.csv";

struct State {
  std::uint64_t history_bytes = 0;
  std::uint64_t profile_bytes = 0;  // of RUN/profile_history.csv (0: not recorded)
  std::int64_t next_snapshot = 0;
  double wall_before = 0;
};

/// The history rows and the snapshots: rows are means over their interval (IntervalMean), one every
/// history_every steps and at each snapshot and the end.
class HistoryRecorder : public Observer {
public:
  HistoryRecorder(const Experiment& x, const dem::SimpleShear& sh, std::string& history, State& state, long history_every)
      : x_(x), sh_(sh), history_(history), state_(state), history_every_(history_every), sample_every_(std::max(1L, history_every / 10)) {}
  void after_step(long step) override {
    const dem::ShearScene& sc = x_.scene;
    interval_.add_platen(sh_.platen_normal_stress(), sh_.platen_shear_stress());
    if (step % sample_every_ == 0) interval_.add(measure(sh_));
    const double next = label(state_.next_snapshot);
    const bool snapshot = sh_.strain() >= next - 1e-12 && next <= sc.final_strain + 1e-12;
    row_ = step % history_every_ == 0 || snapshot || sh_.strain() >= sc.final_strain;
    if (row_) history_ += history_row(sh_, interval_, wall());
    if (snapshot) write_snapshot(x_.run, sh_, label(state_.next_snapshot++), sc.psd.d50());
  }
  bool wrote_row() const { return row_; }
  double wall() const { return state_.wall_before + seconds_since(x_.start); }
  double label(std::int64_t k) const { return static_cast<double>(k) * x_.scene.snapshot_every; }

private:
  const Experiment& x_;
  const dem::SimpleShear& sh_;
  std::string& history_;
  State& state_;
  long history_every_, sample_every_;
  IntervalMean interval_;
  bool row_ = false;
};

/// RUN/profile_history.csv records (shear/profile_recorder.hpp), one every `every` steps (0: none).
class ProfileRecorder : public Observer {
public:
  ProfileRecorder(const dem::SimpleShear& sh, std::string& text, long every, int slabs) : sh_(sh), text_(text), every_(every), slabs_(slabs) {}
  void after_step(long step) override {
    if (every_ > 0 && step % every_ == 0) text_ += profile_rows(sh_, slabs_);
  }

private:
  const dem::SimpleShear& sh_;
  std::string& text_;
  long every_;
  int slabs_;
};

/// A checkpoint after a row (so that no partial interval needs saving) once checkpoint_every steps
/// have passed since the last, but not at the end.
class ShearCheckpoint : public Observer {
public:
  ShearCheckpoint(const Experiment& x, const dem::SimpleShear& sh, const std::string& history, const std::string& profiles, const State& state,
                  const HistoryRecorder& rows, long every)
      : x_(x), sh_(sh), history_(history), profiles_(profiles), state_(state), rows_(rows), every_(every), last_(sh.shear_steps()) {}
  void after_step(long step) override {
    if (!rows_.wrote_row() || step - last_ < every_ || sh_.strain() >= x_.scene.final_strain) return;
    write_file_atomic(x_.run.history(), [&](std::ostream& os) { os << history_; });
    if (!profiles_.empty()) write_file_atomic(x_.run.profile_history(), [&](std::ostream& os) { os << profiles_; });
    State s = state_;
    s.history_bytes = history_.size();
    s.profile_bytes = profiles_.size();
    s.wall_before = rows_.wall();
    write_checkpoint(x_.run.checkpoint(), kMagic, x_.fingerprint, [&](std::ostream& os) {
      os.write(reinterpret_cast<const char*>(&s), sizeof s);
      sh_.save(os);
    });
    last_ = step;
  }

private:
  const Experiment& x_;
  const dem::SimpleShear& sh_;
  const std::string& history_;
  const std::string& profiles_;
  const State& state_;
  const HistoryRecorder& rows_;
  long every_, last_;
};

std::unique_ptr<dem::SimpleShear> build_shear(const Experiment& x) {
  const dem::ShearScene& sc = x.scene;
  auto [grains, cell] = read_compacted(x.run.packing(), sc);
  try {
    return std::make_unique<dem::SimpleShear>(grains, std::vector<dem::Material>{sc.material}, cell, sc.settings, sc.shear);
  } catch (const std::invalid_argument& e) {
    throw InputError(sc.source, 0, e.what());
  }
}

/// The first `bytes` of `path` (a file the checkpoint recorded that many bytes of).
std::string prefix_of(const fs::path& path, std::uint64_t bytes) {
  std::string text(static_cast<std::size_t>(bytes), '\0');
  std::ifstream in(path, std::ios::binary);
  if (!in.read(text.data(), static_cast<std::streamsize>(bytes)))
    throw InputError(path.string(), 0, "shorter than the checkpoint recorded", "delete the run directory to start afresh");
  return text;
}

/// The state and the texts of history.csv and profile_history.csv as the checkpoint left them.
State resume_from_checkpoint(const Experiment& x, dem::SimpleShear& sh, std::string& history, std::string& profiles) {
  State state;
  read_checkpoint(
      x.run.checkpoint(), kMagic, x.fingerprint,
      [&](std::istream& is) {
        if (!is.read(reinterpret_cast<char*>(&state), sizeof state)) throw std::runtime_error("checkpoint truncated");
        sh.load(is);
      },
      kHint);
  history = prefix_of(x.run.history(), state.history_bytes);
  if (state.profile_bytes > 0) profiles = prefix_of(x.run.profile_history(), state.profile_bytes);
  return state;
}

/// Phase 3: the platens settle under the servo; the first row and the snapshot at strain 0.
State settle(const Experiment& x, dem::SimpleShear& sh, std::string& history) {
  const dem::ShearScene& sc = x.scene;
  const dem::SettleResult settled = sh.settle(sc.settle_tolerance, sc.settle_hold, 50 * sc.settle_hold + 100000);
  if (!settled.held)
    throw RuntimeError(fmt::format("{}: the vertical servo did not settle the platen: σ_yy is {:+.2f}% off {:.0f} Pa after {:.3g} s ({} steps), "
                                   "not within ±{:.2g}% for {} steps; {}",
                                   sc.source, 100 * settled.error, sc.shear.vertical_stress, settled.time, settled.steps, 100 * sc.settle_tolerance,
                                   sc.settle_hold,
                                   sc.shear.servo == dem::ServoLaw::impedance ? "raise shear.servo_impedance_factor or shear.servo_integral_round_trips"
                                                                              : "lower shear.servo_gain"));
  const std::string meta = "# vertical_stress: " + std::to_string(sc.shear.vertical_stress) + "\n# shear_rate: " + std::to_string(sc.shear.shear_rate) + "\n";
  IntervalMean start_row;
  history = meta + history_header() + history_row(sh, start_row, 0.0);
  write_snapshot(x.run, sh, 0.0, sc.psd.d50());
  return State{0, 0, 1, 0};
}

/// How much the stresses swing over the second half of the shear (10-20% on the default scenes): the
/// std/mean of Eq. 3's σ_yy and |σ_xy| over the history rows and their correlation (the paper holds
/// σ_yy constant; docs/validation.md, "What holds σ_yy's last few per cent").
nlohmann::json late_fluctuations(const CsvTable& h, double final_strain) {
  const auto &strain = h.column("strain"), &sigma_yy = h.column("sigma_yy"), &sigma_xy = h.column("sigma_xy");
  std::vector<double> syy, sxy;
  for (std::size_t k = 0; k < h.rows(); ++k)
    if (strain[k] >= 0.5 * final_strain) syy.push_back(sigma_yy[k]), sxy.push_back(std::abs(sigma_xy[k]));
  if (syy.size() < 3) return nullptr;
  const auto mean = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()); };
  const double my = mean(syy), mx = mean(sxy);
  double vy = 0, vx = 0, cxy = 0;
  for (std::size_t k = 0; k < syy.size(); ++k) vy += (syy[k] - my) * (syy[k] - my), vx += (sxy[k] - mx) * (sxy[k] - mx), cxy += (syy[k] - my) * (sxy[k] - mx);
  const double n = static_cast<double>(syy.size());
  return {{"strain_range", {0.5 * final_strain, final_strain}},
          {"rows", syy.size()},
          {"sigma_yy_std_over_mean", std::sqrt(vy / n) / my},
          {"abs_sigma_xy_std_over_mean", std::sqrt(vx / n) / mx},
          {"correlation", vx > 0 && vy > 0 ? cxy / std::sqrt(vx * vy) : 0.0}};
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
          {"late_fluctuations", late_fluctuations(h, final_strain)},
          {"paper",
           {{"peak_friction_angle_deg", paper::value("peak_friction_angle_deg")},
            {"peak_strain", paper::value("peak_strain")},
            {"residual_friction_angle_deg", paper::value("residual_friction_angle_deg")}}}};
}

}  // namespace

nlohmann::json settle_and_shear(Experiment& x, const nlohmann::json& compaction) {
  const dem::ShearScene& sc = x.scene;
  const std::unique_ptr<dem::SimpleShear> shear = build_shear(x);
  dem::SimpleShear& sh = *shear;
  const double rate_dt = sc.shear.shear_rate * sh.world().dt();  // strain per step
  const long history_every = sc.history_every > 0 ? sc.history_every : std::max(1L, std::lround(1e-3 / rate_dt));
  const long checkpoint_every = sc.checkpoint_every > 0 ? sc.checkpoint_every : std::max(1L, std::lround(1e-2 / rate_dt));
  std::string history, profiles;
  State state = x.resume && fs::exists(x.run.checkpoint()) ? resume_from_checkpoint(x, sh, history, profiles) : settle(x, sh, history);
  const int profile_slabs = sc.profile_slabs > 0 ? sc.profile_slabs : std::max(1, static_cast<int>(std::lround(sh.initial_height() / (2 * sc.psd.d50()))));
  if (sc.profile_every > 0 && profiles.empty()) profiles = profile_header();

  const auto loop_start = std::chrono::steady_clock::now();
  const long first_step = sh.world().steps();
  StabilityCheck stability(sh.world(), 1000, sc.source);
  HistoryRecorder rows(x, sh, history, state, history_every);
  ProfileRecorder profile(sh, profiles, sc.profile_every, profile_slabs);
  ShearCheckpoint checkpoint(x, sh, history, profiles, state, rows, checkpoint_every);
  ProgressLine progress(x.progress, 500, [&](long step) {
    return "shear: strain " + std::to_string(sh.strain()).substr(0, 6) + " of " + std::to_string(sc.final_strain).substr(0, 5) + ", step " + std::to_string(step);
  });
  run_loop([&] { return sh.strain() >= sc.final_strain; }, [&] { sh.step(); return sh.shear_steps(); }, {&stability, &rows, &profile, &checkpoint, &progress});
  x.progress.done();
  const double loop_s = seconds_since(loop_start);
  write_file_atomic(x.run.history(), [&](std::ostream& os) { os << history; });
  if (!profiles.empty()) write_file_atomic(x.run.profile_history(), [&](std::ostream& os) { os << profiles; });
  const long steps_run = sh.world().steps() - first_step;
  const std::string scene_text = dem::shear_scene_text(sc.source, x.overrides);
  return {{"scene", sc.source},
          {"grains", sh.world().particles().size()},
          {"compaction", compaction},
          {"dt", sh.world().dt()},
          {"critical_step", sh.world().critical_step()},
          {"inertial_number", sc.inertial_number},
          {"shear_rate", sc.shear.shear_rate},
          {"initial_height", sh.initial_height()},
          {"servo",
           {{"law", dem::name_of(sc.shear.servo)},
            {"wave_speed", sh.wave_speed()},
            {"impedance", sh.impedance()},
            {"servo_impedance", sh.servo_impedance()},
            {"round_trip_s", sh.wave_speed() > 0 ? 2 * sh.height() / sh.wave_speed() : 0.0}}},
          {"final_strain", sh.strain()},
          {"shear_steps", sh.shear_steps()},
          {"strength", strength(x.run.history(), sc.final_strain)},
          {"wall_s", rows.wall()},
          {"shear_loop_s", loop_s},
          {"seconds_per_step", steps_run > 0 ? loop_s / static_cast<double>(steps_run) : 0.0},
          {"particle_steps_per_s", loop_s > 0 ? static_cast<double>(sh.world().particles().size() * static_cast<std::size_t>(steps_run)) / loop_s : 0.0},
          {"threads", omp_get_max_threads()},
          // the scene as run (overrides applied, [campaign] left out), as pipeline::fingerprint_of
          // hashes it: lets `reproduce` adopt this run
          {"scene_fingerprint", fnv1a_hex(scene_text)},
          {"code", code_hashes()}};  // the code the run was made by: with the scene, what `reproduce` adopts
}

}  // namespace shearperm::shear
