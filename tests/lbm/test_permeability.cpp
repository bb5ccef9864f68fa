// The permeability driver: percolating pore extraction (D3Q19 links), mirroring, SI units,
// the dissipation estimate (Eq. 14) and the validity checks that stop bad runs.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <unistd.h>
#include <stdexcept>

#include <gtest/gtest.h>
#include <omp.h>

#include "lbm/percolation.hpp"
#include "lbm/permeability.hpp"

using namespace shearperm::lbm;

namespace {
using Dims = std::array<std::int64_t, 3>;
std::size_t at(const Dims& n, std::int64_t i, std::int64_t j, std::int64_t k) { return static_cast<std::size_t>(i + n[0] * (j + n[1] * k)); }

/// Solid block with a square pore channel of side L along x, one voxel of wall on each side.
PermeabilityRequest duct_request(int L, int length = 2) {
  PermeabilityRequest r;
  r.n = {length, L + 2, L + 2};
  r.solid.assign(static_cast<std::size_t>(length * (L + 2) * (L + 2)), 255);
  for (std::int64_t k = 1; k <= L; ++k)
    for (std::int64_t j = 1; j <= L; ++j)
      for (std::int64_t i = 0; i < length; ++i) r.solid[at(r.n, i, j, k)] = 0;
  r.dx = 1e-5;
  r.boundary = Boundary::periodic;
  r.tolerance = 1e-10;
  r.max_steps = 200000;
  return r;
}
}  // namespace

TEST(Percolation, LinksAreTheLatticeOwnFaceAndEdgeNeighbours) {
  // two pore voxels per layer along x, stepping diagonally: edge-connected (a D3Q19 link) in (x, y)
  const Dims n{4, 4, 1};
  std::vector<std::uint8_t> solid(16, 255);
  for (int i = 0; i < 4; ++i) solid[at(n, i, i, 0)] = 0;
  EXPECT_EQ(keep_percolating_pores(n, solid, 0, {false, false, false}).kept, 4);
  // the same staircase in 3D, each step along (1, 1, 1): corner contacts only, no D3Q19 link
  const Dims m{4, 4, 4};
  std::vector<std::uint8_t> corner(64, 255);
  for (int i = 0; i < 4; ++i) corner[at(m, i, i, i)] = 0;
  const auto p = keep_percolating_pores(m, corner, 0, {false, false, false});
  EXPECT_FALSE(p.percolating());
  EXPECT_EQ(p.removed, 4);
}

TEST(Percolation, IsolatedPoresAreRemovedDeadEndsKept) {
  PermeabilityRequest r = duct_request(4, 10);
  // a thicker wall holding an isolated pore (two voxels from the channel: no D3Q19 link) and a
  // dead end (a pore pocket opening into the channel)
  r.n = {10, 9, 9};
  std::vector<std::uint8_t> thick(10 * 9 * 9, 255);
  for (std::int64_t k = 1; k <= 4; ++k)
    for (std::int64_t j = 1; j <= 4; ++j)
      for (std::int64_t i = 0; i < 10; ++i) thick[at(r.n, i, j, k)] = 0;
  thick[at(r.n, 5, 7, 7)] = 0;  // isolated
  thick[at(r.n, 3, 5, 2)] = 0;  // dead end off the channel wall y = 4
  r.solid = thick;
  const auto p = keep_percolating_pores(r.n, r.solid, 0, {false, false, false});
  EXPECT_EQ(p.kept, 10 * 16 + 1);  // the dead end is connected to both faces through the channel
  EXPECT_EQ(p.removed, 1);
  // blocked channel: nothing percolates, the driver returns k = 0 without running
  for (std::int64_t k = 1; k <= 4; ++k)
    for (std::int64_t j = 1; j <= 4; ++j) r.solid[at(r.n, 5, j, k)] = 255;
  const PermeabilityResult res = compute_permeability(r);
  EXPECT_FALSE(res.percolating);
  EXPECT_EQ(res.k, 0.0);
  EXPECT_EQ(res.steps, 0);
  EXPECT_TRUE(std::isfinite(res.k));
}

