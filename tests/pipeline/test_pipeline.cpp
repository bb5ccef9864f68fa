// The campaign's machinery (src/pipeline): the job queue runs every job once whatever the worker
// count and passes a job's failure on; the ledger skips only what was finished under the same
// fingerprint; the closest of the three means.
#include <cstdio>
#include <atomic>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "pipeline/headline.hpp"
#include "pipeline/job_queue.hpp"
#include "pipeline/rev.hpp"
#include "pipeline/stage_ledger.hpp"

namespace shearperm::pipeline {
namespace {

namespace fs = std::filesystem;

TEST(JobQueue, RunsEveryJobExactlyOnceWithAnyWorkerCount) {
  for (int workers : {1, 2, 5}) {
    std::vector<std::atomic<int>> runs(37);
    std::size_t last_done = 0;
    run_jobs(runs.size(), workers, [&](std::size_t i) { ++runs[i]; }, [&](std::size_t done, std::size_t total) {
      EXPECT_EQ(total, 37u);
      EXPECT_EQ(done, last_done + 1);  // serialized, counting up
      last_done = done;
    });
    for (const auto& r : runs) EXPECT_EQ(r.load(), 1) << workers << " workers";
    EXPECT_EQ(last_done, 37u);
  }
}

TEST(JobQueue, PassesTheFirstFailureOn) {
  std::atomic<int> ran{0};
  const auto fail_at_3 = [&](std::size_t i) {
    ++ran;
    if (i == 3) throw std::runtime_error("job 3 failed");
  };
  EXPECT_THROW(run_jobs(100, 1, fail_at_3), std::runtime_error);
  EXPECT_EQ(ran.load(), 4);  // one worker takes jobs in order: none after the failure starts
  ran = 0;
  EXPECT_THROW(run_jobs(100, 2, fail_at_3), std::runtime_error);  // on two the other may finish a few more
  EXPECT_NO_THROW(run_jobs(0, 2, [](std::size_t) { throw std::runtime_error("never"); }));
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("shearperm-ledger-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

TEST(StageLedger, SkipsOnlyWhatFinishedUnderTheSameFingerprint) {
  const fs::path out = fresh_dir("stages");
  {
    StageLedger ledger(out, nlohmann::json::array());
    EXPECT_FALSE(ledger.up_to_date("perm", "a"));
    ledger.record("perm", "a", StageBasis{}, true, 1.5, 4, 0);
    EXPECT_TRUE(ledger.up_to_date("perm", "a"));
    EXPECT_FALSE(ledger.up_to_date("perm", "b"));
  }
  StageLedger reread(out, nlohmann::json::array());  // from stages.json
  EXPECT_TRUE(reread.up_to_date("perm", "a"));
  EXPECT_EQ(reread.stages()["perm"]["jobs_run"], 4);
  reread.record("perm", "a", StageBasis{}, false, 0.0);  // skipped on a rerun: the wall time of the run that made it stays
  EXPECT_EQ(reread.stages()["perm"]["status"], "skipped");
  EXPECT_EQ(reread.stages()["perm"]["wall_s"], 1.5);
  EXPECT_EQ(StageLedger(out, nlohmann::json::array()).stages()["perm"]["jobs_run"], 4);
  reread.invalidate("perm");  // a stage that starts again is not done until it records
  EXPECT_FALSE(StageLedger(out, nlohmann::json::array()).up_to_date("perm", "a"));
  fs::remove_all(out);
}

TEST(StageLedger, JobsAreReusedOnlyUnderTheirFingerprint) {
  const fs::path out = fresh_dir("jobs");
  StageLedger ledger(out, nlohmann::json::array());
  EXPECT_FALSE(ledger.job("perm", "c00", "a"));
  ledger.store_job("perm", "c00", "a", {{"k", 1e-12}});
  ASSERT_TRUE(ledger.job("perm", "c00", "a"));
  EXPECT_EQ((*ledger.job("perm", "c00", "a"))["k"], 1e-12);
  EXPECT_FALSE(ledger.job("perm", "c00", "b"));
  EXPECT_NE(fingerprint_of("perm tau 1.0"), fingerprint_of("perm tau 0.8"));
  EXPECT_EQ(fingerprint_of("x").size(), 16u);
  fs::remove_all(out);
}

TEST(Headline, ClosestAverageIsTheNearestInRatio) {
  upscale::CellAverages a;
  a.arithmetic = 4, a.geometric = 2, a.harmonic = 1;
  EXPECT_EQ(closest_average(2.1, a), "geometric");
  EXPECT_EQ(closest_average(3.5, a), "arithmetic");
  EXPECT_EQ(closest_average(1.1, a), "harmonic");
  EXPECT_EQ(closest_average(0.0, a), "none");
}

}  // namespace
}  // namespace shearperm::pipeline

namespace shearperm::pipeline {
namespace {

TEST(Rev, SlitFlowDissipationFollowsTheSquareOfTheDistanceFromTheMidPlane) {
  // plane Poiseuille flow along x between solid layers j = 0 and j = 23 (fully periodic, body
  // force): 2 ε:ε ∝ (du/dy)² ∝ (y - y_c)², so a centred cube of half-edge a voxels holds the mean
  // Σ_{m=1..a} (m - 1/2)² / a = (4a² - 1) / 12, and the whole domain (22 fluid layers of 24) the mean
  // 2 × 11 (4·11² - 1) / 12 / 24. Exact for the parabola; the LBM's local strain rate is
  // second-order accurate in the bulk.
  lbm::PermeabilityRequest q;
  q.n = {16, 24, 16};  // cubes up to 16 voxels: half-edges up to 8 of the 11 fluid layers each side
  q.solid.assign(16 * 24 * 16, 0);
  for (int k = 0; k < 16; ++k)
    for (int i = 0; i < 16; ++i) q.solid[i + 16 * (0 + 24 * k)] = q.solid[i + 16 * (23 + 24 * k)] = 1;
  q.axis = 0, q.boundary = lbm::Boundary::periodic, q.tolerance = 1e-7, q.max_steps = 200000;
  const lbm::PermeabilityResult r = lbm::compute_permeability(q);
  ASSERT_TRUE(r.converged);
  const double cell = 2.0 * 11 * (4.0 * 121 - 1) / 12 / 24;
  for (const RevPoint& p : rev_curve(r, 4)) {
    const double a = static_cast<double>(p.edge_voxels) / 2;
    const double fluid_layers = std::min(a, 11.0);
    const double cube = fluid_layers * (4 * fluid_layers * fluid_layers - 1) / 12 / a;
    std::printf("[ Rev ] %d-node cube: dissipation / exact - 1 = %+.1e\n", p.edge_voxels, p.normalized_dissipation / (cube / cell) - 1);
    EXPECT_NEAR(p.normalized_dissipation / (cube / cell), 1.0, 1e-5) << p.edge_voxels << " voxels";  // TRT is exact for the parabola
  }
}

}  // namespace
}  // namespace shearperm::pipeline
