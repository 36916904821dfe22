// KITTI raw OXTS importer (data/kitti_raw_oxts/README.md). A drive folder holds oxts.txt (30
// space-separated columns per line, line k = frame k) and timestamps.txt (line k = UTC time of
// frame k, "YYYY-MM-DD HH:MM:SS.fffffffff").
//
// Frames (README): W is local ENU (x east, y north, z up); B is the OXTS unit frame, x forward, y
// left, z up. Attitude R_WB = Rz(yaw) Ry(pitch) Rx(roll) with ACTIVE rotations (roll + = left side
// up, pitch + = front down, yaw 0 = east, + counter-clockwise), so v_B = R_WB^T [ve, vn, vu]. The
// gyro columns 17-19 (wx, wy, wz) are already w_WB_B. Columns vf, vl, vu are in the heading-aligned
// level frame, not B; only vf serves as a check.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "estimator/imu_sample.h"
#include "experiments/import/log_import.h"

namespace vfe {

// Column indices of oxts.txt (0-based, dataformat.txt).
struct KittiOxtsColumns {
  static constexpr int kRoll = 3, kPitch = 4, kYaw = 5;
  static constexpr int kVn = 6, kVe = 7, kVf = 8, kVl = 9, kVu = 10;
  static constexpr int kWx = 17, kWy = 18, kWz = 19;
  static constexpr int kCount = 30;
};

// R_WB of the OXTS unit from its roll, pitch, yaw (rad): Rz(yaw) Ry(pitch) Rx(roll), active
// rotations.
Eigen::Matrix3d KittiR_WB(double roll, double pitch, double yaw);

// v_B = R_WB^T [ve, vn, vu]: the OXTS unit's velocity in its own frame.
Eigen::Vector3d KittiBodyVelocity(double roll, double pitch, double yaw, double ve, double vn,
                                  double vu);

// Nanoseconds since 1970-01-01 00:00:00 UTC of a KITTI timestamp "YYYY-MM-DD HH:MM:SS.fffffffff" (1
// to 9 fraction digits). Throws std::runtime_error naming `where` on a malformed stamp.
std::int64_t ParseKittiTimestampNs(const std::string& stamp, const std::string& where);

struct KittiImportOptions {
  // Frames whose body-frame forward velocity differs from the OXTS vf by more than this are
  // reported in the notes (the README lists ~47 interpolated sync frames in 2011_10_03_drive_0027);
  // they are kept, as the source has them.
  double vf_check_tolerance_mps = 0.015;
};

// Imports DIR/oxts.txt and DIR/timestamps.txt. t is seconds from the first frame. Throws
// std::runtime_error naming the file and line on malformed input (wrong column count, non-numeric
// field, time not increasing).
ImuLog ImportKittiOxts(const std::string& dir, const KittiImportOptions& options = {},
                       ImportReport* report = nullptr);

}  // namespace vfe
