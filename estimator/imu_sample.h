// One logged sample of the IMU/INS: the input of the NHC estimator.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace vfe {

struct ImuSample {
  double t = 0.0;  // time, s
  // v_WBo_B: velocity of the IMU point Bo in W, in B, m/s
  Eigen::Vector3d v_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();  // w_WB_B: angular rate of B in W, in B, rad/s
};

using ImuLog = std::vector<ImuSample>;

// Whether v_B and w_B are finite, in one comparison: x - x is 0 for a finite x and NaN otherwise,
// and a NaN carries through the sum (Eigen's allFinite branches on every component).
inline bool RatesAndVelocityFinite(const ImuSample& s) {
  return (s.v_B - s.v_B).sum() + (s.w_B - s.w_B).sum() == 0.0;
}

}  // namespace vfe
