// The middle term of the sandwich covariance when NHC violations are correlated in time: a
// heteroskedasticity- and autocorrelation-consistent (HAC) estimate of Var(sum_i s_i) of the
// per-sample scores s_i = rho_i J_i^T W r_i at the final estimate, by non-overlapping batch means
// (docs/vehicle_terms.md, "Covariance").
//
// Bandwidth from the data: Andrews (1991, Econometrica 59(3), eq. 6.4) AR(1) plug-in for the
// Bartlett kernel, S_T = 1.1447 (alpha(1) T)^(1/3) with alpha(1) = sum_a 4 rho_a^2 sigma_a^4 /
// ((1 - rho_a)^6 (1 + rho_a)^2) / sum_a sigma_a^4 / (1 - rho_a)^4 over the score components a the
// estimate moves (rho_a their lag-1 autocorrelation, sigma_a^2 the AR(1) innovation variance).
// Batch means with batch length b is the Bartlett estimator with bandwidth b; b = round(S_T),
// at least 1 and at most T / 20 (at least 20 batches). A score that oscillates (bumps exciting the
// body's roll and pitch) the AR(1) plug-in can match to half its period, where consecutive batch
// sums are anti-correlated and the oscillation counts as variance: b then doubles while the batch
// sums' lag-1 correlation is significantly negative (score_covariance.cc). The batch sums sum to
// the prior's gradient at the optimum, so sum_b S_b S_b^T is scaled by n_b / (n_b - 1).
//
// With revisit_cell_m > 0 the correlation between visits of the same ground on different laps is
// added (revisit_clusters.h: a sample's score counts as correlated with those of its batch and
// with those recorded in the same cell of the dead-reckoned path on another visit): the positive
// part of those cross terms over the basis directions.
#pragma once

#include <Eigen/Core>

#include "estimator/sample_moments.h"

namespace vfe {

struct ScoreCovariance {
  Eigen::MatrixXd B;              // p x p: HAC Var(sum of projected scores) over basis directions
  int batch_samples = 1;          // batch length b
  int batches = 0;                // n_b
  double lag1_correlation = 0.0;  // largest |rho_a| over the estimated directions
  int revisit_cells = 0;          // cells of the dead-reckoned path (0: not clustered by ground)
  int revisited_cells = 0;        // of them, entered more than once
};

// Scores of every sample at (Rbar_VB, lbar_B, k) and drive resistance a_r with weight W, expected
// roll (roll entry 0), Huber weights rho_i = min(1, huber_k / m_i) when huber_k > 0 (else rho_i =
// 1), projected on the columns of basis (kParamDim x p, orthonormal), and their HAC covariance as
// above, clustered by revisits of cells of side revisit_cell_m (m; 0: by time batch only).
ScoreCovariance HacScoreCovariance(const SampleSet& samples, const Eigen::Matrix3d& Rbar_VB,
                                   const Eigen::Vector3d& lbar_B, const VehicleTerms& k,
                                   const ModelConstants& model, const Eigen::Matrix2d& W,
                                   double huber_k, const Eigen::MatrixXd& basis,
                                   double revisit_cell_m);

}  // namespace vfe
