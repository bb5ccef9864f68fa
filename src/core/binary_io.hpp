#pragma once
// Reading the project's binary files (checkpoints): the format magic and a bound for the lengths a
// damaged file may announce.
#include <cstdint>
#include <istream>
#include <string>

namespace shearperm {

/// Bytes from the read position of `is` to its end (the position is kept), or UINT64_MAX when the
/// stream cannot tell. A length read from a file is checked against it before anything is allocated.
std::uint64_t bytes_left(std::istream& is);

/// Reads the 8-byte magic of `file` from `is`: its first 7 bytes name the kind of file, the last is
/// the format's version. Throws InputError(file, "not a <kind>") for a short read or another kind, and
/// InputError(file, "a <kind> of format X, this build reads format Y") for another version; both
/// with `hint`.
void read_magic(std::istream& is, const std::string& file, const std::string& expected, const std::string& kind, const std::string& hint);

}  // namespace shearperm
