// NovAtel ENU CSV importer (data/pjlab_novatel_straight/README.md): a header line, then
//   gps_time (YYYY-MM-DD-HH-MM-SS-mmm), x, y, z (local ENU position, m), ve, vn, vu (m/s), roll,
//   pitch, yaw (rad)
// at 100 Hz. The header's velocity names carry units ("ve(m/3)" is a typo in the source); columns
// are found by the name before '('.
//
// Frames (README): W is local ENU; B is the INS body frame, x forward, y left, z up (FLU). NovAtel
// angles: pitch + = nose up, roll + = right side down, yaw an azimuth (clockwise from north).
// Hence, with ACTIVE rotations, R_WB = Rz(pi/2 - yaw) Ry(-pitch) Rx(roll) and v_B = R_WB^T [ve, vn,
// vu]. There is no gyro column: w_B is differenced from the attitudes on SO(3)
// (BodyRatesFromAttitudes, log_import_frames.h). The angles are printed with 6 decimals (1e-6 rad),
// so the central difference over 20 ms quantises the rate to about 5e-5 rad/s.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "estimator/imu_sample.h"
#include "experiments/import/log_import.h"

namespace vfe {

// R_WB of the INS from NovAtel roll, pitch, azimuth yaw (rad), W = ENU, B = FLU.
Eigen::Matrix3d NovatelR_WB(double roll, double pitch, double yaw);

// Milliseconds since 1970-01-01 of "YYYY-MM-DD-HH-MM-SS-mmm" (as written, GPS or UTC alike). Throws
// std::runtime_error naming `where` if malformed.
std::int64_t ParseNovatelTimeMs(const std::string& stamp, const std::string& where);

// Imports the CSV at PATH. t is seconds from the first row. Throws std::runtime_error naming the
// file and line on malformed input (missing column, non-numeric field, time not increasing).
ImuLog ImportNovatelEnu(const std::string& path, ImportReport* report = nullptr);

}  // namespace vfe
