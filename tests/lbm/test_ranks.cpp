// The LBM over MPI ranks (run by ctest as `mpirun -n 2 test_lbm_ranks`): each image is split into
// slabs along the flow axis, solved over the ranks and compared with (a) the one-rank solve of the
// whole image on rank 0 (the same arithmetic at every node and order-free sums, lbm/exact_sum.hpp:
// k, its dissipation estimate, the steps and the kept pore voxels equal bit for bit) and (b) the physics: a square duct against its series solution, the simple cubic
// sphere array against Zick & Homsy (1982), a DEM-like cell (dense random packing). Only EXPECTs
// after the collectives: an early return on one rank would leave the other waiting.
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "lbm/mpi_communicator.hpp"
#include "lbm/permeability.hpp"
#include "dem_like_cell.hpp"

using namespace shearperm;

namespace {

lbm::Communicator* g_world = nullptr;

struct Compared {
  lbm::PermeabilityResult ranks, one;  // `one` on rank 0 only
};

/// `whole` solved over every rank (slabs balanced by pore voxels) and, on rank 0, on one rank.
Compared solve_both_ways(const lbm::PermeabilityRequest& whole) {
  lbm::Communicator& world = *g_world;
  Compared c;
  c.ranks = lbm::compute_permeability_over_ranks(whole, world);
  if (world.rank() == 0) c.one = lbm::compute_permeability(whole);
  return c;
}

/// On rank 0: the decomposed run equals the one-rank run.
void expect_same_as_one_rank(const Compared& c, const char* what) {
  if (g_world->rank() != 0) return;
  std::printf("[ ranks ] %s: k over %d ranks / one rank - 1 = %+.2e (%ld steps)\n", what, g_world->size(), c.ranks.k / c.one.k - 1,
              c.ranks.steps);
  EXPECT_EQ(c.ranks.k, c.one.k) << what;
  EXPECT_EQ(c.ranks.k_dissipation, c.one.k_dissipation) << what;
  EXPECT_EQ(c.ranks.flux_mismatch, c.one.flux_mismatch) << what;
  EXPECT_EQ(c.ranks.steps, c.one.steps) << what;
  EXPECT_EQ(c.ranks.fluid_nodes, c.one.fluid_nodes) << what;
  EXPECT_EQ(c.ranks.percolating_porosity, c.one.percolating_porosity) << what;
}

}  // namespace

// A square duct of 16 x 16 fluid voxels along x between pressure faces: k = 0.0351443 L² (series
// solution, White, "Viscous Fluid Flow", Eq. 3-48); half-way bounce-back puts the walls on the
// image's outer faces. The 2-rank result is held to the one-rank result and to 0.5% of the series.
TEST(Ranks, SquareDuctEqualsOneRankAndTheSeriesSolution) {
  const std::int64_t L = 16;
  lbm::PermeabilityRequest r;
  r.n = {24, L, L};
  r.solid.assign(static_cast<std::size_t>(24 * L * L), 0);
  r.tolerance = 1e-10;
  const Compared c = solve_both_ways(r);
  expect_same_as_one_rank(c, "square duct");
  EXPECT_NEAR(c.ranks.k_lattice / (0.0351443 * L * L), 1.0, 0.005);
}

// A drive far too strong: the Mach check stops the run on every rank at the same check (its maxima
// are reduced over the ranks before the test), with the one-rank run's message: no rank goes on
// alone into the next collective, where it would wait for ever.
TEST(Ranks, DivergingRunStopsEveryRankAlike) {
  lbm::PermeabilityRequest r;
  r.n = {24, 12, 12};
  r.solid.assign(static_cast<std::size_t>(24 * 12 * 12), 0);
  r.gradient = 1e-4, r.tau = 0.52, r.max_steps = 20000;  // steady u ~ G L² / 8ν = 0.27: Mach 0.1 passed after a few hundred steps
  std::string over_ranks, one_rank;
  try {
    lbm::compute_permeability_over_ranks(r, *g_world);
  } catch (const std::runtime_error& e) {
    over_ranks = e.what();
  }
  if (g_world->rank() == 0) {
    try {
      lbm::compute_permeability(r);
    } catch (const std::runtime_error& e) {
      one_rank = e.what();
    }
    std::printf("[ ranks ] diverging duct: %s\n", over_ranks.c_str());
    EXPECT_EQ(over_ranks, one_rank);
  }
  EXPECT_NE(over_ranks.find("Mach number"), std::string::npos) << "rank " << g_world->rank() << ": " << over_ranks;
}

