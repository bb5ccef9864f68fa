#pragma once
// FIELD.json, the input of `shearperm upscale` (docs/formats.md): {"cells": [nx, ny, nz],
// "cell_size": [m, m, m], "k": [one entry per cell, x fastest]}, each entry a number (isotropic),
// [kx, ky, kz] or [xx, yy, zz, yz, xz, xy] in m².
#include <string>

#include "upscale/cell_field.hpp"

namespace shearperm::upscale {

/// Reads and validates FIELD.json. Throws InputError (file, line for a JSON syntax error, what is
/// wrong, what to do) for anything it cannot use; nothing else.
CellField read_cell_field_json(const std::string& path);

}  // namespace shearperm::upscale
