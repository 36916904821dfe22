// The search of `vfe design` (docs/design.md): drive-plan templates (a sequence of blocks: a
// figure-eight, a left-right circle pair, a slalom, lane changes, a straight, a brake-and-
// accelerate cycle, a weave course folded by u-turns) whose continuous parameters (speeds, radii,
// amplitudes, wavelengths, durations) NLopt's COBYLA (derivative-free, with inequality constraints;
// Powell 1994) searches, every candidate scored by vfe predict (experiments/sweep/predict.h) as the
// driver will drive it (RoundedForDriver: scoring the unrounded plan let the search settle on plans
// that rounding took off the targets, and gave shorter plans at 10 evaluations than at 40).
// Shortest mode: minimise the drive time subject to RMSE <= target for every targeted parameter and
// the path inside the area; budget mode: minimise the criterion subject to the time budget and the
// area. Templates are searched in parallel (OpenMP); each search is deterministic, so the design
// does not depend on the thread count.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "experiments/design/design_spec.h"
#include "experiments/sweep/predict.h"
#include "sim/drive_config.h"

namespace vfe::experiments {

enum class BlockKind {
  kFigureEight,
  kCirclePair,
  kSlalom,
  kLaneChange,
  kStraight,
  kBrakeCycle,
  kWeaveCourse,
};
const char* BlockName(BlockKind kind);

// One scored plan.
struct Candidate {
  std::vector<sim::DriveSegment> segments;
  double duration_s = 0.0;
  PointPrediction prediction;
  double criterion = 0.0;    // of the spec's criterion (lower is better)
  double worst_ratio = 0.0;  // the largest RMSE / target over the targeted parameters
  // how far the path leaves the area, m (0: inside); the lot's best orientation
  double area_excess_m = 0.0;
  double area_rotation_rad = 0.0;  // the path rotated by this fits the lot best
  bool valid = false;              // the plan could be built and predicted
  std::string error;               // why not
  // Meets the constraints: inside the area, and every target (shortest mode) or the budget.
  bool Feasible(const DesignSpec& spec) const;
};

struct TemplateResult {
  std::vector<BlockKind> blocks;
  Candidate best;
  int evaluations = 0;
};

struct DesignResult {
  std::vector<TemplateResult> templates;  // every template searched, in template order
  int chosen = -1;                        // index into templates; -1: none feasible
  // Per targeted parameter the template that came closest could not reach: why, in words.
  std::vector<std::string> unreachable;
};

// The valid template whose best plan has the smallest largest RMSE / target (-1: none valid).
int ClosestTemplate(const DesignResult& r);

// The templates the spec's allowed manoeuvres and area allow, in a fixed order.
std::vector<std::vector<BlockKind>> DesignTemplates(const DesignSpec& spec);

// The plan of a template at normalised parameters u (each in [0, 1], ParameterCount of them).
int ParameterCount(const std::vector<BlockKind>& blocks);
std::vector<sim::DriveSegment> TemplateSegments(const DesignSpec& spec,
                                                const std::vector<BlockKind>& blocks,
                                                const std::vector<double>& u);

// Scores one plan (prediction without its curve).
Candidate EvaluatePlan(const DesignSpec& spec, const std::vector<sim::DriveSegment>& segments);

// The whole search; progress(done, total) after each template.
DesignResult RunDesign(const DesignSpec& spec,
                       const std::function<void(int, int)>& progress = nullptr);

// The plan with numbers a driver can follow: speeds to 0.1 m/s (down on turns, whose radii go up
// to 0.1 m), weave amplitudes down to 0.05 m (a 0.1 m step put the lateral limit's 0.15-0.2 m
// weaves at 0.1), accelerations to 0.1, wavelengths to 1 m, durations up to whole
// seconds.
std::vector<sim::DriveSegment> RoundedForDriver(std::vector<sim::DriveSegment> segments);

// The experiment of a plan: the spec's experiment with the plan as its drive.
Experiment PlanExperiment(const DesignSpec& spec, const std::vector<sim::DriveSegment>& segments);

}  // namespace vfe::experiments
