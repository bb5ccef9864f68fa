#pragma once
// How much memory a run may take before it allocates: the machine's available memory and a one-line
// refusal when an estimate exceeds it (docs/cli.md: bad input, exit 2, nothing written).
#include <cstdint>
#include <string>

namespace shearperm {

/// Bytes the kernel says a new allocation can get without swapping (MemAvailable of /proc/meminfo;
/// the free physical pages where that is missing). SHEARPERM_MEMORY_LIMIT (bytes), when set, is used
/// instead: a test or a shared machine can lower the ceiling. Never throws; 0 when nothing is known.
std::uint64_t available_memory_bytes();

/// "1.23 GiB", "456 MiB", "789 KiB": a size for a person to read.
std::string format_bytes(std::uint64_t bytes);

/// Throws InputError(file, "<what> needs about <estimate> of memory, <available> is available", hint)
/// when `estimate` exceeds available_memory_bytes() (nothing is checked when that is 0).
void require_memory(const std::string& file, const std::string& what, std::uint64_t estimate, const std::string& hint);

}  // namespace shearperm
