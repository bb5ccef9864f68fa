#pragma once
// Shared by the libFuzzer targets (tests/fuzz/CMakeLists.txt): the readers take file paths, so each
// input is written to a file of this process first; a rejected input must be an InputError whose
// message is one line (docs/cli.md), anything else (another exception, a crash, a sanitizer report,
// a hang) is a finding; an accepted input goes through the oracles of fuzz_oracles.hpp.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <optional>
#include <fstream>
#include <string>
#include <typeinfo>
#include <unistd.h>

#include "core/error.hpp"

namespace shearperm::fuzz {

/// Writes `size` bytes to a per-process file named `name` in the temporary folder; returns its path.
inline std::filesystem::path write_input(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / ("shearperm-fuzz-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

/// Runs `read`; an InputError with a one-line message is the expected rejection, any other exception aborts.
template <class Read>
void expect_input_error_or_success(Read&& read) {
  try {
    read();
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.empty() || what.find('\n') != std::string::npos) {
      std::fprintf(stderr, "rejection is not one line: %s\n", what.c_str());
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not an InputError (%s): %s\n", typeid(e).name(), e.what());
    std::abort();
  }
}

/// Runs `read` under the same rule; returns its result when the reader accepted the input, for the
/// oracles of fuzz_oracles.hpp.
template <class Read>
auto accepted(Read&& read) -> std::optional<decltype(read())> {
  std::optional<decltype(read())> out;
  expect_input_error_or_success([&] { out.emplace(read()); });
  return out;
}

}  // namespace shearperm::fuzz
