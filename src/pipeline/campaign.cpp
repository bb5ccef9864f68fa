#include "pipeline/campaign.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "core/atomic_file.hpp"
#include "core/code_version.hpp"
#include "core/error.hpp"
#include "core/seconds_since.hpp"
#include "pipeline/stages/common.hpp"

namespace shearperm::pipeline {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

StageGraph graph_of(const std::vector<Stage>& stages) {
  std::vector<StageDecl> decls;
  for (const Stage& s : stages) decls.push_back(s.decl);
  return StageGraph(decls);
}

/// The code hashes the fingerprints hold: this binary's (or the request's stand-ins), with the
/// report generator's as it is in the tree now.
std::map<std::string, std::string> code_hashes(const CampaignRequest& r) {
  std::map<std::string, std::string> code = r.code.empty() ? source_hashes() : r.code;
  if (!r.report_fingerprint.empty()) code["report"] = r.report_fingerprint;
  return code;
}

/// Whether a stage runs, and why.
struct Decision {
  bool run = false;
  std::vector<std::string> why;
};

Decision decide(const Context& c, const StageDecl& d, const StageBasis& basis, bool forced) {
  const std::string& fp = c.fingerprint.at(d.name);
  std::vector<std::string> missing;
  for (const std::string& o : d.outputs)
    if (!fs::exists(c.request.out / o)) missing.push_back("output " + o + " is missing");
  Decision out;
  if (c.ledger.up_to_date(d.name, fp) && missing.empty() && !forced) return out;
  out.run = true;
  if (forced) out.why.push_back(!c.request.only.empty() ? "--only " + c.request.only : "--from " + c.request.from);
  if (!c.ledger.recorded(d.name)) {
    out.why.push_back("never run in this OUT/");
  } else if (c.ledger.stages()[d.name].value("fingerprint", "") != fp) {
    const std::vector<std::string> changes = basis_changes(c.ledger.recorded_basis(d.name), basis);
    out.why.insert(out.why.end(), changes.begin(), changes.end());
  } else if (!c.ledger.stages()[d.name].value("done", false)) {
    out.why.push_back("interrupted before it finished");
  }
  out.why.insert(out.why.end(), missing.begin(), missing.end());
  return out;
}

struct Runner {
  Context& c;
  const StageGraph& graph;
  const std::map<std::string, StageBasis>& bases;
  std::size_t from_index = static_cast<std::size_t>(-1);
  nlohmann::json report = nlohmann::json::object();  // stage -> "run" / "skipped" / "left out"
  nlohmann::json plan = nlohmann::json::array();     // --dry-run: what would run and why

  void run(const Stage& s) {
    const std::string& name = s.decl.name;
    const std::size_t index = graph.index(name);
    const StageBasis& basis = bases.at(name);
    const std::string& fp = c.fingerprint.at(name);
    if (name == "report" && !c.request.run_report) return void(report[name] = "left out");
    if (name == "shear" && adoptable_shear_run(c, basis)) {
      if (c.request.dry_run) return note(name, {false, {"adopts the finished run of this scene and code in OUT/shear/"}});
      c.ledger.record(name, fp, basis, false, 0.0, 0, 0, {"adopted the finished run of this scene and code in OUT/shear/"});
    }
    const bool forced = !c.request.only.empty() ? c.request.only == name : index >= from_index;
    const Decision d = decide(c, s.decl, basis, forced);
    if (!c.request.only.empty() && c.request.only != name) {
      if (index < graph.index(c.request.only) && d.run)
        throw InputError(c.request.out.string(), 0, "stage '" + name + "' is not up to date, so --only " + c.request.only + " has no input",
                         "run `shearperm reproduce` without --only first");
      return;
    }
    if (c.request.dry_run) return note(name, d);
    if (!d.run) {
      c.ledger.record(name, fp, basis, false, 0.0);
      report[name] = "skipped";
      c.progress.end_stage(name, false);
      return;
    }
    const bool resumable = c.ledger.recorded(name) && c.ledger.stages()[name].value("fingerprint", "") == fp;  // this very stage was stopped
    c.ledger.begin(name, fp, basis);
    std::error_code ec;
    if (forced) fs::remove_all(c.request.out / "jobs" / name, ec);  // --from / --only: recompute, not reuse
    const auto start = Clock::now();
    c.stopped_before = resumable;
    const JobCounts n = s.body(c);
    c.ledger.record(name, fp, basis, true, seconds_since(start), n.run, n.reused, d.why, n.by_rank);
    report[name] = "run";
    c.progress.end_stage(name, true);
  }

