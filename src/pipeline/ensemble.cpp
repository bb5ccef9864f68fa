#include "pipeline/ensemble.hpp"

#include <algorithm>
#include <fstream>
#include <map>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/statistics.hpp"
#include "pipeline/job_farm.hpp"

namespace shearperm::pipeline {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void bad_seeds(const std::string& text, const std::string& why) {
  throw InputError("--seeds " + text + ": " + why, "give whole numbers >= 0 as a list or ranges, e.g. --seeds 1-5 or --seeds 1,3,7");
}

std::uint64_t whole_number(const std::string& text, const std::string& part) {
  if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos || part.size() > 18) bad_seeds(text, "'" + part + "' is not a whole number");
  return std::stoull(part);
}

nlohmann::json read_results(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, "missing: this seed's campaign has not finished", "run the ensemble's reproduce command again to finish it");
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("headline") || !j.at("headline").is_array())
    throw InputError(path.string(), 0, "not a results.json (no headline)", "rerun that seed's campaign: shearperm reproduce SCENE -o DIR --from results");
  return j;
}

std::string number_text(const nlohmann::json& v) { return v.is_number() ? fmt::format("{:.9g}", v.get<double>()) : ""; }

}  // namespace

std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    const std::size_t dash = item.find('-');
    const std::uint64_t first = whole_number(text, item.substr(0, dash));
    const std::uint64_t last = dash == std::string::npos ? first : whole_number(text, item.substr(dash + 1));
    if (last < first) bad_seeds(text, "the range '" + item + "' runs backwards");
    if (last - first >= 1000) bad_seeds(text, "more than 1,000 seeds");
    for (std::uint64_t s = first; s <= last; ++s) {
      if (std::find(seeds.begin(), seeds.end(), s) != seeds.end()) bad_seeds(text, fmt::format("seed {} is given twice", s));
      seeds.push_back(s);
    }
    if (seeds.size() > 1000) bad_seeds(text, "more than 1,000 seeds");
    at = comma + 1;
  }
  return seeds;
}

fs::path seed_dir(const fs::path& out, std::uint64_t seed) { return out / fmt::format("seed_{}", seed); }

namespace {

/// Seed `seed`'s campaign in OUT/seed_N/ with this rank's cores: "" when it finished, else why not.
std::string run_seed(const CampaignRequest& request, std::uint64_t seed, std::size_t index, std::size_t count) {
  CampaignRequest r = request;
  r.out = seed_dir(request.out, seed);
  r.overrides.push_back(fmt::format("packing.seed={}", seed));
  r.ranks = nullptr;  // one seed's campaign is one rank's
  const int rank = request.ranks ? request.ranks->rank() : 0;
  if (!request.quiet)
    std::fprintf(stderr, "ensemble: seed %llu (%zu of %zu) in %s%s\n", static_cast<unsigned long long>(seed), index + 1, count, r.out.c_str(),
                 request.ranks && request.ranks->distributed() ? fmt::format(" on rank {}", rank).c_str() : "");
  try {
    run_campaign(r);
    return "";
  } catch (const std::exception& e) {  // a packing whose campaign cannot finish (e.g. its band against a platen) is an outcome: recorded, the others go on
    if (!request.quiet) std::fprintf(stderr, "ensemble: seed %llu failed: %s\n", static_cast<unsigned long long>(seed), e.what());
    return e.what();
  }
}

}  // namespace

nlohmann::json run_ensemble(const CampaignRequest& request, const std::vector<std::uint64_t>& seeds) {
  const bool over_ranks = request.ranks != nullptr && request.ranks->distributed();
  if (!over_ranks || request.ranks->rank() == 0) fs::create_directories(request.out);
  std::vector<std::string> outcome(seeds.size());  // per seed: "" finished, else the error
  if (over_ranks) {  // the seeds farmed over the ranks, one at a time per rank with all its cores
    std::vector<std::size_t> todo(request.ranks->rank() == 0 ? seeds.size() : 0);
    for (std::size_t i = 0; i < todo.size(); ++i) todo[i] = i;
    farm_jobs(*request.ranks, todo, {1, request.usable_cores()},
              [&](std::size_t i) { return nlohmann::json(run_seed(request, seeds[i], i, seeds.size())); },
              [&](std::size_t i, const nlohmann::json& error) { outcome[i] = error.get<std::string>(); });
    if (request.ranks->rank() != 0) return nlohmann::json::object();
  } else {
    for (std::size_t i = 0; i < seeds.size(); ++i) outcome[i] = run_seed(request, seeds[i], i, seeds.size());
  }
  std::vector<std::uint64_t> finished;
  nlohmann::json failed = nlohmann::json::array();
  for (std::size_t i = 0; i < seeds.size(); ++i)
    if (outcome[i].empty())
      finished.push_back(seeds[i]);
    else
      failed.push_back({{"seed", seeds[i]}, {"error", outcome[i]}});
  if (finished.empty()) throw RuntimeError(fmt::format("{}: no seed's campaign finished (the first: {})", request.out.string(), failed[0].at("error").get<std::string>()));
  nlohmann::json ensemble = write_ensemble(request.out, finished, failed);
  if (!failed.empty())
    throw RuntimeError(fmt::format("{}: {} of {} seeds failed (ensemble.json \"failed\" says why); the tables hold the other {}", request.out.string(), failed.size(),
                                   seeds.size(), finished.size()));
  return ensemble;
}