// Simple cubic spheres at φ = 0.216, 16 nodes per diameter, periodic: k / k_Zick-Homsy - 1 =
// -0.029 (the one-rank test's figure, SphereArray.ErrorFallsFrom16To32NodesPerDiameter).
TEST(Ranks, SphereArrayEqualsOneRankAndZickHomsy) {
  constexpr double kPhi = 0.216, kK = 7.442;
  const double radius_per_side = std::cbrt(3.0 * kPhi / (4.0 * std::numbers::pi));
  const auto L = static_cast<std::int64_t>(std::lround(16 / (2.0 * radius_per_side)));
  const double a = static_cast<double>(L) * radius_per_side, c0 = 0.5 * static_cast<double>(L);
  lbm::PermeabilityRequest r;
  r.n = {L, L, L};
  r.solid.assign(static_cast<std::size_t>(L * L * L), 0);
  for (std::int64_t k = 0; k < L; ++k)
    for (std::int64_t j = 0; j < L; ++j)
      for (std::int64_t i = 0; i < L; ++i) {
        const double x = i + 0.5 - c0, y = j + 0.5 - c0, z = k + 0.5 - c0;
        if (x * x + y * y + z * z <= a * a) r.solid[static_cast<std::size_t>(i + L * (j + L * k))] = 255;
      }
  r.boundary = lbm::Boundary::periodic;
  r.tau = 1.5;
  r.tolerance = 1e-8;
  const Compared c = solve_both_ways(r);
  expect_same_as_one_rank(c, "sphere array");
  const double exact = static_cast<double>(L * L * L) / (6.0 * std::numbers::pi * a * kK);
  EXPECT_NEAR(c.ranks.k_lattice / exact - 1, -0.029, 0.0005);
}

// A DEM-like cell (dense random packing of four grains across, 0.05 mm voxels) along each axis, both
// boundary conditions: the same k, steps and percolating pores as one rank.
TEST(Ranks, DemLikeCellEqualsOneRankAlongEveryAxis) {
  const voxel::Image image = test::dem_like_cell();  // 4 grains across, 10 voxels per grain at 0.05 mm
  for (int axis = 0; axis < 3; ++axis)
    for (const lbm::Boundary bc : {lbm::Boundary::pressure, lbm::Boundary::periodic}) {
      lbm::PermeabilityRequest r;
      r.n = image.grid.n;
      r.solid = image.data;
      r.dx = image.grid.dx;
      r.axis = axis;
      r.boundary = bc;
      r.tolerance = 1e-7;
      const Compared c = solve_both_ways(r);
      const std::string what = std::string("DEM-like cell, axis ") + "xyz"[axis] + (bc == lbm::Boundary::pressure ? ", pressure" : ", periodic");
      expect_same_as_one_rank(c, what.c_str());
      EXPECT_TRUE(c.ranks.converged) << what;
    }
  // a sheared specimen's set-ups: pressure faces with both lateral axes wrapping, and a body force
  // with one lateral axis walled (the platens)
  for (const lbm::Boundary bc : {lbm::Boundary::pressure, lbm::Boundary::periodic}) {
    lbm::PermeabilityRequest r;
    r.n = image.grid.n;
    r.solid = image.data;
    r.dx = image.grid.dx;
    r.axis = bc == lbm::Boundary::pressure ? 1 : 0;
    r.boundary = bc;
    r.lateral_periodic = bc == lbm::Boundary::pressure ? std::array<bool, 2>{true, true} : std::array<bool, 2>{false, true};
    r.tolerance = 1e-7;
    expect_same_as_one_rank(solve_both_ways(r), bc == lbm::Boundary::pressure ? "DEM-like cell, y, pressure, x and z wrapping"
                                                                                : "DEM-like cell, x, body force, y walled");
  }
}

// Isolated pores in every slab and a channel that crosses the slab faces: the decomposed
// percolation keeps exactly the voxels the one-rank flood keeps.
TEST(Ranks, PercolationAcrossSlabsKeepsTheOneRankPores) {
  const std::int64_t n = 20;
  lbm::PermeabilityRequest r;
  r.n = {n, n, n};
  r.solid.assign(static_cast<std::size_t>(n * n * n), 255);
  auto open = [&](std::int64_t i, std::int64_t j, std::int64_t k) { r.solid[static_cast<std::size_t>(i + n * (j + n * k))] = 0; };
  for (std::int64_t i = 0; i < n; ++i) {  // a channel along x that steps diagonally in y and z
    const std::int64_t j = 5 + i / 4, k = 5 + i / 5;
    open(i, j, k), open(i, j + 1, k), open(i, j, k + 1), open(i, j + 1, k + 1);
  }
  for (std::int64_t i = 1; i < n; i += 3) open(i, 15, 2);  // pores that touch nothing
  for (std::int64_t j = 0; j < 4; ++j) open(0, 16 + j % 2, 16);      // a dead end from the inlet face
  const Compared c = solve_both_ways(r);
  expect_same_as_one_rank(c, "percolation");
  if (g_world->rank() == 0) EXPECT_EQ(c.ranks.percolating_porosity * n * n * n, 4.0 * n);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  lbm::MpiSession mpi;
  g_world = &mpi.world();
  // only rank 0 reports: the other ranks' listeners are removed
  if (g_world->rank() != 0) delete ::testing::UnitTest::GetInstance()->listeners().Release(::testing::UnitTest::GetInstance()->listeners().default_result_printer());
  const int failed = RUN_ALL_TESTS();
  double any[1] = {static_cast<double>(failed)};
  g_world->max(any);
  return any[0] > 0 ? 1 : 0;
}
