#include "core/binary_io.hpp"

#include "core/error.hpp"

namespace shearperm {

std::uint64_t bytes_left(std::istream& is) {
  const std::streampos here = is.tellg();
  if (here < 0) return UINT64_MAX;
  is.seekg(0, std::ios::end);
  const std::streampos end = is.tellg();
  is.seekg(here);
  return end >= here ? static_cast<std::uint64_t>(end - here) : 0;
}

void read_magic(std::istream& is, const std::string& file, const std::string& expected, const std::string& kind, const std::string& hint) {
  char stored[8];
  if (!is.read(stored, sizeof stored) || std::string(stored, 7) != expected.substr(0, 7)) throw InputError(file, 0, "not a " + kind, hint);
  if (stored[7] != expected[7])
    throw InputError(file, 0, "a " + kind + " of format " + stored[7] + ", this build reads format " + expected[7], hint);
}

}  // namespace shearperm
