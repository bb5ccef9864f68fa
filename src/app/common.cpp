#include "common.hpp"

#include <iostream>

#include "core/atomic_file.hpp"
#include "core/parse.hpp"
#include "core/progress.hpp"

namespace shearperm::app {

bool GlobalOptions::progress() const { return !quiet && Progress::stderr_is_tty(); }

voxel::Box parse_box(const std::string& text, const std::string& option) {
  const auto v = parse_double_list<6>(text, ',', SourcePos{option, 0}, option);
  return voxel::Box{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
}

void emit_json(const nlohmann::json& result, const std::string& out_path) {
  const std::string text = result.dump(2) + "\n";
  if (!out_path.empty()) write_file_atomic(out_path, [&](std::ostream& out) { out << text; });
  std::cout << text << std::flush;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace shearperm::app
