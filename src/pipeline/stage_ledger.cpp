#include "pipeline/stage_ledger.hpp"

#include <fstream>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/hash.hpp"

namespace shearperm::pipeline {

namespace fs = std::filesystem;

std::string fingerprint_of(const std::string& text) { return fnv1a_hex(text); }

StageLedger::StageLedger(fs::path out, nlohmann::json graph) : out_(std::move(out)), graph_(std::move(graph)) {
  const fs::path path = out_ / "stages.json";
  std::ifstream in(path);
  if (!in) return;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object() || !j.contains("stages") || !j["stages"].is_object()) return;
  if (j.value("layout", 1) != kLayout)
    throw InputError(path.string(), 0, fmt::format("a campaign of another shearperm (stages.json layout {}, this one writes {}), whose results no fingerprint ties to this code",
                                                   j.value("layout", 1), kLayout),
                     "give a new -o OUT/, or delete OUT/stages.json and OUT/jobs/ to recompute every stage here");
  stages_ = j["stages"];
}

bool StageLedger::up_to_date(const std::string& stage, const std::string& fingerprint) const {
  return stages_.contains(stage) && stages_[stage].value("fingerprint", "") == fingerprint && stages_[stage].value("done", false);
}

void StageLedger::record(const std::string& stage, const std::string& fingerprint, const StageBasis& basis, bool ran, double wall_s, long jobs_run,
                         long jobs_reused, const std::vector<std::string>& why, const std::vector<long>& jobs_by_rank) {
  if (!ran && up_to_date(stage, fingerprint)) {  // skipped: keep the wall time and jobs of the run that made it
    stages_[stage]["status"] = "skipped";
    write();
    return;
  }
  stages_[stage] = {{"fingerprint", fingerprint}, {"done", true},       {"status", ran ? "run" : "skipped"}, {"wall_s", wall_s},
                    {"jobs_run", jobs_run},      {"jobs_reused", jobs_reused}, {"why", why},
                    {"basis", basis.to_json()}};
  if (!jobs_by_rank.empty()) stages_[stage]["jobs_by_rank"] = jobs_by_rank;
  write();
}

StageBasis StageLedger::recorded_basis(const std::string& stage) const {
  return stages_.contains(stage) && stages_[stage].contains("basis") ? StageBasis::from_json(stages_[stage]["basis"]) : StageBasis{};
}

void StageLedger::invalidate(const std::string& stage) {
  if (!stages_.contains(stage)) return;
  stages_[stage]["done"] = false;
  write();
}

void StageLedger::begin(const std::string& stage, const std::string& fingerprint, const StageBasis& basis) {
  stages_[stage] = {{"fingerprint", fingerprint}, {"done", false}, {"status", "started"}, {"basis", basis.to_json()}};
  write();
}

void StageLedger::write() const {
  fs::create_directories(out_);
  write_file_atomic(out_ / "stages.json", [&](std::ostream& os) { os << nlohmann::json{{"layout", kLayout}, {"graph", graph_}, {"stages", stages_}}.dump(1) << "\n"; });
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
