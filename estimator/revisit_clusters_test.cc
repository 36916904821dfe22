#include "estimator/revisit_clusters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <unordered_map>
#include <vector>

namespace vfe {
namespace {

struct Path {
  std::vector<double> v, w_z, t;
};

// A circle of radius r at speed v, sampled at rate_hz for `laps` laps (counter-clockwise).
Path Circle(double r, double v, double rate_hz, double laps) {
  Path p;
  const auto n = static_cast<std::size_t>(laps * 2.0 * M_PI * r / v * rate_hz);
  for (std::size_t i = 0; i < n; ++i) {
    p.v.push_back(v);
    p.w_z.push_back(v / r);
    p.t.push_back(static_cast<double>(i) / rate_hz);
  }
  return p;
}

TEST(RevisitClustersTest, LapsOfACircleEnterTheSameCellsAgain) {
  const Path p = Circle(25.0, 10.0, 100.0, 3.0);
  const RevisitCells c = DeadReckonedCells(p.v.data(), p.w_z.data(), p.t.data(), p.t.size(), 10.0);
  // the 157 m circle crosses about 20 cells of 10 m (a cell is crossed where the path cuts it)
  EXPECT_GT(c.cells, 14);
  EXPECT_LT(c.cells, 30);
  // every cell of the lap is entered again on the next two laps (one may be cut only near the
  // start, where the path begins)
  EXPECT_GE(c.revisited, c.cells - 1);
}

TEST(RevisitClustersTest, AStraightLineEntersEachCellOnce) {
  Path p;
  for (int i = 0; i < 10000; ++i) {
    p.v.push_back(10.0);
    p.w_z.push_back(0.0);
    p.t.push_back(i / 100.0);
  }
  const RevisitCells c = DeadReckonedCells(p.v.data(), p.w_z.data(), p.t.data(), p.t.size(), 10.0);
  EXPECT_EQ(c.cells, 100);  // 1000 m
  EXPECT_EQ(c.revisited, 0);
}

TEST(RevisitClustersTest, AGapInTimeIsNotADrive) {
  Path p = Circle(25.0, 10.0, 100.0, 0.5);
  for (double& t : p.t) t += t > 3.0 ? 600.0 : 0.0;  // ten minutes standing still after 3 s
  const RevisitCells c = DeadReckonedCells(p.v.data(), p.w_z.data(), p.t.data(), p.t.size(), 10.0);
  EXPECT_LT(c.cells, 15);  // half a lap; 600 s at 10 m/s would have crossed hundreds of cells
}

// The path wandering over a cell's edge enters the cell twice within one batch, which holds the
// two visits' correlation already: nothing is added twice.
TEST(RevisitClustersTest, VisitsWithinOneBatchAreNotCountedTwice) {
  const std::vector<double> a = {1.0, 2.0, 3.0, 4.0, 5.0, 6.0};
  const std::vector<std::int64_t> cell = {7, 7, 8, 7, 9, 9};  // cell 7 entered twice
  // one batch of all six samples: no cross term; batches of three: the visits {1, 2} and {4} are
  // in different batches, 2 (1 + 2) 4 of cross terms
  EXPECT_EQ(CrossVisitOuter({a.data()}, a.size(), 6, cell)(0, 0), 0.0);
  EXPECT_EQ(CrossVisitOuter({a.data()}, a.size(), 3, cell)(0, 0), 2.0 * 3.0 * 4.0);
}

TEST(RevisitClustersTest, NothingToAddWhereNoCellIsEnteredTwice) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> gauss;
  const std::size_t n = 1000;
  std::vector<double> a(n);
  std::vector<std::int64_t> cell(n);
  for (std::size_t i = 0; i < n; ++i)
    a[i] = gauss(rng), cell[i] = static_cast<std::int64_t>(i / 37);
  EXPECT_EQ(CrossVisitOuter({a.data(), nullptr}, n, 10, cell).cwiseAbs().maxCoeff(), 0.0);
}

// Scores tied to the ground (a value per place on the lap, the same on every lap: the road's
// bumps) plus white noise, one sample per place per lap: the per-sample sum (batches of 1 sample)
// plus the cross-visit sum is unbiased for the variance of their total over draws of the road
// (measured: 1.022), where the per-sample sum alone misses the laps' correlation (0.400 with 4
// laps: 2 of the 4^2 + 4 that each place adds).
TEST(RevisitClustersTest, CrossVisitsEstimateTheVarianceOfScoresTiedToTheGround) {
  const double laps = 4.0;
  const Path p = Circle(25.0, 10.0, 20.0, laps);
  const std::size_t n = p.t.size(), per_lap = static_cast<std::size_t>(n / laps);
  const RevisitCells c = DeadReckonedCells(p.v.data(), p.w_z.data(), p.t.data(), n, 10.0);
  // the variance of the total: each place's road value (unit variance) counted once per lap it is
  // driven over, plus the noise
  std::vector<double> laps_over(per_lap, 0.0);
  for (std::size_t i = 0; i < n; ++i) laps_over[i % per_lap] += 1.0;
  double truth = static_cast<double>(n);
  for (const double m : laps_over) truth += m * m;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> gauss;
  double sum_with_visits = 0.0, sum_per_sample = 0.0;
  const int draws = 400;
  for (int d = 0; d < draws; ++d) {
    std::vector<double> road(per_lap);
    for (double& r : road) r = gauss(rng);
    std::vector<double> s(n);
    double per_sample = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      s[i] = road[i % per_lap] + gauss(rng);
      per_sample += s[i] * s[i];
    }
    sum_per_sample += per_sample;
    sum_with_visits += per_sample + CrossVisitOuter({s.data()}, n, 1, c.cell)(0, 0);
  }
  std::printf("with the cross-visit sum %.3f, per sample %.3f of the variance\n",
              sum_with_visits / draws / truth, sum_per_sample / draws / truth);
  // each draw's estimate rests on about 20 cells and scatters by sqrt(2 / 20) of its mean: 400
  // draws fix the mean to 1.6 %
  EXPECT_NEAR(sum_with_visits / draws / truth, 1.0, 0.06);
  EXPECT_LT(sum_per_sample / draws / truth, 0.5);
}

}  // namespace
}  // namespace vfe
