// Frame and time helpers shared by the log importers (log_import.h). The rotations they use
// (ActiveRx, RotationFromHamiltonQuatWxyz, RotationVector, ...) live in estimator/rotation.h.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "estimator/rotation.h"

namespace vfe {

// Body angular rate w_WB_B at each time from attitudes R_WB(t_k), by central differences on SO(3):
// w_B(k) = (log(R_WB(k-1)^T R_WB(k)) + log(R_WB(k)^T R_WB(k+1))) / (t(k+1) - t(k-1)); one-sided at
// the ends. Both rotation vectors are expressed in B at time k exactly (a rotation vector is
// unchanged by its own rotation), so the estimate is second-order accurate for a smooth rate. Needs
// at least 2 samples and strictly increasing t.
std::vector<Eigen::Vector3d> BodyRatesFromAttitudes(const std::vector<double>& t,
                                                    const std::vector<Eigen::Matrix3d>& R_WB);

// Days from 1970-01-01 to the proleptic Gregorian date y-m-d (negative before).
std::int64_t DaysFromCivil(std::int64_t y, unsigned m, unsigned d);

// Linear interpolation of samples y(t) (t strictly increasing) at time tq. Returns false if tq is
// outside [t0, tN] or the bracketing samples are more than max_gap_s apart.
bool InterpolateLinear(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& y,
                       double tq, double max_gap_s, Eigen::Vector3d* value);

// Per-axis white-noise sigma of a sampled rate estimated from lag-1 differences, sqrt(mean |x(k+1)
// - x(k)|^2 / 2): exact for white noise on a signal that changes little between samples (e.g.
// attitudes differenced at 100 Hz).
Eigen::Vector3d WhiteNoiseFromLag1Differences(const std::vector<Eigen::Vector3d>& x);

}  // namespace vfe
