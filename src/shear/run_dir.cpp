#include "shear/run_dir.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/parse.hpp"

namespace shearperm::shear {

namespace fs = std::filesystem;

std::string RunDir::label(double strain) { return fmt::format("{:.3f}", strain); }

fs::path RunDir::snapshot_file(const std::string& kind, double strain, const std::string& ext) const {
  return snapshots() / (kind + "_" + label(strain) + "." + ext);
}

std::vector<double> RunDir::snapshot_strains() const {
  if (!fs::is_directory(snapshots())) throw InputError(snapshots().string(), 0, "no snapshots directory", "give the run directory of `shearperm shear`");
  std::vector<double> labels;
  for (const auto& e : fs::directory_iterator(snapshots())) {
    const std::string name = e.path().filename().string();  // strain_S.csv
    if (name.rfind("strain_", 0) != 0 || e.path().extension() != ".csv") continue;
    try {
      labels.push_back(parse_finite_double(name.substr(7, name.size() - 11), SourcePos{e.path().string(), 0}, "snapshot strain"));
    } catch (const InputError&) {
      continue;  // not one of ours (a user's copy, "strain_old.csv")
    }
  }
  std::sort(labels.begin(), labels.end());
  return labels;
}

void RunDir::create() const {
  std::error_code ec;
  fs::create_directories(root_, ec);
  if (ec) throw InputError(root_.string(), 0, "cannot create the run directory: " + ec.message(), "choose a writable -o");
}

}  // namespace shearperm::shear
