// Scores clustered by the ground they were recorded on, for the HAC middle term of the sandwich
// (score_covariance.h, docs/vehicle_terms.md "Covariance").
//
// NHC violations tied to the road (bumps, ruts, camber) repeat wherever the car passes the same
// spot again: on a closed course every lap drives over the same ground, so the scores of samples a
// lap apart are correlated however far apart in time they are (a figure-eight's laps are 30 s
// apart; the batch means of score_covariance.h see correlation over a few seconds only). Treating
// the laps as independent under-states the variance of the summed scores by up to the number of
// laps: on the MuJoCo car's bumpy figure-eight (100 drives, each its own stretch of road, 3.8
// laps), the lever arm's y scattered 1.96 times its reported sigma.
//
// The path of Vo is dead-reckoned in the ground plane from the forward speed and the yaw rate about
// V's z axis (x_{i+1} = x_i + v_i dt_i (cos psi_i, sin psi_i), psi_{i+1} = psi_i + w_z,i dt_i), and
// the plane is cut into square cells; a visit is a run of consecutive samples in one cell. The
// time batches of score_covariance.h hold the correlation within a visit (and between visits close
// in time); what they miss is the correlation between visits of the same cell on different laps,
// sum over cells of sum over pairs of its visits v != v' of S_v S_v'^T (S the score sums over a
// visit), whose positive part is added to them: two samples' scores count as correlated when they
// share a batch or were recorded on the same ground on different visits (the pair indicator of a
// multiway clustering: Cameron, Gelbach and Miller, "Robust inference with multiway clustering", J.
// Business & Economic Statistics 29(2), 2011). A drive that enters no cell twice keeps its time
// batches' estimate exactly. Dead reckoning drifts (a 1e-4 rad/s yaw-rate error turns a 300 m lap
// by 0.03 rad, about 3 m at its far end), which cells of 10 m absorb.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace vfe {

// Default cell side, m: larger than a lap's dead-reckoning drift and than the along-path reach of
// a bump's response (about 1 s at 10 m/s), and small enough that one lap of a 25 m figure-eight
// crosses about 30 cells.
inline constexpr double kDefaultRevisitCellM = 10.0;

struct RevisitCells {
  std::vector<std::int64_t> cell;  // per sample: the cell its dead-reckoned position lies in
  int cells = 0;                   // distinct cells
  int revisited = 0;               // cells entered more than once (a lap, or a turn back)
};

// The cells of n samples with forward speed v (m/s, along V's x axis), yaw rate w_z (rad/s, about
// V's z axis) and times t (s, increasing), for cells of side cell_m (> 0). A time step longer than
// twice the median step (a gap: samples dropped while the car stood, or outliers) is integrated as
// twice the median step. The path is integrated over segments of about 0.1 s, and every sample of
// a segment takes the cell of the segment's start.
RevisitCells DeadReckonedCells(const double* v, const double* w_z, const double* t, std::size_t n,
                               double cell_m);

// The cross-visit sum of outer products of the p score series columns[a][0..n) (a null column is
// all zeros) over the cells `cell`: sum over cells entered more than once of S_c S_c^T - sum over
// its visits of S_v S_v^T (S_c the score sum over the cell, S_v over a visit), less the pairs of
// visits that share a batch of `batch` consecutive samples (the batches hold them). Zero when no
// cell is entered twice. Symmetric, not definite: added to the batches' sum it may need its
// negative eigenvalues cut (score_covariance.cc). At most 16 columns (std::invalid_argument).
Eigen::MatrixXd CrossVisitOuter(const std::vector<const double*>& columns, std::size_t n,
                                std::size_t batch, const std::vector<std::int64_t>& cell);

}  // namespace vfe
