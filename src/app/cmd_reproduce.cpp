// shearperm reproduce SCENE.toml -o OUT/ [--from STAGE] [--only STAGE] [--set key=value ...]
// The paper's campaign on one scene (src/pipeline/campaign.hpp): the shear run into OUT/shear/,
// then the unit cells over strain, their pore measures and permeabilities, the upscaling and the
// Kozeny-Carman fit, the headline numbers in OUT/results.json; cached and resumable per stage.
#include <sys/utsname.h>
#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <fstream>
#include <thread>

#include <Eigen/Core>
#include <omp.h>

#include "common.hpp"
#include "pipeline/campaign.hpp"
#include "shear/experiment.hpp"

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
nlohmann::json provenance(const std::string& scene) {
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
          {"date", date}};
}

std::string stage_list() {
  std::string list;
  for (const std::string& s : pipeline::campaign_stages()) list += (list.empty() ? "" : ", ") + s;
  return list;
}

}  // namespace

Subcommand add_reproduce(CLI::App& root, const GlobalOptions& global) {
  struct Options {
    std::string scene, out, from, only;
    std::vector<std::string> overrides;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = root.add_subcommand("reproduce", "the paper's campaign: shear, unit cells over strain, pore measures, LBM, upscaling, Kozeny-Carman, results.json");
  cmd->add_option("scene", o->scene, "scene file SCENE.toml (its [campaign] section, docs/formats.md)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->out, "campaign directory OUT/")->required();
  cmd->add_option("--from", o->from, "rerun this stage and every later one (" + stage_list() + ")");
  cmd->add_option("--only", o->only, "run this stage alone (the earlier ones must be up to date)");
  cmd->add_option("--set", o->overrides, "override a scene key, e.g. --set campaign.voxel=0.05e-3");
  return {cmd, [o, &global] {
    pipeline::CampaignRequest r;
    r.scene = o->scene, r.out = o->out, r.overrides = o->overrides, r.from = o->from, r.only = o->only, r.quiet = global.quiet;
    // campaign settings are not the shear run's (nor its checkpoint's)
    const auto shear_overrides = [o] {
      std::vector<std::string> out;
      for (const std::string& set : o->overrides)
        if (set.rfind("campaign.", 0) != 0) out.push_back(set);
      return out;
    };
    r.run_shear = [o, shear_overrides, &global](const std::filesystem::path& run_dir, bool resume) {
      shear::run_experiment({o->scene, shear_overrides(), run_dir, resume, global.quiet, false});
    };
    r.run_short_shear = [o, shear_overrides](const std::filesystem::path& run_dir, const std::vector<std::string>& extra) {
      std::vector<std::string> overrides = shear_overrides();
      overrides.insert(overrides.end(), extra.begin(), extra.end());
      shear::run_experiment({o->scene, overrides, run_dir, false, true, false});
    };
    r.run_report = [&global](const std::filesystem::path& out) { make_report(out, global.quiet); };
    r.report_fingerprint = report_generator_fingerprint();
    r.provenance = provenance(o->scene);
    emit_json(pipeline::run_campaign(r), "");
  }};
}

}  // namespace shearperm::app
