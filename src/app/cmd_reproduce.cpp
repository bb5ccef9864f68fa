// shearperm reproduce SCENE.toml -o OUT/ [--from STAGE] [--only STAGE] [--set key=value ...] [--seeds LIST]; shearperm ensemble OUT --seeds LIST
// The paper's campaign on one scene (src/pipeline/campaign.hpp): the shear run into OUT/shear/,
// then the unit cells over strain, their pore measures and permeabilities, the upscaling and the
// Kozeny-Carman fit, the headline numbers in OUT/results.json; cached and resumable per stage.
#include <sys/utsname.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <thread>

#include <Eigen/Core>
#include <omp.h>

#include "common.hpp"
#include "core/code_version.hpp"
#include "core/error.hpp"
#include "pipeline/campaign.hpp"
#include "pipeline/ensemble.hpp"

namespace shearperm::app {
namespace {

/// The first line a shell command prints ("" when it prints nothing or fails).
std::string first_line_of(const std::string& command) {
  std::string line;
  if (FILE* p = ::popen((command + " 2>/dev/null").c_str(), "r")) {
    char buf[512];
    if (std::fgets(buf, sizeof buf, p)) line = buf;
    ::pclose(p);
  }
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  return line;
}

/// What the report's header states: the source commit, compiler, the Debian versions of the codes
/// and libraries the campaign uses or is compared with, the machine, threads and the date.
nlohmann::json provenance(const std::string& scene, const lbm::Communicator& world) {
  const std::string src = SHEARPERM_SOURCE_DIR;
  nlohmann::json libraries = {{"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." + std::to_string(EIGEN_MINOR_VERSION)}};
  for (const char* pkg : {"yade", "openfoam", "libopenvdb-dev", "libcgal-dev", "libplb-dev", "liggghts", "python3-matplotlib"}) {
    const std::string v = first_line_of(std::string("dpkg-query -W -f='${Version}' ") + pkg);
    libraries[pkg] = v.empty() ? "not installed" : v;
  }
  std::string cpu = first_line_of("grep -m1 'model name' /proc/cpuinfo | cut -d: -f2-");
  if (!cpu.empty() && cpu.front() == ' ') cpu.erase(0, 1);
  utsname u{};
  ::uname(&u);
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return {{"scene", scene},
          {"commit", first_line_of("git -C '" + src + "' describe --always --dirty")},
          {"compiler", std::string("g++ ") + __VERSION__},
          {"libraries", libraries},
          {"machine", {{"cpu", cpu}, {"cores", std::thread::hardware_concurrency()}, {"system", std::string(u.sysname) + " " + u.release}}},
          {"threads", {{"shear", omp_get_max_threads()}, {"workers", std::thread::hardware_concurrency()}}},
          {"ranks", world.size()},  // MPI ranks of the launch (1 without mpirun)
          {"date", date}};
}

/// SHEARPERM_CODE_SALT=unit[,unit...]: those code units' hashes salted, as an upgraded binary's
/// would differ (a test's stand-in for a new build; unset in normal use).
std::map<std::string, std::string> salted_code() {
  const char* salt = std::getenv("SHEARPERM_CODE_SALT");
  if (!salt || !*salt) return {};
  std::map<std::string, std::string> code = source_hashes();
  std::string list = salt;
  for (std::size_t at = 0; at <= list.size();) {
    const std::size_t comma = std::min(list.find(',', at), list.size());
    const std::string unit = list.substr(at, comma - at);
    if (!unit.empty()) code[unit] = unit_hash(code, unit) + "+salt";
    at = comma + 1;
  }
  return code;
}

}  // namespace

Subcommand add_reproduce(CLI::App& root, const GlobalOptions& global) {
  struct Options {
    std::string scene, out, from, only, seeds;
    std::vector<std::string> overrides;
    bool dry_run = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = root.add_subcommand("reproduce", "the paper's campaign: shear, unit cells over strain, pore measures, LBM, upscaling, Kozeny-Carman, results.json");
  cmd->add_option("scene", o->scene, "scene file SCENE.toml (its [campaign] section, docs/formats.md)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->out, "campaign directory OUT/")->required();
  cmd->add_option("--from", o->from, "rerun this stage and every later one (" + pipeline::stage_list() + ")");
  cmd->add_option("--only", o->only, "run this stage alone (the earlier ones must be up to date)");
  cmd->add_option("--set", o->overrides, "override a scene key, e.g. --set campaign.voxel=0.05e-3");
  cmd->add_flag("--dry-run", o->dry_run, "print which stages would rerun and why (which input, parameter or code changed); run and write nothing");
  cmd->add_option("--seeds", o->seeds, "a seed ensemble, e.g. 1-5 or 1,3,7: the campaign once per packing seed into OUT/seed_N/, then OUT/ensemble.json and ensemble.csv");
  return {cmd, [o, &global] {
    pipeline::CampaignRequest r;
    r.scene = o->scene, r.out = o->out, r.overrides = o->overrides, r.from = o->from, r.only = o->only, r.quiet = global.quiet;
    r.dry_run = o->dry_run, r.code = salted_code();
    r.run_report = [&global](const std::filesystem::path& out) { make_report(out, global.quiet); };
    r.report_fingerprint = report_generator_fingerprint();
    r.ranks = global.world, r.cores = global.world->distributed() ? cores_per_rank(*global.world) : 0;  // one process: every core, as before
    const bool leader = global.world->rank() == 0;  // over several ranks only rank 0 writes OUT/'s shared files and prints
    r.provenance = provenance(o->scene, *global.world);  // every rank: an ensemble's seeds are written by the rank that runs them
    if (!o->seeds.empty()) {
      const std::vector<std::uint64_t> seeds = pipeline::parse_seeds(o->seeds);
      if (r.dry_run) throw shearperm::InputError("--dry-run with --seeds", "ask one seed's folder: shearperm reproduce SCENE -o OUT/seed_N --set packing.seed=N --dry-run");
      try {
        const nlohmann::json ensemble = pipeline::run_ensemble(r, seeds);
        if (!leader) return;
        make_ensemble_report(o->out, global.quiet);
        emit_json(ensemble, "");
      } catch (const shearperm::RuntimeError&) {  // failed seeds: the tables of the others are written; draw them too
        if (std::filesystem::exists(std::filesystem::path(o->out) / "ensemble.json")) make_ensemble_report(o->out, global.quiet);
        throw;
      }
      return;
    }
    const nlohmann::json result = pipeline::run_campaign(r);
    if (!leader) return;
    if (r.dry_run && !global.quiet)
      for (const auto& s : result.at("stages")) {
        std::string why;
        for (const auto& w : s.at("why")) why += (why.empty() ? "" : "; ") + w.get<std::string>();
        std::fprintf(stderr, "%-12s %-6s %s\n", s.at("stage").get<std::string>().c_str(), s.at("action").get<std::string>().c_str(), why.c_str());
      }
    emit_json(result, "");
  }};
}

Subcommand add_ensemble(CLI::App& root, const GlobalOptions& global) {
  struct Options {
    std::string out, seeds;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = root.add_subcommand("ensemble", "a seed ensemble's tables and report again (OUT/ensemble.json, ensemble.csv, ensemble_report/) from its finished OUT/seed_N/");
  cmd->add_option("out", o->out, "the ensemble's directory OUT/ (of reproduce --seeds)")->required();
  cmd->add_option("--seeds", o->seeds, "the seeds, e.g. 1-5 or 1,3,7")->required();
  return {cmd, [o, &global] {
    const nlohmann::json ensemble = pipeline::write_ensemble(o->out, pipeline::parse_seeds(o->seeds));
    make_ensemble_report(o->out, global.quiet);
    emit_json(ensemble, "");
  }};
}

}  // namespace shearperm::app