nlohmann::json write_ensemble(const fs::path& out, const std::vector<std::uint64_t>& seeds, const nlohmann::json& failed) {
  // the rows in the first seed's order; each row's numbers gathered over the seeds that have one
  std::vector<std::string> order;
  std::map<std::string, nlohmann::json> first_entry;
  std::map<std::string, std::vector<double>> values;
  std::map<std::string, nlohmann::json> per_seed;
  std::map<std::string, int> within;
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    const nlohmann::json results = read_results(seed_dir(out, seeds[k]) / "results.json");
    for (const nlohmann::json& e : results.at("headline")) {
      const std::string name = e.value("name", "");
      if (name.empty()) continue;
      if (!first_entry.count(name)) order.push_back(name), first_entry[name] = e;
      // one slot per seed, in the seeds' order (null where a seed's results have no such row)
      if (!per_seed.count(name)) per_seed[name] = nlohmann::json(std::vector<nlohmann::json>(seeds.size(), nullptr));
      per_seed[name][k] = e.contains("value") ? e.at("value") : nlohmann::json(nullptr);
      if (e.contains("value") && e.at("value").is_number()) values[name].push_back(e.at("value").get<double>());
      if (e.value("within", nlohmann::json(nullptr)).is_boolean() && e.at("within").get<bool>()) ++within[name];
    }
  }
  nlohmann::json rows = nlohmann::json::array();
  std::string csv = "name,n,mean,std,ci95_low,ci95_high,min,max,paper,low,high,paper_in_ci95,paper_in_range,seeds_within\n";
  for (const std::string& name : order) {
    if (values[name].empty()) continue;  // no number on any seed (e.g. a block solve that is off)
    const SampleSummary s = sample_summary(values[name]);
    const nlohmann::json& e = first_entry[name];
    const nlohmann::json paper = e.value("paper", nlohmann::json(nullptr));
    nlohmann::json row{{"name", name}, {"what", e.value("what", "")}, {"values", per_seed[name]}, {"n", s.n}, {"mean", s.mean}, {"std", s.std},
                       {"ci95", {s.ci95_low, s.ci95_high}}, {"min", s.min}, {"max", s.max}, {"paper", paper},
                       {"low", e.value("low", nlohmann::json(nullptr))}, {"high", e.value("high", nlohmann::json(nullptr))}, {"seeds_within", within[name]}};
    if (paper.is_number()) {
      const double p = paper.get<double>();
      row["paper_in_ci95"] = s.ci95_low <= p && p <= s.ci95_high;
      row["paper_in_range"] = s.min <= p && p <= s.max;
    } else {
      row["paper_in_ci95"] = nullptr, row["paper_in_range"] = nullptr;
    }
    const auto flag = [](const nlohmann::json& b) { return b.is_boolean() ? std::string(b.get<bool>() ? "1" : "0") : std::string(""); };
    csv += fmt::format("{},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{},{},{},{},{}\n", name, s.n, s.mean, s.std, s.ci95_low, s.ci95_high, s.min, s.max,
                       number_text(paper), number_text(row["low"]), number_text(row["high"]), flag(row["paper_in_ci95"]), flag(row["paper_in_range"]),
                       within[name]);
    rows.push_back(row);
  }
  nlohmann::json ensemble{{"seeds", seeds}, {"failed", failed.is_array() ? failed : nlohmann::json::array()}, {"rows", rows},
                          {"statistics", "std: sample standard deviation (n - 1); ci95: mean ± t(0.975, n - 1) std / √n (Student's t)"}};
  write_file_atomic(out / "ensemble.json", [&](std::ostream& os) { os << ensemble.dump(1) << "\n"; });
  write_file_atomic(out / "ensemble.csv", [&](std::ostream& os) { os << csv; });
  return ensemble;
}

}  // namespace shearperm::pipeline