TEST(Permeability, DuctInSquareMetresAndDarcy) {
  const int L = 16;
  const PermeabilityRequest r = duct_request(L);
  const PermeabilityResult res = compute_permeability(r);
  ASSERT_TRUE(res.converged);
  // superficial velocity over the whole image (walls included): k_image = k_duct · L² / (L + 2)²
  const double k_duct = res.k * (L + 2) * (L + 2) / (L * L);
  EXPECT_NEAR(k_duct / (0.0351443 * L * L * r.dx * r.dx), 1.0, 5e-3);
  EXPECT_DOUBLE_EQ(res.area, (L + 2) * (L + 2) * r.dx * r.dx);
  EXPECT_DOUBLE_EQ(res.length, 2 * r.dx);
  EXPECT_LT(res.max_mach, 0.01);
  EXPECT_GT(res.mflups, 0.0);
}

// Eq. 14 through the power balance ν Σ 2ε:ε = F·Σu gives k again; the strain rate from the
// non-equilibrium moment is least accurate next to walls, so the two converge with resolution.
TEST(Permeability, DissipationEstimateConvergesToDarcyEstimate) {
  double previous = 1;
  for (int L : {8, 16, 32}) {
    const PermeabilityResult res = compute_permeability(duct_request(L));
    const double gap = std::abs(res.k_dissipation / res.k - 1);
    const double stated = L == 8 ? 0.023 : L == 16 ? 0.0060 : 0.0015;  // the README's −2.3%, −0.60%, −0.15%
    EXPECT_NEAR(res.k_dissipation / res.k - 1, -stated, 0.05 * stated) << L;
    std::printf("[ dissipation ] duct L = %2d: k_dissipation / k - 1 = %+.3e\n", L, res.k_dissipation / res.k - 1);
    EXPECT_LT(gap, previous);
    previous = gap;
  }
  EXPECT_LT(previous, 0.02);
}

// A duct is symmetric under reflection along its axis: mirroring doubles the length, not k.
TEST(Permeability, MirroringASymmetricImageKeepsK) {
  PermeabilityRequest r = duct_request(8, 3);
  const double k = compute_permeability(r).k;
  r.mirror = true;
  const PermeabilityResult mirrored = compute_permeability(r);
  EXPECT_NEAR(mirrored.k, k, 1e-9 * k);
  EXPECT_EQ(mirrored.n[0], 6);
  EXPECT_EQ(mirror_along({2, 1, 1}, {0, 255}, 0), (std::vector<std::uint8_t>{0, 255, 255, 0}));
}

