#include "sim/manoeuvre_geometry.h"

#include <cmath>

namespace vfe::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kLaneChangeLeadM = 20.0, kLaneChangeHoldM = 15.0;

}  // namespace

std::vector<PathSegment> ManoeuvrePattern(ManoeuvreKind kind, double radius_m, int direction,
                                          double line_length_m) {
  const double d = direction;
  switch (kind) {
    case ManoeuvreKind::kCircle:
    case ManoeuvreKind::kUTurn:  // cut at its length (sim/drive_plan.cc)
      return {{2.0 * kPi * radius_m, d / radius_m}};
    case ManoeuvreKind::kFigureEight:
      return {{2.0 * kPi * radius_m, d / radius_m}, {2.0 * kPi * radius_m, -d / radius_m}};
    case ManoeuvreKind::kMultiLine:
      return {{line_length_m, 0.0}, {kPi * radius_m, d / radius_m}};
    case ManoeuvreKind::kStraight:
    case ManoeuvreKind::kStop:
    case ManoeuvreKind::kAccelerate:
    case ManoeuvreKind::kBrake:
      return {{line_length_m, 0.0}};
    case ManoeuvreKind::kSlalom:
    case ManoeuvreKind::kLaneChange:
    case ManoeuvreKind::kRandom:
      break;
  }
  return {};
}

std::tuple<double, double, double> CosineStep(double u) {
  if (u <= 0.0) return {0.0, 0.0, 0.0};
  if (u >= 1.0) return {1.0, 0.0, 0.0};
  return {0.5 * (1.0 - std::cos(kPi * u)), 0.5 * kPi * std::sin(kPi * u),
          0.5 * kPi * kPi * std::cos(kPi * u)};
}

std::tuple<double, double, double> SlalomOffset(
    double x, double amplitude_m, double wavelength_m,
    const std::tuple<double, double, double>& envelope) {
  const double k = 2.0 * kPi / wavelength_m, a = amplitude_m;
  const auto [f, df_x, ddf_x] = envelope;
  const double g = std::sin(k * x), dg = k * std::cos(k * x), ddg = -k * k * std::sin(k * x);
  return std::make_tuple(a * f * g, a * (df_x * g + f * dg),
                         a * (ddf_x * g + 2.0 * df_x * dg + f * ddg));
}

double LaneChangeCycleM(double wavelength_m) {
  const double shift = 0.5 * wavelength_m;
  return kLaneChangeLeadM + shift + kLaneChangeHoldM + shift + kLaneChangeLeadM;
}

std::tuple<double, double, double> LaneChangeOffset(double x, double amplitude_m,
                                                    double wavelength_m) {
  const double lead = kLaneChangeLeadM, shift = 0.5 * wavelength_m, hold = kLaneChangeHoldM;
  const double cycle = lead + shift + hold + shift + lead;
  const double a = amplitude_m;
  const double u = std::fmod(x, cycle);
  const auto [f1, df1, ddf1] = CosineStep((u - lead) / shift);
  const auto [f2, df2, ddf2] = CosineStep((u - lead - shift - hold) / shift);
  return std::make_tuple(a * (f1 - f2), a * (df1 - df2) / shift,
                         a * (ddf1 - ddf2) / (shift * shift));
}

}  // namespace vfe::sim
