#include "sim/drive.h"

#include <cmath>

namespace vfe::sim {

// Over the samples with |v_V| >= min_speed_mps: mean speed |v_V|, RMS of the rates w_V.z (yaw),
// w_V.y (pitch), w_V.x (roll) about the V axes, and RMS of the NHC violation |(v_V.y, v_V.z)| at
// Vo. All zero when no sample counts.
DriveExcitation ComputeExcitation(const Drive& drive, double min_speed_mps) {
  DriveExcitation excitation;
  double speed_sum = 0.0, yaw_sq = 0.0, pitch_sq = 0.0, roll_sq = 0.0, nhc_sq = 0.0;
  long long n = 0;
  for (const VehicleState& state : drive.states) {
    const double speed = state.v_V.norm();
    if (!(speed >= min_speed_mps)) continue;
    ++n;
    speed_sum += speed;
    yaw_sq += state.w_V.z() * state.w_V.z();
    pitch_sq += state.w_V.y() * state.w_V.y();
    roll_sq += state.w_V.x() * state.w_V.x();
    nhc_sq += state.v_V.y() * state.v_V.y() + state.v_V.z() * state.v_V.z();
  }
  if (n == 0) return excitation;
  const double count = static_cast<double>(n);
  excitation.speed_mean_mps = speed_sum / count;
  excitation.yaw_rate_rms_radps = std::sqrt(yaw_sq / count);
  excitation.pitch_rate_rms_radps = std::sqrt(pitch_sq / count);
  excitation.roll_rate_rms_radps = std::sqrt(roll_sq / count);
  excitation.nhc_violation_rms_mps = std::sqrt(nhc_sq / count);
  return excitation;
}

}  // namespace vfe::sim
