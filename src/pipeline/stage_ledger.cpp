#include "pipeline/stage_ledger.hpp"

#include <fstream>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/hash.hpp"

namespace shearperm::pipeline {

namespace fs = std::filesystem;

std::string fingerprint_of(const std::string& text) { return fmt::format("{:016x}", fnv1a(text.data(), text.size())); }

StageLedger::StageLedger(fs::path out) : out_(std::move(out)) {
  std::ifstream in(out_ / "stages.json");
  if (!in) return;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_object() && j.contains("stages") && j["stages"].is_object()) stages_ = j["stages"];
}

bool StageLedger::up_to_date(const std::string& stage, const std::string& fingerprint) const {
  return stages_.contains(stage) && stages_[stage].value("fingerprint", "") == fingerprint && stages_[stage].value("done", false);
}

void StageLedger::record(const std::string& stage, const std::string& fingerprint, bool ran, double wall_s, long jobs_run, long jobs_reused) {
  if (!ran && up_to_date(stage, fingerprint)) {  // skipped: keep the wall time and jobs of the run that made it
    stages_[stage]["status"] = "skipped";
    write();
    return;
  }
  stages_[stage] = {{"fingerprint", fingerprint}, {"done", true}, {"status", ran ? "run" : "skipped"}, {"wall_s", wall_s}, {"jobs_run", jobs_run}, {"jobs_reused", jobs_reused}};
  write();
}

void StageLedger::invalidate(const std::string& stage) {
  if (!stages_.contains(stage)) return;
  stages_[stage]["done"] = false;
  write();
}

void StageLedger::write() const {
  fs::create_directories(out_);
  write_file_atomic(out_ / "stages.json", [&](std::ostream& os) { os << nlohmann::json{{"stages", stages_}}.dump(1) << "\n"; });
}

std::optional<nlohmann::json> StageLedger::job(const std::string& stage, const std::string& key, const std::string& fingerprint) const {
  std::ifstream in(out_ / "jobs" / stage / (key + ".json"));
  if (!in) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object() || j.value("fingerprint", "") != fingerprint || !j.contains("result")) return std::nullopt;
  return j["result"];
}

void StageLedger::store_job(const std::string& stage, const std::string& key, const std::string& fingerprint, const nlohmann::json& result) const {
  const fs::path dir = out_ / "jobs" / stage;
  fs::create_directories(dir);
  write_file_atomic(dir / (key + ".json"), [&](std::ostream& os) { os << nlohmann::json{{"fingerprint", fingerprint}, {"result", result}}.dump() << "\n"; });
}

}  // namespace shearperm::pipeline
