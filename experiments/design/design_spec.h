// A design file (`vfe design DESIGN.toml`, docs/design.md): the experiment that gives the car, IMU,
// mountings, nominal and estimator; the accuracy targets; the vehicle's limits and the area; the
// criterion and the search's budget. Every quantity SI inside (rad, m, s), as written in the file
// outside (deg, m, s).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "experiments/sweep/experiment_config.h"
#include "sim/drive_plan.h"
#include "sim/manoeuvre_kind.h"

namespace vfe::experiments {

// What the search minimises: "minimax" (the largest RMSE / target, default), "A" (the sum of
// (RMSE / target)^2), "D" (the geometric mean of the eigenvalues of the target-scaled mean-square
// error matrix), "E" (its largest eigenvalue).
enum class DesignCriterion { kMinimax, kA, kD, kE };
const char* DesignCriterionName(DesignCriterion criterion);

// The ground the plan is driven on: a lot (length x width, any orientation of the path in it) or
// a road (straight_length_m long, lane-width_m wide: straights, speed changes, slalom, lane
// changes).
struct DesignArea {
  bool road = false;
  double length_m = 120.0, width_m = 80.0;  // lot
  double straight_length_m = 0.0;           // road
  double lane_width_m = 3.5;                // road
};

struct DesignSpec {
  std::string source;           // the design file
  std::string experiment_path;  // as resolved (relative to the design file)
  Experiment experiment;        // its one sweep point is the base of every candidate
  DesignCriterion criterion = DesignCriterion::kMinimax;
  // > 0: the best plan (criterion) within this drive time; 0: the shortest plan reaching every
  // target
  double time_budget_s = 0.0;
  // RMSE targets in V (roll, pitch, yaw rad; lever arm x, y, z m); +inf: not targeted
  Vector6d target = Vector6d::Constant(std::numeric_limits<double>::infinity());
  // A plan must be predicted to reach prediction_margin x target: the prediction agrees with the
  // Monte Carlo within about 10 %, and a 300-trial Monte Carlo's RMSE scatters by about 4 %.
  double prediction_margin = 0.9;
  sim::VehicleLimits limits;
  double min_speed_mps = 3.0;
  DesignArea area;
  std::vector<sim::ManoeuvreKind> manoeuvres;  // allowed
  double max_duration_s = 600.0;               // the longest plan the search considers
  int max_evaluations = 60;                    // predictions per template
};

// Reads and checks a design file. Throws ConfigError naming file:line:column and key, e.g.
// "design.toml:7:1: targets.pitch_deg: must be > 0", or a contradiction ("limits.max_speed_mps = 2
// is below limits.min_speed_mps = 3").
DesignSpec LoadDesignSpec(const std::string& path);

}  // namespace vfe::experiments
