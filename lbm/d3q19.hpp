#pragma once
// The D3Q19 lattice (Qian, d'Humières & Lallemand 1992): velocities, weights, opposites. Lattice
// units: dx = dt = 1, c_s² = 1/3.
#include <array>

namespace shearperm::lbm {

inline constexpr int kQ = 19;
inline constexpr double kCs2 = 1.0 / 3.0;

// rest, 6 axis neighbours (w = 1/18), 12 edge neighbours (w = 1/36); opposite(q) = q ^ 1 for q >= 1
// by the pairing below (1,2), (3,4), …
inline constexpr std::array<std::array<int, 3>, kQ> kC{{
    {0, 0, 0},
    {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1},
    {1, 1, 0}, {-1, -1, 0}, {1, -1, 0}, {-1, 1, 0},
    {1, 0, 1}, {-1, 0, -1}, {1, 0, -1}, {-1, 0, 1},
    {0, 1, 1}, {0, -1, -1}, {0, 1, -1}, {0, -1, 1},
}};
inline constexpr std::array<double, kQ> kW{
    1.0 / 3.0,
    1.0 / 18, 1.0 / 18, 1.0 / 18, 1.0 / 18, 1.0 / 18, 1.0 / 18,
    1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36,
    1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36,
};
constexpr int opposite(int q) { return q == 0 ? 0 : ((q - 1) ^ 1) + 1; }

}  // namespace shearperm::lbm
