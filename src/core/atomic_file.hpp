#pragma once
// Atomic writes (docs/formats.md): content goes to a temporary file beside the
// target, then a rename replaces the target, so an interrupted run never leaves a half-written file.
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace shearperm {

/// Writes `path` atomically; `fill` writes the content to the stream. Throws RuntimeError when the
/// directory is not writable or the write fails; the temporary file is removed in every case.
void write_file_atomic(const std::filesystem::path& path, const std::function<void(std::ostream&)>& fill,
                       bool binary = false);

/// Several files that must appear together (a .mhd header and its .raw data): all are written to
/// temporaries first and renamed only when every write succeeded.
struct PendingFile {
  std::filesystem::path path;
  std::function<void(std::ostream&)> fill;
  bool binary = false;
};
void write_files_atomic(const std::vector<PendingFile>& files);

}  // namespace shearperm
