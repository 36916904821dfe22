// Template definitions of sim/manoeuvre_path.h.
#pragma once

#include <cmath>
#include <utility>

namespace vfe::sim {

template <typename CurvatureFn>
ManoeuvrePath PathFromCurvature(double length_m, double step_m, CurvatureFn kappa) {
  std::vector<PathPoint> points;
  points.reserve(static_cast<std::size_t>(length_m / step_m) + 2);
  PathPoint p;
  p.curvature = kappa(0.0);
  points.push_back(p);
  while (p.s < length_m) {
    const double k = kappa(p.s + 0.5 * step_m);  // constant over the step: an exact circular arc
    const double dpsi = k * step_m;
    if (std::abs(dpsi) < 1e-12) {
      p.x += step_m * std::cos(p.heading);
      p.y += step_m * std::sin(p.heading);
    } else {
      p.x += (std::sin(p.heading + dpsi) - std::sin(p.heading)) / k;
      p.y -= (std::cos(p.heading + dpsi) - std::cos(p.heading)) / k;
    }
    p.heading += dpsi;
    p.s += step_m;
    p.curvature = kappa(p.s);
    points.push_back(p);
  }
  return ManoeuvrePath(std::move(points));
}

template <typename OffsetFn>
ManoeuvrePath PathFromOffset(double length_m, double step_m, OffsetFn offset) {
  std::vector<PathPoint> points;
  PathPoint p;
  double x = 0.0;
  double s = 0.0;
  double prev_x = 0.0, prev_y = 0.0;
  while (s <= length_m) {
    const auto [y, dy, ddy] = offset(x);
    s += std::hypot(x - prev_x, y - prev_y);
    p.s = s;
    p.x = x;
    p.y = y;
    p.heading = std::atan(dy);
    p.curvature = ddy / std::pow(1.0 + dy * dy, 1.5);
    points.push_back(p);
    prev_x = x;
    prev_y = y;
    x += step_m / std::sqrt(1.0 + dy * dy);  // about step_m of arc per point
  }
  return ManoeuvrePath(std::move(points));
}

}  // namespace vfe::sim
