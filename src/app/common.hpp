#pragma once
// Shared pieces of the subcommands: registration, option parsing helpers, JSON output, error policy.
#include <filesystem>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <vector>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <optional>

#include "core/seconds_since.hpp"
#include "voxel/geometry.hpp"
#include "voxel/particles_io.hpp"

namespace shearperm::app {

/// Options every subcommand understands (given before or after the subcommand name).
struct GlobalOptions {
  int threads = 0;  // 0: OpenMP's default
  bool quiet = false;
};

/// One subcommand: its CLI11 node and what to run when it was chosen.
struct Subcommand {
  CLI::App* app = nullptr;
  std::function<void()> run;
};

Subcommand add_voxelize(CLI::App& root, const GlobalOptions& global);
Subcommand add_morph(CLI::App& root, const GlobalOptions& global);
Subcommand add_surface_reference(CLI::App& root, const GlobalOptions& global);
Subcommand add_sample_packing(CLI::App& root, const GlobalOptions& global);
Subcommand add_perm(CLI::App& root, const GlobalOptions& global);
Subcommand add_dem(CLI::App& root, const GlobalOptions& global);
Subcommand add_foam(CLI::App& root, const GlobalOptions& global);
Subcommand add_shear(CLI::App& root, const GlobalOptions& global);
Subcommand add_micro(CLI::App& root, const GlobalOptions& global);
Subcommand add_crosscheck_yade(CLI::App& root, const GlobalOptions& global);
Subcommand add_upscale(CLI::App& root, const GlobalOptions& global);
Subcommand add_fit_kc(CLI::App& root, const GlobalOptions& global);
Subcommand add_reproduce(CLI::App& root, const GlobalOptions& global);
Subcommand add_report(CLI::App& root, const GlobalOptions& global);

/// Runs args[0] (an absolute path) with the arguments, waits, returns its exit status (127 if it
/// could not start). When `stderr_file` is given its stderr goes there and its stdout to our
/// stderr (so that nothing but our JSON reaches stdout). Throws RuntimeError when
/// it cannot fork.
int run_program(const std::vector<std::string>& args, const std::filesystem::path& stderr_file = {});

/// `shearperm report OUT/` (cmd_report.cpp): report/generate.py on a campaign directory. Throws
/// InputError when the generator refuses OUT/ (it has named the stage to run on stderr) and
/// RuntimeError for any other failure.
void make_report(const std::filesystem::path& out, bool quiet);
/// A fingerprint of the report generator's source, so that a changed generator remakes the report.
std::string report_generator_fingerprint();

/// `shearperm shear` (cmd_shear.cpp): the simple shear run into `output`; returns summary.json's
/// object (compaction.json's with compaction_only). Throws InputError for bad scenes.
struct ShearOptions {
  std::string scene, output;
  std::vector<std::string> overrides;
  bool resume = false, compaction_only = false;
};
nlohmann::json run_shear(const ShearOptions& options, bool quiet);

/// The micro stage of a shear run (cmd_micro.cpp), also run at the end of `shear`.
struct MicroOptions {
  double from = 0.10, to = 0.12;  // snapshot strains of the increment (the paper's Fig. 8); else the last two
  double slab = 0;                // m, 0: D50
  double cell = 0;                // m, 0: 4 D50
  int bins = 18;
};
nlohmann::json analyse_shear_run(const std::filesystem::path& run, const MicroOptions& options);

/// Parses "x0,y0,z0,x1,y1,z1" (metres) for an option; throws InputError.
voxel::Box parse_box(const std::string& text, const std::string& option);

/// Where a packing is looked at: the box, the periodic axes and the periodic cell, each from its
/// option when given, else from the particle file's metadata ('# box:', '# periodic:'). Throws
/// InputError when there is no box at all.
struct PackingFrame {
  voxel::Box box;
  std::array<bool, 3> periodic{false, false, false};
  std::optional<voxel::Box> cell;
};
PackingFrame resolve_frame(const voxel::Packing& packing, const std::string& packing_path, const std::string& box_option,
                           const std::string& periodic_option, const std::string& cell_option);

/// Prints `result` on stdout and, when `out_path` is not empty, writes it there atomically.
void emit_json(const nlohmann::json& result, const std::string& out_path);

/// A run's identity for its checkpoints: the scene text, the overrides and the thread count.
std::uint64_t run_fingerprint(const std::string& scene, const std::vector<std::string>& overrides, int threads);
/// Writes `magic` (8 bytes), the fingerprint, then `body`, atomically and synced.
void write_checkpoint(const std::filesystem::path& path, const std::string& magic, std::uint64_t fingerprint,
                      const std::function<void(std::ostream&)>& body);
/// Checks the magic and the fingerprint, then lets `body` read the rest. Throws InputError naming
/// the file for another kind of file, another run, or a truncated one (body's runtime_error).
void read_checkpoint(const std::filesystem::path& path, const std::string& magic, std::uint64_t fingerprint,
                     const std::function<void(std::istream&)>& body);


}  // namespace shearperm::app