  void note(const std::string& name, const Decision& d) {
    plan.push_back({{"stage", name}, {"fingerprint", c.fingerprint.at(name)}, {"action", d.run ? "rerun" : "reuse"}, {"why", d.why}});
  }
};

/// A follower rank's campaign: each stage the leader names, run until its share of the stage's
/// jobs is done (cached_jobs throws FollowerShareDone there), until the leader says the end.
void follow_leader(Context& c, const std::vector<Stage>& stages) {
  for (;;) {
    const nlohmann::json order = nlohmann::json::parse(c.request.ranks->receive_text(0).text);
    if (order.value("end", false)) return;
    const std::string name = order.at("stage").get<std::string>();
    const auto stage = std::find_if(stages.begin(), stages.end(), [&](const Stage& s) { return s.decl.name == name; });
    if (stage == stages.end()) throw std::logic_error("the leader named no stage of this build: " + name);
    c.order = order;
    c.forget_cells();  // the band stage may have rewritten cells.json since
    try {
      stage->body(c);
    } catch (const FollowerShareDone&) {
      continue;
    }
    throw std::logic_error("stage " + name + " ended on a follower rank before its jobs");
  }
}

/// The leader's word that the campaign is over (every follower returns).
void release_followers(const Context& c) {
  if (!c.over_ranks()) return;
  for (int r = 1; r < c.request.ranks->size(); ++r) c.request.ranks->send_text(r, nlohmann::json{{"end", true}}.dump());
}

}  // namespace

const std::vector<std::string>& campaign_stages() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Stage& s : campaign_stage_list()) n.push_back(s.decl.name);
    return n;
  }();
  return names;
}

StageGraph campaign_graph() { return graph_of(campaign_stage_list()); }

std::map<std::string, StageBasis> campaign_bases(const CampaignRequest& request) {
  const CampaignSettings settings = load_campaign_settings(request.scene, request.overrides);
  return campaign_graph().bases(campaign_parameters(settings, shear_scene_text(request.scene, request.overrides)), code_hashes(request));
}

nlohmann::json run_campaign(const CampaignRequest& request) {
  const std::vector<Stage>& stages = campaign_stage_list();
  const StageGraph graph = graph_of(stages);
  if (!request.from.empty() && !graph.has(request.from)) throw InputError("unknown stage '" + request.from + "'", "give one of " + stage_list());
  if (!request.only.empty() && !graph.has(request.only)) throw InputError("unknown stage '" + request.only + "'", "give one of " + stage_list());
  const bool follower = request.ranks != nullptr && request.ranks->rank() != 0;
  Context c(request, load_campaign_settings(request.scene, request.overrides), StageLedger(request.out, graph.to_json()), request.out / "shear",
            !request.quiet && !request.dry_run && !follower);
  const std::map<std::string, StageBasis> bases =
      graph.bases(campaign_parameters(c.settings, shear_scene_text(request.scene, request.overrides)), code_hashes(request));
  for (const auto& [name, basis] : bases) c.fingerprint[name] = fingerprint_of(name, basis);
  if (follower) {
    follow_leader(c, stages);
    return nlohmann::json::object();
  }
  if (!request.dry_run) {
    fs::create_directories(request.out);
    if (!request.provenance.is_null())
      write_file_atomic(request.out / "provenance.json", [&](std::ostream& os) { os << request.provenance.dump(1) << "\n"; });
  }
  plan_progress(c);  // when cells.json is already there (the band stage plans it otherwise)
  Runner runner{c, graph, bases};
  if (!request.from.empty()) runner.from_index = graph.index(request.from);
  const auto start = Clock::now();
  for (const Stage& s : stages) runner.run(s);
  release_followers(c);
  if (request.dry_run) return {{"dry_run", true}, {"out", request.out.string()}, {"stages", runner.plan}};
  nlohmann::json out = fs::exists(request.out / "results.json") ? read_json(request.out / "results.json") : nlohmann::json::object();
  out["stages"] = runner.report;
  out["wall_s"] = seconds_since(start);
  out["out"] = request.out.string();
  return out;
}

int CampaignRequest::usable_cores() const { return cores > 0 ? cores : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

std::string stage_list() {
  std::string list;
  for (const std::string& n : campaign_stages()) list += (list.empty() ? "" : ", ") + n;
  return list;
}

}  // namespace shearperm::pipeline
