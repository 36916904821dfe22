#include "experiments/import/log_import_novatel.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "experiments/import/log_import_frames.h"
#include "experiments/import/log_import_text.h"
#include "experiments/io/message_quote.h"

namespace vfe {
namespace {

// Index of the header column whose name (before any '(') is `name`.
std::size_t FindColumn(const std::vector<std::string_view>& header, const std::string& name,
                       const std::string& where) {
  for (std::size_t c = 0; c < header.size(); ++c) {
    std::string_view h = header[c];
    const std::size_t paren = h.find('(');
    if (paren != std::string_view::npos) h = h.substr(0, paren);
    while (!h.empty() && h.back() == ' ') h.remove_suffix(1);
    while (!h.empty() && h.front() == ' ') h.remove_prefix(1);
    if (h == name) return c;
  }
  throw std::runtime_error(where + ": missing column '" + name +
                           "' (need gps_time, ve, vn, vu, roll, pitch, yaw)");
}

}  // namespace

Eigen::Matrix3d NovatelR_WB(double roll, double pitch, double yaw) {
  return ActiveRz(M_PI / 2 - yaw) * ActiveRy(-pitch) * ActiveRx(roll);
}

std::int64_t ParseNovatelTimeMs(const std::string& stamp, const std::string& where) {
  int year, month, day, hour, minute, second, ms, consumed = 0;
  if (std::sscanf(stamp.c_str(), "%4d-%2d-%2d-%2d-%2d-%2d-%3d%n", &year, &month, &day, &hour,
                  &minute, &second, &ms, &consumed) != 7 ||
      consumed != static_cast<int>(stamp.size()) || stamp.size() != 23 || month < 1 || month > 12 ||
      day < 1 || day > 31 || hour > 23 || minute > 59 || second > 60 || ms < 0) {
    throw std::runtime_error(where + ": malformed time '" + stamp +
                             "' (expected YYYY-MM-DD-HH-MM-SS-mmm)");
  }
  const std::int64_t days =
      DaysFromCivil(year, static_cast<unsigned>(month), static_cast<unsigned>(day));
  return (((days * 24 + hour) * 60 + minute) * 60 + second) * 1000 + ms;
}

ImuLog ImportNovatelEnu(const std::string& path, ImportReport* report) {
  ImportReport local;
  if (!report) report = &local;
  *report = ImportReport{};
  report->source = "NovAtel ENU CSV, " + path;
  const std::vector<std::string> lines = ReadTextLines(path);
  if (lines.empty()) throw std::runtime_error(path + ": empty file");
  const std::vector<std::string_view> header = SplitOn(lines[0], ',');
  const std::string where_header = path + ":1";
  const std::size_t c_time = FindColumn(header, "gps_time", where_header);
  const std::size_t c_ve = FindColumn(header, "ve", where_header);
  const std::size_t c_vn = FindColumn(header, "vn", where_header);
  const std::size_t c_vu = FindColumn(header, "vu", where_header);
  const std::size_t c_roll = FindColumn(header, "roll", where_header);
  const std::size_t c_pitch = FindColumn(header, "pitch", where_header);
  const std::size_t c_yaw = FindColumn(header, "yaw", where_header);

  std::vector<double> t;
  std::vector<Eigen::Vector3d> v_B;
  std::vector<Eigen::Matrix3d> R_WB;
  std::int64_t t0_ms = 0, previous_ms = 0;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    if (lines[k].empty()) continue;
    const std::string where = path + ":" + std::to_string(k + 1);
    const std::vector<std::string_view> fields = SplitOn(lines[k], ',');
    if (fields.size() != header.size()) {
      throw std::runtime_error(where + ": expected " + std::to_string(header.size()) +
                               " fields as in the header, found " + std::to_string(fields.size()));
    }
    auto number = [&](std::size_t c) {
      double x;
      if (!ParseFiniteDouble(fields[c], &x)) {
        throw std::runtime_error(where + ": column " + std::to_string(c + 1) + " (" +
                                 std::string(header[c]) + "): not a finite number " +
                                 QuoteForMessage(fields[c]));
      }
      return x;
    };
    const std::int64_t ms = ParseNovatelTimeMs(std::string(fields[c_time]), where);
    if (t.empty()) t0_ms = ms;
    if (!t.empty() && ms <= previous_ms) {
      throw std::runtime_error(where + ": time not after the previous row's");
    }
    previous_ms = ms;
    const Eigen::Matrix3d R = NovatelR_WB(number(c_roll), number(c_pitch), number(c_yaw));
    t.push_back(static_cast<double>(ms - t0_ms) * 1e-3);
    v_B.push_back(R.transpose() * Eigen::Vector3d(number(c_ve), number(c_vn), number(c_vu)));
    R_WB.push_back(R);
  }
  if (t.size() < 2) throw std::runtime_error(path + ": fewer than 2 data rows");
  report->records_read = t.size();
  const std::vector<Eigen::Vector3d> w_B = BodyRatesFromAttitudes(t, R_WB);
  ImuLog log(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) log[k] = ImuSample{t[k], v_B[k], w_B[k]};
  report->samples_written = log.size();
  report->notes.push_back(
      "v_B = (Rz(pi/2 - yaw) Ry(-pitch) Rx(roll))^T [ve, vn, vu], B = FLU; no gyro in the source: "
      "w_B differenced "
      "from the attitudes (central differences on SO(3))");
  const Eigen::Vector3d noise = WhiteNoiseFromLag1Differences(w_B);
  char note[320];
  std::snprintf(note, sizeof note,
                "rate noise of the differenced attitudes (lag-1 differences): x %.2g, y %.2g, z "
                "%.2g rad/s; give "
                "vfe estimate --gyro-noise-radps %.2g so that this noise is not taken for rotation",
                noise.x(), noise.y(), noise.z(), noise.maxCoeff());
  report->notes.push_back(note);
  return log;
}

}  // namespace vfe
