#include "experiments/import/log_import_comma2k19.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "experiments/import/log_import_frames.h"
#include "experiments/import/log_import_npy.h"

namespace vfe {
namespace {

NpyArray ReadArray(const std::string& path, std::size_t rank, std::size_t cols) {
  NpyArray a = ReadNpyFloat64(path);
  if (a.shape.size() != rank || (rank == 2 && a.shape[1] != cols)) {
    throw std::runtime_error(
        path + ": expected shape " +
        (rank == 1 ? std::string("(N,)") : "(N," + std::to_string(cols) + ")"));
  }
  for (std::size_t i = 0; i < a.data.size(); ++i) {
    if (!std::isfinite(a.data[i])) {
      throw std::runtime_error(path + ": non-finite value at flat index " + std::to_string(i));
    }
  }
  return a;
}

std::vector<double> IncreasingTimes(const NpyArray& a, const std::string& path) {
  for (std::size_t k = 1; k < a.data.size(); ++k) {
    if (!(a.data[k] > a.data[k - 1])) {
      throw std::runtime_error(path + ": time not increasing at index " + std::to_string(k));
    }
  }
  return a.data;
}

}  // namespace

ImuLog ImportComma2k19(const std::string& dir, const Comma2k19ImportOptions& options,
                       ImportReport* report) {
  ImportReport local;
  if (!report) report = &local;
  *report = ImportReport{};
  report->source = "comma2k19 segment, " + dir;
  const std::string pose = dir + "/global_pose/";
  const std::string gyro = dir + "/processed_log/IMU/" + options.gyro + "/";

  const std::vector<double> pose_t =
      IncreasingTimes(ReadArray(pose + "frame_times", 1, 1), pose + "frame_times");
  const NpyArray v_E = ReadArray(pose + "frame_velocities", 2, 3);
  const NpyArray q_EB = ReadArray(pose + "frame_orientations", 2, 4);
  const std::vector<double> gyro_t = IncreasingTimes(ReadArray(gyro + "t", 1, 1), gyro + "t");
  const NpyArray gyro_value = ReadArray(gyro + "value", 2, 3);
  if (v_E.rows() != pose_t.size() || q_EB.rows() != pose_t.size()) {
    throw std::runtime_error(
        pose + ": frame_times, frame_velocities and frame_orientations differ in length");
  }
  if (gyro_value.rows() != gyro_t.size()) {
    throw std::runtime_error(gyro + ": t and value differ in length");
  }
  std::vector<Eigen::Vector3d> w_B(gyro_t.size());
  for (std::size_t k = 0; k < gyro_t.size(); ++k) {
    w_B[k] = Eigen::Vector3d(gyro_value(k, 0), gyro_value(k, 1), gyro_value(k, 2));
  }
  report->records_read = pose_t.size();

  ImuLog log;
  log.reserve(pose_t.size());
  std::size_t dropped = 0;
  for (std::size_t k = 0; k < pose_t.size(); ++k) {
    Eigen::Vector3d w;
    if (!InterpolateLinear(gyro_t, w_B, pose_t[k], options.max_gyro_gap_s, &w)) {
      ++dropped;
      continue;
    }
    const Eigen::Matrix3d R_EB = RotationFromHamiltonQuatWxyz(
        Eigen::Vector4d(q_EB(k, 0), q_EB(k, 1), q_EB(k, 2), q_EB(k, 3)));
    ImuSample& s = log.emplace_back();
    s.t = pose_t[k];
    s.v_B = R_EB.transpose() * Eigen::Vector3d(v_E(k, 0), v_E(k, 1), v_E(k, 2));
    s.w_B = w;
  }
  if (log.empty())
    throw std::runtime_error(dir + ": no pose time lies within the gyro's time span");
  const double t0 = log.front().t;
  for (ImuSample& s : log) s.t -= t0;
  report->samples_written = log.size();
  report->notes.push_back(
      "v_B = R^T v_ecef with R = ecef_from_device from the [w,x,y,z] quaternion; B = device FRD");
  report->notes.push_back(
      "gyro (" + options.gyro + ", " + std::to_string(gyro_t.size()) +
      " samples) linearly interpolated to the " + std::to_string(pose_t.size()) + " pose times; " +
      std::to_string(dropped) + " pose times outside the gyro span or in a gyro gap dropped");
  return log;
}

}  // namespace vfe
