#pragma once
// MetaImage (.mhd header + .raw uint8 data), readable by ParaView, ITK/SimpleITK and Fiji.
// The header's Offset is the centre of voxel (0,0,0) (ITK convention), i.e. grid.origin + dx/2.
#include <filesystem>

#include "voxel/image.hpp"

namespace shearperm::voxel {

/// Writes IMG.mhd and IMG.raw (same stem) atomically: both appear or neither.
/// Throws RuntimeError when the directory is not writable.
void write_metaimage(const std::filesystem::path& mhd_path, const Image& image);

/// Reads an .mhd/.raw pair. Throws InputError naming the file and line for: an unreadable header,
/// a missing or malformed key, NDims != 3, a non-uint8 type, compressed or big-endian data,
/// anisotropic spacing, a missing or unreadable .raw, a .raw whose size disagrees with DimSize
/// (truncated or too long), or a value other than 0 and 255 (naming the first offending voxel).
Image read_metaimage(const std::filesystem::path& mhd_path);

}  // namespace shearperm::voxel
