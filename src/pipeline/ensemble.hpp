#pragma once
// Seed ensembles of the campaign: the same scene with independent packings (packing.seed = N), each
// a whole campaign in OUT/seed_N/, and the statistics of every headline number over the seeds.
// A chaotic shear is compared by its statistics, not its bits: a number without its seed scatter
// cannot be held against the paper, nor one code against another.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/campaign.hpp"

namespace shearperm::pipeline {

/// "1-5", "1,3,7", "2-4,9": the seeds, in the order given. Throws InputError naming `--seeds` for
/// anything else, a seed given twice, a range that runs backwards or more than 1,000 seeds.
std::vector<std::uint64_t> parse_seeds(const std::string& text);

/// OUT/seed_N/.
std::filesystem::path seed_dir(const std::filesystem::path& out, std::uint64_t seed);

/// The campaign of `request` once per seed, one after another, into OUT/seed_N/ with
/// packing.seed = N set after the request's own overrides; then write_ensemble. Each seed's campaign
/// is cached and resumable by stage, so a killed ensemble rerun with the same command reuses the
/// finished seeds whole and resumes the one it stopped in. A seed whose campaign fails (e.g. its band
/// too close to a platen for the cells) is recorded in ensemble.json "failed" and the others go on;
/// the tables are then written from the finished seeds and RuntimeError names the failed ones.
/// Over the ranks of request.ranks the seeds are farmed (job_farm.hpp), each rank running one
/// seed's whole campaign at a time with its cores; rank 0 writes the tables and the others return an
/// empty object. Returns ensemble.json's object.
nlohmann::json run_ensemble(const CampaignRequest& request, const std::vector<std::uint64_t>& seeds);

/// OUT/ensemble.json and OUT/ensemble.csv from OUT/seed_N/results.json: per numeric headline row,
/// each seed's value, n, mean, the sample standard deviation, the 95% interval of the mean (Student's
/// t with n - 1 degrees of freedom), min, max, the paper's value and tolerance band, whether the
/// interval and the range [min, max] hold the paper's value, and how many seeds fall within the band.
/// Throws InputError naming the file when a seed has no results.json or an unreadable one.
nlohmann::json write_ensemble(const std::filesystem::path& out, const std::vector<std::uint64_t>& seeds,
                              const nlohmann::json& failed = nlohmann::json::array());

}  // namespace shearperm::pipeline
