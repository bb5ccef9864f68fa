// shearperm crosscheck-yade RUN/ [--strain S] [--yade-out DIR] [--reuse] [-o OUT.json]
// YADE on a finished shear run, side by side: runs yade_scripts/crosscheck.py (Debian's python3,
// which runs YADE's simple_shear.py on RUN/packing.csv with RUN/scene.json's settings) and passes
// its JSON and exit status through. The scripts are found in the source tree the binary was built
// from, or in SHEARPERM_YADE_SCRIPTS.
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "common.hpp"
#include "core/error.hpp"

namespace shearperm::app {
namespace {

namespace fs = std::filesystem;

struct CrosscheckOptions {
  std::string run, yade_out, output;
  double strain = 0;
  bool reuse = false;
};

fs::path scripts_dir() {
  if (const char* env = std::getenv("SHEARPERM_YADE_SCRIPTS")) return env;
  return fs::path(SHEARPERM_SOURCE_DIR) / "yade_scripts";
}

}  // namespace

Subcommand add_crosscheck_yade(CLI::App& root, const GlobalOptions&) {
  auto opt = std::make_shared<CrosscheckOptions>();
  CLI::App* cmd = root.add_subcommand("crosscheck-yade", "YADE's simple shear on a finished shear run's grains and settings, side by side (JSON)");
  cmd->add_option("run", opt->run, "a finished `shearperm shear` run directory RUN/")->required();
  cmd->add_option("--strain", opt->strain, "shear YADE to this strain (default: the run's)")->check(CLI::PositiveNumber);
  cmd->add_option("--yade-out", opt->yade_out, "YADE's run directory (default RUN/yade/)");
  cmd->add_flag("--reuse", opt->reuse, "take an existing YADE history in --yade-out instead of running YADE again");
  cmd->add_option("-o,--output", opt->output, "also write the comparison to this JSON file");
  return {cmd, [opt] {
    const fs::path run(opt->run);
    for (const char* name : {"scene.json", "packing.csv", "history.csv", "summary.json"})
      if (!fs::exists(run / name)) throw InputError((run / name).string(), 0, "missing", "give a finished `shearperm shear` run directory");
    const fs::path script = scripts_dir() / "crosscheck.py";
    if (!fs::exists(script)) throw RuntimeError(script.string() + ": not found; set SHEARPERM_YADE_SCRIPTS to the yade_scripts/ folder");
    std::vector<std::string> args{"/usr/bin/python3", script.string(), opt->run};
    if (opt->strain > 0) args.insert(args.end(), {"--strain", std::to_string(opt->strain)});
    if (!opt->yade_out.empty()) args.insert(args.end(), {"--yade-out", opt->yade_out});
    if (opt->reuse) args.emplace_back("--reuse");
    if (!opt->output.empty()) args.insert(args.end(), {"-o", opt->output});
    const int status = run_program(args);
    if (status != 0) throw RuntimeError("crosscheck-yade: " + script.string() + " failed (exit " + std::to_string(status) + "); its messages are above");
  }};
}

}  // namespace shearperm::app
