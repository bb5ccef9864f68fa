#include "core/memory.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "core/error.hpp"

namespace shearperm {

namespace {

std::uint64_t meminfo_available() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string key;
    std::uint64_t kib = 0;
    if (fields >> key >> kib && key == "MemAvailable:") return kib * 1024;
  }
  return 0;
}

}  // namespace

std::uint64_t available_memory_bytes() {
  if (const char* limit = std::getenv("SHEARPERM_MEMORY_LIMIT")) {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(limit, &end, 10);
    if (end != limit && *end == '\0') return v;
  }
  if (const std::uint64_t v = meminfo_available(); v > 0) return v;
  const long pages = ::sysconf(_SC_AVPHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) : 0;
}

std::string format_bytes(std::uint64_t bytes) {
  const double b = static_cast<double>(bytes);
  char text[32];
  if (b >= 1024.0 * 1024 * 1024) std::snprintf(text, sizeof text, "%.2f GiB", b / (1024.0 * 1024 * 1024));
  else if (b >= 1024.0 * 1024) std::snprintf(text, sizeof text, "%.0f MiB", b / (1024.0 * 1024));
  else std::snprintf(text, sizeof text, "%.0f KiB", b / 1024.0);
  return text;
}

void require_memory(const std::string& file, const std::string& what, std::uint64_t estimate, const std::string& hint) {
  const std::uint64_t available = available_memory_bytes();
  if (available > 0 && estimate > available)
    throw InputError(file, 0, what + " needs about " + format_bytes(estimate) + " of memory, " + format_bytes(available) + " is available", hint);
}

}  // namespace shearperm