TEST(Permeability, BadRequestsAreRefused) {
  PermeabilityRequest r = duct_request(4);
  auto expect_refused = [](PermeabilityRequest bad, const std::string& says) {
    try {
      compute_permeability(bad);
      ADD_FAILURE() << "accepted: " << says;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  PermeabilityRequest bad = r;
  bad.tau = 0.5;
  expect_refused(bad, "--tau");
  bad = r;
  bad.axis = 3;
  expect_refused(bad, "--axis");
  bad = r;
  bad.solid.assign(bad.solid.size(), 255);
  expect_refused(bad, "all solid");
  bad = r;
  bad.n = {0, 0, 0};
  bad.solid.clear();
  expect_refused(bad, "empty");
}

TEST(Permeability, TooStrongADriveStopsWithTheMachNumber) {
  PermeabilityRequest r = duct_request(16);
  r.gradient = 1e-2;
  try {
    compute_permeability(r);
    ADD_FAILURE() << "a Mach number far above 0.1 was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("Mach number"), std::string::npos) << e.what();
  }
}

// The paper's set-up: pressure on the two faces, no-slip around. A duct is fully developed at any
// length, so the pressure-driven k equals the body-force k, and mass is conserved face to face.
TEST(PressureBoundary, DuctAgreesWithBodyForceAndSeriesSolution) {
  const int L = 12;
  PermeabilityRequest periodic = duct_request(L, 2);
  const double k_periodic = compute_permeability(periodic).k;
  // and the series solution of the duct, 0.0351443 L² over the channel (L² of the image's (L + 2)²
  // cross-section), above it by the second-order error that the L = 8 and 16 ducts bracket (+1.4%
  // and +0.37%, SquareDuct)
  const double series = 0.0351443 * L * L * periodic.dx * periodic.dx * (L * L) / ((L + 2.0) * (L + 2.0));
  EXPECT_GT(k_periodic / series - 1, 0.0037);
  EXPECT_LT(k_periodic / series - 1, 0.014);
  for (int length : {4, 16}) {
    PermeabilityRequest r = duct_request(L, length);
    r.boundary = Boundary::pressure;
    const PermeabilityResult res = compute_permeability(r);
    ASSERT_TRUE(res.converged);
    std::printf("[ pressure ] duct L = %d, length %2d: k / k_body_force - 1 = %+.2e, flux mismatch %.1e, steps %ld\n", L, length,
                res.k / k_periodic - 1, res.flux_mismatch, res.steps);
    EXPECT_NEAR(res.k, k_periodic, 1e-6 * k_periodic);  // the README's "to 1e-6"
    EXPECT_LT(res.flux_mismatch, 1e-11);
    EXPECT_DOUBLE_EQ(res.length, (length + 1) * r.dx);
  }
}

// Lateral axes that wrap (a sheared specimen: periodic in x and z, walls at the platens): a plane
// channel of H = 10 fluid layers between solid layers in z, flow along x, y wrapping. Between
// pressure faces it gives the fully periodic body-force k (which PlanePoiseuille holds exact) to
// 3e-6 (−1.3e-6 measured: the pressure drive's density drop along the channel, as the duct's 6e-7);
// with walls where the image ends instead (the default), y's side walls cut k by 77%.
TEST(PressureBoundary, WrappingLateralAxisGivesThePlaneChannel) {
  const std::int64_t nx = 8, ny = 6, H = 10, nz = H + 2;
  PermeabilityRequest r;
  r.n = {nx, ny, nz};
  r.solid.assign(static_cast<std::size_t>(nx * ny * nz), 0);
  for (std::int64_t j = 0; j < ny; ++j)
    for (std::int64_t i = 0; i < nx; ++i) r.solid[static_cast<std::size_t>(i + nx * j)] = r.solid[static_cast<std::size_t>(i + nx * (j + ny * (nz - 1)))] = 255;
  r.tolerance = 1e-10;
  r.boundary = Boundary::periodic;
  const double k_periodic = compute_permeability(r).k;
  r.boundary = Boundary::pressure;
  r.lateral_periodic = std::array<bool, 2>{true, false};  // y wraps; z keeps its solid layers (and walls beyond)
  const PermeabilityResult wrapped = compute_permeability(r);
  r.lateral_periodic.reset();
  const double walled = compute_permeability(r).k;
  std::printf("[ pressure ] plane channel, y wrapping: k / k_body_force - 1 = %+.2e; y walled: %+.3f\n", wrapped.k / k_periodic - 1,
              walled / k_periodic - 1);
  EXPECT_NEAR(wrapped.k, k_periodic, 3e-6 * k_periodic);
  EXPECT_LT(walled, 0.3 * k_periodic);
}

TEST(PressureBoundary, RefusesMirrorAndNeedsTwoLayers) {
  PermeabilityRequest r = duct_request(4, 1);
  r.boundary = Boundary::pressure;
  EXPECT_THROW(compute_permeability(r), std::invalid_argument);
  r = duct_request(4, 4);
  r.boundary = Boundary::pressure;
  r.mirror = true;
  EXPECT_THROW(compute_permeability(r), std::invalid_argument);
}

// Single-precision storage (deviations from rest, double arithmetic) against double storage.
TEST(Precision, FloatStorageAgreesWithDouble) {
  for (Boundary bc : {Boundary::periodic, Boundary::pressure}) {
    PermeabilityRequest r = duct_request(12, 6);
    r.boundary = bc;
    r.tolerance = 1e-8;
    const double k_double = compute_permeability(r).k;
    r.precision = Precision::single;
    const PermeabilityResult single = compute_permeability(r);
    std::printf("[ precision ] duct, %s: k_float / k_double - 1 = %+.2e\n", bc == Boundary::pressure ? "pressure" : "periodic",
                single.k / k_double - 1);
    EXPECT_TRUE(single.converged);
    EXPECT_NEAR(single.k, k_double, 1e-6 * k_double);  // the README's "within 1e-6"
  }
}

// The README's "bit-identical with 1 and 2 threads": the collision and streaming are per node, the
// jump along the slowest mode (lbm/mode_extrapolation.hpp) is per node too, and the sums that make k
// run in node order, so the thread count cannot change a bit. A random 48 x 10 x 10 pore space
// (3,337 fluid nodes, 27 blocks of the update), pressure-driven along x, checks every 20 steps: two
// jumps inside the compared 800-step run at both thread counts (measured; the first between steps
// 300 and 320, so about 480 steps follow it). Compared bit for bit: k, the dissipation estimate, every
// node's density, velocity and dissipation, and every population (the lattice as the checkpoint after
// the last step stores it, with the jump's history). The earlier 400-step run on four grains made no
// jump (none there even by step 2,850), so a thread dependence of the jump went unseen.
TEST(Permeability, BitIdenticalAtOneAndTwoThreads) {
  PermeabilityRequest r;
  r.n = {48, 10, 10};
  r.dx = 1e-5;
  std::mt19937 rng(11);
  std::bernoulli_distribution solid(0.3);
  r.solid.resize(48 * 10 * 10);
  for (auto& v : r.solid) v = solid(rng) ? 255 : 0;
  r.boundary = Boundary::pressure;
  r.check_every = 20;
  r.tolerance = 1e-14;  // not reached: both runs go to max_steps
  r.max_steps = 800;
  r.checkpoint_interval_s = 0;  // a checkpoint at every check: the last one holds the final lattice
  const auto path = std::filesystem::temp_directory_path() / ("shearperm_threads_ck_" + std::to_string(::getpid()));
  auto run = [&](int threads, std::string& lattice) {
    omp_set_num_threads(threads);
    EXPECT_EQ(omp_get_max_threads(), threads);
    std::filesystem::remove(path);
    PermeabilityRequest each = r;
    each.checkpoint = path.string();
    const PermeabilityResult res = compute_permeability(each);
    std::ifstream in(path, std::ios::binary);
    lattice.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    std::filesystem::remove(path);
    return res;
  };
  const int threads = omp_get_max_threads();
  std::string lattice_one, lattice_two;
  const PermeabilityResult one = run(1, lattice_one);
  const PermeabilityResult two = run(2, lattice_two);
  omp_set_num_threads(threads);
  std::printf("[ threads ] %ld steps, %ld jumps (1 thread), %ld (2 threads)\n", one.steps, one.flow.extrapolations, two.flow.extrapolations);
  EXPECT_GT(one.k, 0.0);
  EXPECT_EQ(one.steps, r.max_steps);
  EXPECT_GE(one.flow.extrapolations, 1);
  EXPECT_EQ(one.flow.extrapolations, two.flow.extrapolations);
  EXPECT_EQ(std::memcmp(&one.k, &two.k, sizeof(double)), 0) << one.k << " vs " << two.k;
  EXPECT_EQ(std::memcmp(&one.k_dissipation, &two.k_dissipation, sizeof(double)), 0) << one.k_dissipation << " vs " << two.k_dissipation;
  for (const auto member : {&FlowField::rho, &FlowField::ux, &FlowField::uy, &FlowField::uz, &FlowField::node_dissipation}) {
    const std::vector<double>&a = one.flow.*member, &b = two.flow.*member;
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  }
  ASSERT_GT(lattice_one.size(), 19 * one.fluid_nodes * sizeof(double));
  EXPECT_TRUE(lattice_one == lattice_two) << "the populations (or the jump's history) differ";
}
