#include "experiments/import/log_import_kitti.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "experiments/import/log_import_frames.h"
#include "experiments/import/log_import_text.h"
#include "experiments/io/message_quote.h"

namespace vfe {

Eigen::Matrix3d KittiR_WB(double roll, double pitch, double yaw) {
  return ActiveRz(yaw) * ActiveRy(pitch) * ActiveRx(roll);
}

Eigen::Vector3d KittiBodyVelocity(double roll, double pitch, double yaw, double ve, double vn,
                                  double vu) {
  return KittiR_WB(roll, pitch, yaw).transpose() * Eigen::Vector3d(ve, vn, vu);
}

std::int64_t ParseKittiTimestampNs(const std::string& stamp, const std::string& where) {
  // "YYYY-MM-DD HH:MM:SS.fffffffff"
  int year, month, day, hour, minute, second, consumed = 0;
  if (std::sscanf(stamp.c_str(), "%4d-%2d-%2d %2d:%2d:%2d%n", &year, &month, &day, &hour, &minute,
                  &second, &consumed) != 6 ||
      consumed != 19 || month < 1 || month > 12 || day < 1 || day > 31 || hour > 23 ||
      minute > 59 || second > 60) {
    throw std::runtime_error(where + ": malformed timestamp '" + stamp +
                             "' (expected YYYY-MM-DD HH:MM:SS.fffffffff)");
  }
  std::int64_t fraction_ns = 0;
  if (stamp.size() > 19) {
    const std::size_t digits = stamp.size() - 20;
    if (stamp[19] != '.' || digits < 1 || digits > 9) {
      throw std::runtime_error(where + ": malformed timestamp fraction in " +
                               QuoteForMessage(stamp));
    }
    std::int64_t scale = 1000000000;
    for (std::size_t i = 20; i < stamp.size(); ++i) {
      if (stamp[i] < '0' || stamp[i] > '9') {
        throw std::runtime_error(where + ": malformed timestamp fraction in " +
                                 QuoteForMessage(stamp));
      }
      scale /= 10;
      fraction_ns += (stamp[i] - '0') * scale;
    }
  }
  const std::int64_t days =
      DaysFromCivil(year, static_cast<unsigned>(month), static_cast<unsigned>(day));
  return ((days * 24 + hour) * 60 + minute) * 60 * 1000000000LL + second * 1000000000LL +
         fraction_ns;
}

ImuLog ImportKittiOxts(const std::string& dir, const KittiImportOptions& options,
                       ImportReport* report) {
  ImportReport local;
  if (!report) report = &local;
  *report = ImportReport{};
  report->source = "KITTI raw OXTS, " + dir;
  const std::string oxts_path = dir + "/oxts.txt";
  const std::string stamps_path = dir + "/timestamps.txt";
  const std::vector<std::string> oxts = ReadTextLines(oxts_path);
  const std::vector<std::string> stamps = ReadTextLines(stamps_path);
  if (oxts.empty()) throw std::runtime_error(oxts_path + ": empty file");
  if (oxts.size() != stamps.size()) {
    throw std::runtime_error(dir + ": oxts.txt has " + std::to_string(oxts.size()) +
                             " lines but timestamps.txt has " + std::to_string(stamps.size()));
  }
  report->records_read = oxts.size();

  using C = KittiOxtsColumns;
  ImuLog log;
  log.reserve(oxts.size());
  std::int64_t t0_ns = 0, previous_ns = 0;
  std::size_t vf_mismatches = 0;
  double vf_worst = 0.0;
  for (std::size_t k = 0; k < oxts.size(); ++k) {
    const std::string where = oxts_path + ":" + std::to_string(k + 1);
    const std::vector<std::string_view> fields = SplitWhitespace(oxts[k]);
    if (fields.size() != C::kCount) {
      throw std::runtime_error(where + ": expected " + std::to_string(C::kCount) +
                               " space-separated fields, found " + std::to_string(fields.size()));
    }
    double x[C::kCount];
    for (int c = 0; c < C::kCount; ++c) {
      if (!ParseFiniteDouble(fields[c], &x[c])) {
        throw std::runtime_error(where + ": column " + std::to_string(c) +
                                 ": not a finite number " + QuoteForMessage(fields[c]));
      }
    }
    const std::int64_t t_ns =
        ParseKittiTimestampNs(stamps[k], stamps_path + ":" + std::to_string(k + 1));
    if (k == 0) t0_ns = t_ns;
    if (k > 0 && t_ns <= previous_ns) {
      throw std::runtime_error(stamps_path + ":" + std::to_string(k + 1) +
                               ": time not after the previous line's");
    }
    previous_ns = t_ns;

    ImuSample& s = log.emplace_back();
    s.t = static_cast<double>(t_ns - t0_ns) * 1e-9;
    s.v_B =
        KittiBodyVelocity(x[C::kRoll], x[C::kPitch], x[C::kYaw], x[C::kVe], x[C::kVn], x[C::kVu]);
    s.w_B = Eigen::Vector3d(x[C::kWx], x[C::kWy], x[C::kWz]);
    const double vf_error = std::abs(s.v_B.x() - x[C::kVf]);
    if (vf_error > options.vf_check_tolerance_mps) ++vf_mismatches;
    vf_worst = std::max(vf_worst, vf_error);
  }
  report->samples_written = log.size();
  char note[256];
  std::snprintf(note, sizeof note,
                "v_B = (Rz(yaw) Ry(pitch) Rx(roll))^T [ve, vn, vu]; check against the OXTS forward "
                "speed vf: %zu of "
                "%zu frames differ by more than %.3f m/s (worst %.3f m/s)",
                vf_mismatches, log.size(), options.vf_check_tolerance_mps, vf_worst);
  report->notes.emplace_back(note);
  return log;
}

}  // namespace vfe
