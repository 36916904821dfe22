// comma2k19 segment importer (data/comma2k19_example1/README.md). The segment folder holds NumPy
// arrays (no extension):
//   global_pose/frame_times (N,) boot-clock s, 20 Hz; frame_velocities (N,3) ECEF velocity of the
//   device, m/s; frame_orientations (N,4) Hamilton quaternion [w,x,y,z] with R = ecef_from_device
//   (R_EB, E = ECEF, B = device); processed_log/IMU/gyro/{t (M,), value (M,3)} gyro rate in the
//   device frame, rad/s, ~104 Hz, same clock.
// The device frame B is x forward, y right, z down (FRD) and is kept as B: v_B = R_EB^T v_E.
//
// Time base: the samples are the pose times (20 Hz), where the velocity is given; the gyro is
// linearly interpolated to each pose time from its two neighbours (~9.6 ms apart, so the
// interpolation error is ~(9.6 ms)^2/8 * |dw/dt2|, far below the gyro noise). Pose times outside
// the gyro's span, or with a gyro gap above max_gyro_gap_s, are dropped (and counted in the notes).
// Interpolating at 20 Hz keeps the velocity untouched: it is the smoothed output of comma's offline
// GNSS/IMU/vision optimiser, while the gyro is raw (Android bias-corrected).
#pragma once

#include <string>

#include "estimator/imu_sample.h"
#include "experiments/import/log_import.h"

namespace vfe {

struct Comma2k19ImportOptions {
  // processed_log/IMU/<gyro>: "gyro" (bias-corrected) or "gyro_uncalibrated"
  std::string gyro = "gyro";
  // pose times whose bracketing gyro samples are further apart are dropped
  double max_gyro_gap_s = 0.05;
};

// Imports the segment in DIR. t is seconds from the first kept pose time. Throws std::runtime_error
// naming the file on malformed arrays (wrong dtype or shape, non-finite values, times not
// increasing).
ImuLog ImportComma2k19(const std::string& dir, const Comma2k19ImportOptions& options = {},
                       ImportReport* report = nullptr);

}  // namespace vfe
