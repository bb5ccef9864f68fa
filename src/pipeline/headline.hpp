#pragma once
// The campaign's headline numbers beside the paper's, each with the tolerance it is judged by
// (one table, headline.cpp), for OUT/results.json.
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "upscale/averages.hpp"

namespace shearperm::pipeline {

/// Which of the arithmetic, geometric and harmonic means is nearest `k_fem` in ratio (|ln(mean /
/// k_fem)| smallest): "arithmetic", "geometric" or "harmonic".
std::string closest_average(double k_fem, const upscale::CellAverages& averages);

struct CampaignData {
  nlohmann::json summary, band, kc;                     // RUN/summary.json, RUN/band.json, OUT/kc.json
  std::vector<double> strains;
  std::vector<std::string> zones;                       // per cell
  std::vector<std::vector<nlohmann::json>> morph;       // [strain][cell]
  std::vector<std::vector<nlohmann::json>> spheres;     // [strain][cell], the exact-geometry measures
  std::map<std::pair<double, int>, std::vector<double>> k;  // (strain, axis) -> k per cell
  std::filesystem::path upscale_csv, block_csv;
};

/// {"headline": [{name, value, paper, low, high, within, what}], "tolerances": "..."}; a value the
/// paper has no number for gets paper null and within null.
nlohmann::json headline_results(const CampaignData& data);

}  // namespace shearperm::pipeline
