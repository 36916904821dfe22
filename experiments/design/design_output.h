// What `vfe design` writes (docs/design.md): the chosen plan as a runnable experiment file, each
// segment's share of each parameter's information, the driver's instruction card and design.json.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "experiments/design/plan_search.h"

namespace vfe::experiments {

// The spec's experiment file with its drive replaced by the plan ([[drive.segments]]; the
// [drive.manoeuvre] table and drive.duration_s removed), its name `NAME_design`, and `trials`.
std::string PlanExperimentToml(const DesignSpec& spec,
                               const std::vector<sim::DriveSegment>& segments, std::int64_t trials);

// Per segment, the share of each parameter's information (roll, pitch, yaw, lever arm x, y, z in
// V) it carries: 1 - sigma_all^2 / sigma_without^2 from the noise-only covariance at zero roll
// error with the segment's samples left out (1: nothing else determines it). Shares need not sum
// to 1: segments that determine a parameter only together share it.
std::vector<Vector6d> SegmentInformationShares(const DesignSpec& spec,
                                               const std::vector<sim::DriveSegment>& segments);

// One line per segment for the test driver: "1. 0-42 s: figure-eight left-first, radius 18 m at
// 8.5 m/s (42 s)".
std::vector<std::string> InstructionCard(const std::vector<sim::DriveSegment>& segments,
                                         const sim::VehicleLimits& limits);

// The Monte Carlo of the chosen plan (--verify-trials): per parameter its achieved RMSE, spread,
// bias and the bias's standard error over the drives (drive_clustered_mean.h; NaN with one
// drive), over the usable trials.
struct Verification {
  std::int64_t trials = 0, usable = 0;
  Vector6d rmse = Vector6d::Zero(), spread = Vector6d::Zero(), bias = Vector6d::Zero(),
           bias_se = Vector6d::Zero();
  std::string results_path;
};
Verification VerifyFromResults(const std::string& results_path);

nlohmann::json DesignJson(const DesignSpec& spec, const DesignResult& result,
                          const Candidate& chosen, const PointPrediction& with_curve,
                          const std::vector<Vector6d>& shares,
                          const std::optional<Verification>& verification);

}  // namespace vfe::experiments
