#include "sim/manoeuvre.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <tuple>

#include "sim/drive_config.h"
#include "sim/random_stream.h"

namespace vfe::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPathStepM = 0.1;
constexpr double kRandomMaxLateralAccelMps2 = 3.0;

// Smooth step 0 -> 1 over [0, 1] with zero slope at both ends (half a cosine), and its first two
// derivatives.
std::tuple<double, double, double> CosineStep(double u) {
  if (u <= 0.0) return {0.0, 0.0, 0.0};
  if (u >= 1.0) return {1.0, 0.0, 0.0};
  return {0.5 * (1.0 - std::cos(kPi * u)), 0.5 * kPi * std::sin(kPi * u),
          0.5 * kPi * kPi * std::cos(kPi * u)};
}

[[noreturn]] void Bad(const std::string& field, double value, const std::string& requirement) {
  std::ostringstream msg;
  msg << "manoeuvre." << field << " = " << value << ": " << requirement;
  throw DriveConfigError(msg.str());
}

// Speeds for `straight`: repeated cruise / brake / hold / accelerate cycles.
std::vector<double> StraightSpeeds(const ManoeuvreConfig& c, double step_s, std::size_t n) {
  const double v_hi = c.speed_mps, v_lo = 0.4 * c.speed_mps;
  const double ramp_s = (v_hi - v_lo) / c.accel_mps2;
  const double cruise_s = 6.0, hold_s = 3.0;
  const double cycle_s = cruise_s + ramp_s + hold_s + ramp_s;
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = std::fmod(i * step_s, cycle_s);
    if (t < cruise_s) {
      v[i] = v_hi;
    } else if (t < cruise_s + ramp_s) {
      v[i] = v_hi - c.accel_mps2 * (t - cruise_s);
    } else if (t < cruise_s + ramp_s + hold_s) {
      v[i] = v_lo;
    } else {
      v[i] = v_lo + c.accel_mps2 * (t - cruise_s - ramp_s - hold_s);
    }
  }
  return v;
}

// A smooth zero-mean random signal of unit peak bound: a normalised sum of sinusoids with random
// periods in [min_period, max_period] and random phases.
struct RandomSmoothSignal {
  std::vector<double> omega, phase;
  RandomSmoothSignal(RandomEngine& rng, double min_period, double max_period, int count) {
    std::uniform_real_distribution<double> period(min_period, max_period), ph(0.0, 2.0 * kPi);
    for (int k = 0; k < count; ++k) {
      omega.push_back(2.0 * kPi / period(rng));
      phase.push_back(ph(rng));
    }
  }
  double operator()(double x) const {
    double sum = 0.0;
    for (std::size_t k = 0; k < omega.size(); ++k) sum += std::sin(omega[k] * x + phase[k]);
    return sum / std::sqrt(0.5 * omega.size());  // unit RMS
  }
};

}  // namespace

SpeedProfile::SpeedProfile(double step_s, std::vector<double> speed_mps)
    : step_s_(step_s), speed_mps_(std::move(speed_mps)) {
  max_speed_mps_ = *std::max_element(speed_mps_.begin(), speed_mps_.end());
}

double SpeedProfile::SpeedAt(double t) const {
  const double u = t / step_s_;
  if (u <= 0.0) return speed_mps_.front();
  const std::size_t i = static_cast<std::size_t>(u);
  if (i + 1 >= speed_mps_.size()) return speed_mps_.back();
  const double f = u - i;
  return (1.0 - f) * speed_mps_[i] + f * speed_mps_[i + 1];
}

double SpeedProfile::AccelerationAt(double t) const {
  const double u = t / step_s_;
  if (u <= 0.0) return 0.0;
  const std::size_t i = static_cast<std::size_t>(u);
  if (i + 1 >= speed_mps_.size()) return 0.0;
  return (speed_mps_[i + 1] - speed_mps_[i]) / step_s_;
}

bool IsKnownManoeuvre(const std::string& name) {
  return name == "straight" || name == "circle" || name == "figure-eight" || name == "slalom" ||
         name == "lane-change" || name == "multi-line" || name == "random";
}

void ValidateManoeuvreConfig(const ManoeuvreConfig& c) {
  if (!IsKnownManoeuvre(c.name)) {
    throw DriveConfigError(
        "manoeuvre.name = '" + c.name +
        "': unknown manoeuvre (straight, circle, figure-eight, slalom, lane-change, multi-line, "
        "random)");
  }
  if (!(c.speed_mps >= 1.0 && c.speed_mps <= 40.0))
    Bad("speed_mps", c.speed_mps, "must be in [1, 40] m/s");
  if (c.direction != 1 && c.direction != -1)
    Bad("direction", c.direction, "must be +1 (left) or -1 (right)");
  const bool turns = c.name == "circle" || c.name == "figure-eight" || c.name == "multi-line" ||
                     c.name == "random";
  if (turns && !(c.radius_m >= 5.0 && c.radius_m <= 1000.0))
    Bad("radius_m", c.radius_m, "must be in [5, 1000] m");
  if (turns && c.name != "random" && c.speed_mps * c.speed_mps / c.radius_m > 8.0) {
    Bad("speed_mps", c.speed_mps,
        "gives more than 8 m/s^2 lateral acceleration on radius_m (beyond the tyres)");
  }
  if (c.name == "slalom" || c.name == "lane-change") {
    if (!(c.amplitude_m > 0.0 && c.amplitude_m <= 10.0))
      Bad("amplitude_m", c.amplitude_m, "must be in (0, 10] m");
    if (!(c.wavelength_m >= 10.0 && c.wavelength_m <= 1000.0)) {
      Bad("wavelength_m", c.wavelength_m, "must be in [10, 1000] m");
    }
  }
  if (c.name == "straight" && !(c.accel_mps2 > 0.0 && c.accel_mps2 <= 6.0)) {
    Bad("accel_mps2", c.accel_mps2, "must be in (0, 6] m/s^2");
  }
  if (c.name == "multi-line" && !(c.line_length_m >= 10.0 && c.line_length_m <= 10000.0)) {
    Bad("line_length_m", c.line_length_m, "must be in [10, 10000] m");
  }
}

