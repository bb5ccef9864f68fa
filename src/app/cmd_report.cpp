// shearperm report OUT/
// The method-validation report of a finished campaign: runs report/generate.py (Debian's python3
// with python3-matplotlib), which reads only OUT/'s files and writes OUT/report/index.html with its
// figures. The generator is found in the source tree the binary was built from, or at
// SHEARPERM_REPORT_SCRIPT.
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "common.hpp"
#include "core/error.hpp"
#include "core/hash.hpp"

namespace shearperm::app {
namespace {

namespace fs = std::filesystem;

fs::path report_script() {
  if (const char* env = std::getenv("SHEARPERM_REPORT_SCRIPT")) return env;
  return fs::path(SHEARPERM_SOURCE_DIR) / "report" / "generate.py";
}

struct ScriptRun {
  int status = 0;
  std::string messages;  // its stderr
};

/// Runs `/usr/bin/python3 script args…` with its stderr kept aside in a temporary file (so that a
/// refusal's one line can become ours).
ScriptRun run_python(const fs::path& script, const std::vector<std::string>& args, const std::string& tag) {
  std::vector<std::string> command{"/usr/bin/python3", script.string()};
  command.insert(command.end(), args.begin(), args.end());
  const fs::path log = fs::temp_directory_path() / ("shearperm-" + tag + "-" + std::to_string(::getpid()) + ".err");
  ScriptRun r;
  r.status = run_program(command, log);
  std::ifstream in(log);
  r.messages.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  std::error_code ec;
  fs::remove(log, ec);
  return r;
}

}  // namespace

/// Every .py file of the report generator (report/generate.py and its package report/shearperm_report/),
/// in sorted order of their paths relative to report/, each as its name, size and content: a changed
/// figure module remakes the report.
std::string report_generator_fingerprint() {
  const fs::path script = report_script(), root = script.parent_path();
  std::vector<std::string> files{script.filename().generic_string()};
  std::error_code ec;
  for (fs::recursive_directory_iterator it(root / "shearperm_report", ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec) && it->path().extension() == ".py") files.push_back(it->path().lexically_relative(root).generic_string());
  std::sort(files.begin(), files.end());
  std::string text;
  for (const std::string& rel : files) {
    std::ifstream in(root / rel, std::ios::binary);
    const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text += rel + "\n" + std::to_string(content.size()) + "\n" + content + "\n";
  }
  return std::to_string(fnv1a(text.data(), text.size()));
}

void make_report(const fs::path& out, bool quiet) {
  const fs::path script = report_script();
  if (!fs::exists(script)) throw RuntimeError(script.string() + ": not found; set SHEARPERM_REPORT_SCRIPT to report/generate.py");
  std::vector<std::string> args{out.string()};
  if (quiet) args.emplace_back("--quiet");
  const auto [status, messages] = run_python(script, args, "report");
  if (status == 2) {
    std::string line = messages.substr(0, messages.find('\n'));
    throw InputError(line.empty() ? out.string() + ": the report generator refused it" : line);
  }
  std::cerr << messages;  // warnings on success, or the traceback of a failure
  if (status != 0) throw RuntimeError("report: " + script.string() + " failed (exit " + std::to_string(status) + ")");
}

void make_ensemble_report(const fs::path& out, bool quiet) {
  const fs::path script = report_script().parent_path() / "ensemble.py";
  const auto [status, messages] = run_python(script, {out.string(), "--quiet"}, "ensemble-report");
  if (!quiet || status != 0) std::cerr << messages;
  if (status != 0) throw RuntimeError("ensemble report: " + script.string() + " failed (exit " + std::to_string(status) + ")");
}

Subcommand add_report(CLI::App& root, const GlobalOptions& global) {
  auto out = std::make_shared<std::string>();
  CLI::App* cmd = root.add_subcommand("report", "the method-validation report of a finished campaign: OUT/report/index.html");
  cmd->add_option("out", *out, "a `shearperm reproduce` campaign directory OUT/")->required();
  return {cmd, [out, &global] {
    if (!fs::is_directory(*out)) throw InputError(*out, 0, "not a directory", "give the OUT/ of `shearperm reproduce`");
    make_report(*out, global.quiet);
    emit_json({{"report", (fs::path(*out) / "report" / "index.html").string()}}, "");
  }};
}

}  // namespace shearperm::app
