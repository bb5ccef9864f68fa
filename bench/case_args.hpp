#pragma once
// The `--case=NAME,FILE[,EXTRA]` arguments of the benchmark drivers, split from Google Benchmark's own.
#include <string>
#include <vector>

namespace shearperm::bench {

struct CaseArgs {
  std::vector<std::vector<std::string>> cases;  // comma-separated fields of each --case=
  std::vector<char*> rest;                      // argv[0] and every other argument, for benchmark::Initialize
};

inline CaseArgs split_case_args(int argc, char** argv) {
  CaseArgs out;
  out.rest.push_back(argv[0]);
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--case=", 0) != 0) {
      out.rest.push_back(argv[i]);
      continue;
    }
    std::vector<std::string> fields;
    std::size_t start = 7;
    for (std::size_t comma; (comma = arg.find(',', start)) != std::string::npos; start = comma + 1) fields.push_back(arg.substr(start, comma - start));
    fields.push_back(arg.substr(start));
    out.cases.push_back(fields);
  }
  return out;
}

}  // namespace shearperm::bench