Manoeuvre MakeManoeuvre(const ManoeuvreConfig& c, double duration_s, double lead_in_s,
                        std::uint64_t seed) {
  ValidateManoeuvreConfig(c);
  RandomEngine rng = MakeStream(seed, 0, 0, RandomPurpose::kDrive);
  const double d = c.direction;

  // Speed profile, 0.05 s steps over the drive.
  const double speed_step_s = 0.05;
  const std::size_t n_speed = static_cast<std::size_t>(duration_s / speed_step_s) + 2;
  std::vector<double> speeds;
  if (c.name == "straight") {
    speeds = StraightSpeeds(c, speed_step_s, n_speed);
  } else if (c.name == "random") {
    const RandomSmoothSignal signal(rng, 15.0, 60.0, 6);
    speeds.resize(n_speed);
    for (std::size_t i = 0; i < n_speed; ++i) {
      speeds[i] = c.speed_mps * (1.0 + 0.25 * std::tanh(signal(i * speed_step_s)));
    }
  } else {
    speeds.assign(n_speed, c.speed_mps);
  }
  Manoeuvre m;
  m.speed = SpeedProfile(speed_step_s, std::move(speeds));
  const double length = 1.2 * m.speed.max_speed_mps() * (duration_s + lead_in_s) + 100.0;

  // Piecewise-constant curvature paths: segments repeated until the path is long enough.
  std::vector<PathSegment> pattern;
  if (c.name == "straight") {
    pattern = {{length, 0.0}};
  } else if (c.name == "circle") {
    pattern = {{2.0 * kPi * c.radius_m, d / c.radius_m}};
  } else if (c.name == "figure-eight") {
    pattern = {{2.0 * kPi * c.radius_m, d / c.radius_m}, {2.0 * kPi * c.radius_m, -d / c.radius_m}};
  } else if (c.name == "multi-line") {
    pattern = {{c.line_length_m, 0.0}, {kPi * c.radius_m, d / c.radius_m}};
  }
  if (!pattern.empty()) {
    std::vector<PathSegment> segments;
    double total = 0.0;
    while (total < length) {
      for (const PathSegment& seg : pattern) {
        segments.push_back(seg);
        total += seg.length_m;
      }
    }
    m.path = PathFromSegments(segments, kPathStepM);
  } else if (c.name == "random") {
    const RandomSmoothSignal signal(rng, 40.0, 250.0, 8);
    const double v_max = m.speed.max_speed_mps();
    const double kappa_max =
        std::min(1.0 / c.radius_m, kRandomMaxLateralAccelMps2 / (v_max * v_max));
    m.path = PathFromCurvature(length, kPathStepM,
                               [&](double s) { return kappa_max * std::tanh(signal(s)); });
  } else if (c.name == "slalom") {
    const double k = 2.0 * kPi / c.wavelength_m, a = d * c.amplitude_m;
    m.path = PathFromOffset(length, kPathStepM, [&](double x) {
      const auto [f, df, ddf] =
          CosineStep(x / c.wavelength_m);  // fade-in over the first wavelength
      const double g = std::sin(k * x), dg = k * std::cos(k * x), ddg = -k * k * std::sin(k * x);
      const double df_x = df / c.wavelength_m, ddf_x = ddf / (c.wavelength_m * c.wavelength_m);
      return std::make_tuple(a * f * g, a * (df_x * g + f * dg),
                             a * (ddf_x * g + 2.0 * df_x * dg + f * ddg));
    });
  } else {  // lane-change
    const double lead = 20.0, shift = 0.5 * c.wavelength_m, hold = 15.0;
    const double cycle = lead + shift + hold + shift + lead;
    const double a = d * c.amplitude_m;
    m.path = PathFromOffset(length, kPathStepM, [&](double x) {
      const double u = std::fmod(x, cycle);
      const auto [f1, df1, ddf1] = CosineStep((u - lead) / shift);
      const auto [f2, df2, ddf2] = CosineStep((u - lead - shift - hold) / shift);
      return std::make_tuple(a * (f1 - f2), a * (df1 - df2) / shift,
                             a * (ddf1 - ddf2) / (shift * shift));
    });
  }
  return m;
}

}  // namespace vfe::sim
