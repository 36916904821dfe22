#include "experiments/design/plan_search.h"

#include <nlopt.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <map>

#include "sim/drive_plan.h"

namespace vfe::experiments {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A candidate that cannot be scored: a large finite value keeps COBYLA's model finite.
constexpr double kPenalty = 1e3;
constexpr double kPi = M_PI;
// Outside the lot by less than this counts as inside (the path is sampled every 0.5 s).
constexpr double kAreaToleranceM = 0.5;
constexpr double kMinBlockS = 5.0;
constexpr double kMinSlalomAmplitudeM = 0.1;
constexpr double kMaxWeaveHz = 1.0;       // slalom: at most one steering cycle a second
constexpr double kMinWavelengthM = 10.0;  // a plan's shortest slalom (sim/drive_plan.h)
constexpr double kEdgeMarginM = 2.0;      // kept free at the lot's edges
constexpr int kShortenSteps = 8;
constexpr double kLengthenFactors[] = {1.25, 1.5, 2.0, 3.0};

// The drive time a plan that misses its targets by worst_ratio would need if sigma limited them
// (sigma falls as 1 / sqrt(time)); a plan that meets them, its own.
double ProjectedDuration(const Candidate& c) {
  const double miss = std::clamp(c.worst_ratio, 1.0, kPenalty);
  return c.duration_s * miss * miss;
}

double Lerp(double lo, double hi, double u) { return lo + (hi - lo) * std::clamp(u, 0.0, 1.0); }

int BlockParameters(BlockKind kind) {
  switch (kind) {
    case BlockKind::kFigureEight:
    case BlockKind::kCirclePair:
    case BlockKind::kLaneChange:
    case BlockKind::kBrakeCycle:
      return 3;
    case BlockKind::kSlalom:
      return 4;
    case BlockKind::kStraight:
      return 2;
    case BlockKind::kWeaveCourse:
      return 6;
  }
  return 0;
}

// The smallest u-turn radius at speed v: the lateral limit, and room for its join clothoids
// (sim/drive_plan.h: each covers max(v, 5) / (R kJoinCurvatureRatePerMS) m, and may take at most
// half of the u-turn's arc beside a slalom, pi R / 2).
double UTurnRadius(const DesignSpec& spec, double v) {
  const double clothoid =
      std::sqrt(2.0 * std::max(v, 5.0) / (sim::kJoinCurvatureRatePerMS * kPi)) * 1.01;
  return std::max({5.0, v * v / spec.limits.max_lateral_accel_mps2, clothoid});
}

// A slalom's wavelength and amplitude at its speed from two normalised parameters. Peak lateral
// acceleration of y = A sin(2 pi x / lambda) at speed v: A (2 pi v / lambda)^2. Wavelengths from
// the shortest a driver weaves (one a second, and at least a plan's 10 m) or the smallest amplitude
// keeps within the limit, to 100 m, on a log scale: short, small weaves (9-15 m, 0.1-0.2 m at 9-10
// m/s) excite roll rate, and with it the lever arm's y, most.
void WeaveShape(const DesignSpec& spec, double u_wavelength, double u_amplitude,
                sim::DriveSegment* s) {
  const double v = s->speed_mps, a_lat = spec.limits.max_lateral_accel_mps2;
  const double lambda_lo = std::max(
      {kMinWavelengthM, v / kMaxWeaveHz, 2.0 * kPi * v * std::sqrt(kMinSlalomAmplitudeM / a_lat)});
  const double lambda_hi = std::max(lambda_lo, 100.0);
  s->wavelength_m = lambda_lo * std::pow(lambda_hi / lambda_lo, u_wavelength);
  const double a_max = a_lat * std::pow(s->wavelength_m / (2.0 * kPi * v), 2);
  const double lateral_room = (spec.area.road ? spec.area.lane_width_m : spec.area.width_m / 4.0);
  s->amplitude_m =
      Lerp(kMinSlalomAmplitudeM,
           std::max(kMinSlalomAmplitudeM, std::min({a_max, lateral_room, 5.0})), u_amplitude);
}

// A weave course at speed v from u[0..4] (wavelength, amplitude, cycles per weave pass, the speed
// passes' top speed, their acceleration): five passes joined by u-turns turning left, right,
// right, left, so the turns balance (yaw apart from the lever arm's x, CONVENTIONS fact 2) and the
// passes lie 0, 2, 4, 2 and 0 u-turn radii across. The first, third and fifth weave (the body's
// roll rate: the lever arm's y); the second and fourth accelerate to the top speed and brake back
// (yaw's information grows with the speed squared, and braking pitches the body), or, with the top
// speed less than 1 m/s above v, cruise: a squat fitted from the speed passes carries the car's
// pitch gain under the drive resistance, which is not K_z's, into the pitch at cruise (the bench's
// car: 0.031 deg on the lot; docs/design.md, "Cruise passes"). The speed is in
// whole tenths, so that the driver's rounding (RoundedForDriver) keeps every pass and u-turn at one
// speed. The u-turns are the smallest the speed allows (UTurnRadius): the lot's shorter side
// holds four of them.
void WeaveCourseSegments(const DesignSpec& spec, double v, const double* u,
                         std::vector<sim::DriveSegment>* out) {
  v = std::max(std::floor(v * 10.0) / 10.0, std::ceil(spec.min_speed_mps * 10.0) / 10.0);
  sim::DriveSegment weave;
  weave.manoeuvre = sim::ManoeuvreKind::kSlalom;
  weave.speed_mps = v;
  WeaveShape(spec, u[0], u[1], &weave);
  weave.count = 2 + static_cast<int>(std::lround(6.0 * std::clamp(u[2], 0.0, 1.0)));
  sim::DriveSegment u_turn;
  u_turn.manoeuvre = sim::ManoeuvreKind::kUTurn;
  u_turn.speed_mps = v;
  u_turn.radius_m = UTurnRadius(spec, v);
  const double top = Lerp(v, spec.limits.max_speed_mps, u[3]);
  const double accel = Lerp(0.5, spec.limits.max_longitudinal_accel_mps2, u[4]);
  std::vector<sim::DriveSegment> speed_pass;
  if (top >= v + 1.0) {
    sim::DriveSegment faster;
    faster.manoeuvre = sim::ManoeuvreKind::kAccelerate;
    faster.speed_mps = top;
    faster.accel_mps2 = accel;
    sim::DriveSegment slower = faster;
    slower.manoeuvre = sim::ManoeuvreKind::kBrake;
    slower.speed_mps = v;
    speed_pass = {faster, slower};
  } else {  // a cruise at v, 2-8 s (u[4]): no squat to fit, so K_z stays at its prior
    sim::DriveSegment line;
    line.manoeuvre = sim::ManoeuvreKind::kStraight;
    line.speed_mps = v;
    line.duration_s = std::round(Lerp(2.0, 8.0, u[4]));
    speed_pass = {line};
  }
  const int turns[] = {1, -1, -1, 1};
  for (int pass = 0; pass < 5; ++pass) {
    if (pass % 2 == 0) {
      out->push_back(weave);
    } else {
      out->insert(out->end(), speed_pass.begin(), speed_pass.end());
    }
    if (pass < 4) {
      u_turn.direction = turns[pass];
      out->push_back(u_turn);
    }
  }
}

// The fastest weave course across the lot's shorter side: four u-turn radii at the lateral limit,
// and the 2.4 m its path reaches beyond them (the weaves' amplitude, the clothoids; measured on
// the lot at 8.8 m/s: 80.1 m for 77.6) less the area check's 0.5 m tolerance. A weave course's
// speed ranges up to it, so every course fits across; COBYLA, free to go faster, ended outside
// the lot (9.3 m/s, 4 R = 87 m) where the course at 8.8 m/s reaches every target.
double CourseFitSpeed(const DesignSpec& spec) {
  const double across = std::min(spec.area.length_m, spec.area.width_m) - 2.0;
  return std::min(spec.limits.max_speed_mps,
                  std::sqrt(spec.limits.max_lateral_accel_mps2 * std::max(across / 4.0, 5.0)));
}

// The largest turn radius the lot holds for a figure-eight (4 R x 2 R) or a circle (2 R x 2 R).
double MaxRadius(const DesignSpec& spec, bool figure_eight) {
  const double length = spec.area.length_m - 2.0 * kEdgeMarginM;
  const double width = spec.area.width_m - 2.0 * kEdgeMarginM;
  return figure_eight ? std::min(length / 4.0, width / 2.0) : std::min(length, width) / 2.0;
}

// The scored parameters: roll is never targeted, so it never counts.
std::vector<int> Targeted(const DesignSpec& spec) {
  std::vector<int> j;
  for (int k = 1; k < 6; ++k)
    if (std::isfinite(spec.target[k])) j.push_back(k);
  return j;
}

void Score(const DesignSpec& spec, Candidate* c) {
  const std::vector<int> j = Targeted(spec);
  const PointPrediction& p = c->prediction;
  const int n = static_cast<int>(j.size());
  Eigen::MatrixXd M(n, n);
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      const double cov = a == b ? p.covariance(j[a], j[a]) : p.covariance(j[a], j[b]);
      M(a, b) =
          (cov + p.bias[j[a]] * p.bias[j[b]]) /
          (spec.prediction_margin * spec.prediction_margin * spec.target[j[a]] * spec.target[j[b]]);
    }
  }
  c->worst_ratio = 0.0;
  for (int a = 0; a < n; ++a) {
    if (!p.determined[j[a]] || !std::isfinite(M(a, a))) {
      c->worst_ratio = kInf;
      c->criterion = kInf;
      return;
    }
    c->worst_ratio = std::max(c->worst_ratio, std::sqrt(M(a, a)));
  }
  switch (spec.criterion) {
    case DesignCriterion::kMinimax:
      c->criterion = c->worst_ratio;
      break;
    case DesignCriterion::kA:
      c->criterion = M.trace();
      break;
    case DesignCriterion::kD: {
      const double det = std::max(M.determinant(), 0.0);
      c->criterion = std::pow(det, 1.0 / n);
      break;
    }
    case DesignCriterion::kE:
      c->criterion = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().maxCoeff();
      break;
  }
}

// How far the planned path leaves the area at its best orientation (lot: any rotation, in 2.5 deg
// steps; road: along the road).
void FitArea(const DesignSpec& spec, const sim::DrivePlan& plan, Candidate* c) {
  const std::vector<sim::PlanSample> path = sim::SamplePlan(plan, 0.5);
  for (const sim::PlanSample& s : path) {
    if (!std::isfinite(s.x_m) || !std::isfinite(s.y_m)) {  // not a path: never inside
      c->area_excess_m = kInf;
      return;
    }
  }
  const double length = spec.area.road ? spec.area.straight_length_m : spec.area.length_m;
  const double width = spec.area.road ? 2.0 * spec.area.lane_width_m : spec.area.width_m;
  c->area_excess_m = kInf;
  const int steps = spec.area.road ? 1 : 72;
  for (int i = 0; i < steps; ++i) {
    const double angle = kPi * i / 72.0;
    const double cs = std::cos(angle), sn = std::sin(angle);
    double x_lo = kInf, x_hi = -kInf, y_lo = kInf, y_hi = -kInf;
    for (const sim::PlanSample& s : path) {
      const double x = cs * s.x_m - sn * s.y_m, y = sn * s.x_m + cs * s.y_m;
      x_lo = std::min(x_lo, x);
      x_hi = std::max(x_hi, x);
      y_lo = std::min(y_lo, y);
      y_hi = std::max(y_hi, y);
    }
    const double excess = std::max(0.0, x_hi - x_lo - length) + std::max(0.0, y_hi - y_lo - width);
    if (excess < c->area_excess_m) {
      c->area_excess_m = excess;
      c->area_rotation_rad = angle;
    }
  }
}

struct SearchState {
  const DesignSpec* spec;
  const std::vector<BlockKind>* blocks;
  bool projected = false;  // shortest mode: COBYLA minimises ProjectedDuration, not the time
  std::map<std::vector<double>, Candidate> cache;
  Candidate best;
  bool have_best = false;
  int evaluations = 0;

  const Candidate& At(const double* u, unsigned n) {
    std::vector<double> key(u, u + n);
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    ++evaluations;
    Candidate c = EvaluatePlan(*spec, RoundedForDriver(TemplateSegments(*spec, *blocks, key)));
    Keep(c);
    return cache.emplace(std::move(key), std::move(c)).first->second;
  }

  // What COBYLA minimises: the drive time or its projection (shortest mode, scaled by
  // max_duration_s) or the criterion (budget mode).
  double Objective(const Candidate& c) const {
    if (!c.valid) return kPenalty;
    return spec->time_budget_s > 0.0
               ? std::min(c.criterion, kPenalty)
               : (projected ? ProjectedDuration(c) : c.duration_s) / spec->max_duration_s;
  }
  // The constraints, <= 0 when met: the targets (shortest mode) or the budget, and the area.
  double TargetConstraint(const Candidate& c) const {
    if (!c.valid) return kPenalty;
    return spec->time_budget_s > 0.0 ? c.duration_s / spec->time_budget_s - 1.0
                                     : std::min(c.worst_ratio, kPenalty) - 1.0;
  }
  double AreaConstraint(const Candidate& c) const {
    return c.valid ? (c.area_excess_m - kAreaToleranceM) / 10.0 : kPenalty;
  }
  // Keeps c when it beats the best so far: feasible first, then the objective; among infeasible
  // ones the smaller constraint violation.
  void Keep(const Candidate& c) {
    const bool better =
        !have_best ||
        (c.Feasible(*spec) && (!best.Feasible(*spec) || Objective(c) < Objective(best))) ||
        (!c.Feasible(*spec) && !best.Feasible(*spec) && Violation(c) < Violation(best));
    if (better) {
      best = c;
      have_best = true;
    }
  }
  // How far c is from meeting both constraints (0: feasible).
  double Violation(const Candidate& c) const {
    return std::max(0.0, TargetConstraint(c)) + std::max(0.0, AreaConstraint(c));
  }
};

double ObjectiveFn(unsigned n, const double* u, double*, void* data) {
  auto* s = static_cast<SearchState*>(data);
  return s->Objective(s->At(u, n));
}

double TargetConstraintFn(unsigned n, const double* u, double*, void* data) {
  auto* s = static_cast<SearchState*>(data);
  return s->TargetConstraint(s->At(u, n));
}

double AreaConstraintFn(unsigned n, const double* u, double*, void* data) {
  auto* s = static_cast<SearchState*>(data);
  return s->AreaConstraint(s->At(u, n));
}

// The segments with every cruise's time (duration_s, or count for slalom and lane changes) scaled
// by f.
std::vector<sim::DriveSegment> ScaledCruises(std::vector<sim::DriveSegment> segments, double f) {
  for (sim::DriveSegment& s : segments) {
    if (!std::isnan(s.duration_s) && s.manoeuvre != sim::ManoeuvreKind::kStop) s.duration_s *= f;
    if (s.count > 0) s.count = std::max(1, static_cast<int>(std::lround(s.count * f)));
  }
  return segments;
}

// Shortest mode: COBYLA stops on its evaluation budget, often with every target met by a margin.
// Information grows with drive time, so the best feasible plan's cruises are shortened by
// bisection on a common factor (kShortenSteps predictions) while every target stays met.
void ShortenFeasible(const DesignSpec& spec, SearchState* state) {
  if (!state->best.Feasible(spec)) return;
  const std::vector<sim::DriveSegment> base = state->best.segments;
  double lo = 0.0, hi = 1.0;  // hi: feasible
  for (int step = 0; step < kShortenSteps; ++step) {
    const double f = 0.5 * (lo + hi);
    const Candidate c = EvaluatePlan(spec, RoundedForDriver(ScaledCruises(base, f)));
    ++state->evaluations;
    if (c.Feasible(spec)) {
      hi = f;
      state->Keep(c);
    } else {
      lo = f;
    }
  }
}

// Shortest mode: when the search ends without a plan that meets every target but with one inside
// the area, its cruises are lengthened by a common factor (kLengthenFactors, within
// max_duration_s) until one does: information grows with drive time, so the targets that sigma
// limits are reached by driving longer (a target below the bias is not).
void LengthenInfeasible(const DesignSpec& spec, SearchState* state) {
  if (state->best.Feasible(spec) || !state->best.valid ||
      state->best.area_excess_m > kAreaToleranceM)
    return;
  const std::vector<sim::DriveSegment> base = state->best.segments;
  for (const double f : kLengthenFactors) {
    const Candidate c = EvaluatePlan(spec, RoundedForDriver(ScaledCruises(base, f)));
    ++state->evaluations;
    if (!c.valid || c.duration_s > spec.max_duration_s) break;
    state->Keep(c);
    if (c.Feasible(spec)) return;
  }
}

// Where COBYLA starts: the middle of the cube, except for a slalom: short weaves at the lateral
// limit (the body's roll rate, which the lever arm's y needs, grows with the steering frequency
// and amplitude; a wavelength 0.18 of the way up the log scale, 15 m at 9.5 m/s), for a fifth of
// the block's time. From the middle (a 32 m weave for 32 s) COBYLA's 40 steps ended at 117 s on a
// proving ground whose straight holds the weave; from here the first run ends at 77 s in the
// release build and 113 s in the sanitizer build, whose rounding differs (docs/design.md, "Where
// the search starts").
//
// A weave course starts at the speed whose u-turns fill the lot's shorter side, short weaves at the
// lateral limit, 2 cycles a pass, speed passes half-way to the top speed at the longitudinal limit
// (on the lot: 8.8 m/s, 2 cycles of 10 m, 12 m/s; docs/design.md, "Weave courses"); the second run
// (`cruise_passes`) starts with cruise passes of 8 s instead, so that both kinds are searched (from
// the speed passes, COBYLA did not step below the 1 m/s where a pass becomes a cruise).
std::vector<double> StartPoint(const std::vector<BlockKind>& blocks, bool cruise_passes) {
  std::vector<double> u;
  for (BlockKind b : blocks) {
    if (b == BlockKind::kSlalom) {
      u.insert(u.end(), {0.5, 0.18, 1.0, 0.25});  // speed, wavelength, amplitude, duration
    } else if (b == BlockKind::kWeaveCourse) {
      // speed, wavelength, amplitude, cycles per pass, speed-pass speed, its acceleration
      u.insert(u.end(), {1.0, 0.18, 1.0, 0.0, cruise_passes ? 0.0 : 0.5, 1.0});
    } else {
      u.insert(u.end(), static_cast<std::size_t>(BlockParameters(b)), 0.5);
    }
  }
  return u;
}

// One COBYLA run from the start point; the best candidate is kept in `state`.
void RunCobyla(const DesignSpec& spec, SearchState* state) {
  const unsigned n = static_cast<unsigned>(ParameterCount(*state->blocks));
  nlopt_opt opt = nlopt_create(NLOPT_LN_COBYLA, n);
  const std::vector<double> lo(n, 0.0), hi(n, 1.0), step(n, 0.25);
  nlopt_set_lower_bounds(opt, lo.data());
  nlopt_set_upper_bounds(opt, hi.data());
  nlopt_set_min_objective(opt, ObjectiveFn, state);
  nlopt_add_inequality_constraint(opt, TargetConstraintFn, state, 1e-3);
  nlopt_add_inequality_constraint(opt, AreaConstraintFn, state, 1e-3);
  nlopt_set_maxeval(opt, spec.max_evaluations);
  nlopt_set_xtol_abs1(opt, 1e-3);
  nlopt_set_initial_step(opt, step.data());
  std::vector<double> u = StartPoint(*state->blocks, state->projected);
  double value = 0.0;
  nlopt_optimize(opt, u.data(), &value);
  nlopt_destroy(opt);
}

TemplateResult SearchTemplate(const DesignSpec& spec, const std::vector<BlockKind>& blocks) {
  SearchState state{&spec, &blocks, false, {}, {}, false, 0};
  RunCobyla(spec, &state);
  if (spec.time_budget_s <= 0.0) {
    // A second run minimises the projected time instead: the first follows the targets' boundary,
    // on which a figure-eight lap (30-50 s, the plan's coarsest step) is not traded against finer
    // blocks; the projection prices a plan that misses by a few per cent at the time it would
    // need, so COBYLA can cross the boundary. On the proving ground the first run ends at 77 s
    // (two laps and a weave), the second at 57 s (one lap and a weave); on the lot the first
    // finds the 73 s plan and the second 106 s (docs/design.md, "Two runs"). The scored plans are
    // shared: a candidate's scores do not depend on the objective.
    state.projected = true;
    RunCobyla(spec, &state);
    LengthenInfeasible(spec, &state);
    ShortenFeasible(spec, &state);
  }
  TemplateResult r;
  r.blocks = blocks;
  r.best = state.best;
  r.evaluations = state.evaluations;
  return r;
}

bool Allowed(const DesignSpec& spec, sim::ManoeuvreKind kind) {
  return std::find(spec.manoeuvres.begin(), spec.manoeuvres.end(), kind) != spec.manoeuvres.end();
}

bool BlockAllowed(const DesignSpec& spec, BlockKind kind) {
  using sim::ManoeuvreKind;
  const bool turns_fit = !spec.area.road;
  switch (kind) {
    case BlockKind::kFigureEight:
      return turns_fit && Allowed(spec, ManoeuvreKind::kFigureEight) &&
             MaxRadius(spec, true) >= std::max(5.0, std::pow(spec.min_speed_mps, 2) /
                                                        spec.limits.max_lateral_accel_mps2);
    case BlockKind::kCirclePair:
      return turns_fit && Allowed(spec, ManoeuvreKind::kCircle) &&
             MaxRadius(spec, false) >= std::max(5.0, std::pow(spec.min_speed_mps, 2) /
                                                         spec.limits.max_lateral_accel_mps2);
    case BlockKind::kSlalom:
      return Allowed(spec, ManoeuvreKind::kSlalom);
    case BlockKind::kLaneChange:
      return Allowed(spec, ManoeuvreKind::kLaneChange);
    case BlockKind::kStraight:
      return Allowed(spec, ManoeuvreKind::kStraight);
    case BlockKind::kBrakeCycle:
      return Allowed(spec, ManoeuvreKind::kStraight) && Allowed(spec, ManoeuvreKind::kBrake) &&
             Allowed(spec, ManoeuvreKind::kAccelerate);
    case BlockKind::kWeaveCourse:
      return turns_fit && Allowed(spec, ManoeuvreKind::kSlalom) &&
             Allowed(spec, ManoeuvreKind::kUTurn) && Allowed(spec, ManoeuvreKind::kBrake) &&
             Allowed(spec, ManoeuvreKind::kAccelerate) &&
             CourseFitSpeed(spec) >= spec.min_speed_mps &&
             4.0 * UTurnRadius(spec, spec.min_speed_mps) <=
                 std::min(spec.area.length_m, spec.area.width_m);
  }
  return false;
}

}  // namespace

const char* BlockName(BlockKind kind) {
  switch (kind) {
    case BlockKind::kFigureEight:
      return "figure-eight";
    case BlockKind::kCirclePair:
      return "circle pair";
    case BlockKind::kSlalom:
      return "slalom";
    case BlockKind::kLaneChange:
      return "lane changes";
    case BlockKind::kStraight:
      return "straight";
    case BlockKind::kBrakeCycle:
      return "brake-accelerate cycle";
    case BlockKind::kWeaveCourse:
      return "weave course";
  }
  return "";
}

int ClosestTemplate(const DesignResult& r) {
  int best = -1;
  for (std::size_t t = 0; t < r.templates.size(); ++t) {
    const Candidate& c = r.templates[t].best;
    if (!c.valid) continue;
    if (best < 0 || c.worst_ratio < r.templates[static_cast<std::size_t>(best)].best.worst_ratio)
      best = static_cast<int>(t);
  }
  return best;
}

bool Candidate::Feasible(const DesignSpec& spec) const {
  if (!valid || area_excess_m > kAreaToleranceM) return false;
  return spec.time_budget_s > 0.0 ? duration_s <= spec.time_budget_s + 1e-6 : worst_ratio <= 1.0;
}

std::vector<std::vector<BlockKind>> DesignTemplates(const DesignSpec& spec) {
  using B = BlockKind;
  // Turns at one or two speeds (two separate the tyres' slip from the lever arm's x, CONVENTIONS
  // fact 6), with or without a speed change (pitch under braking: K_z and the pitch centre).
  const std::vector<std::vector<B>> all = {
      {B::kFigureEight},
      {B::kFigureEight, B::kFigureEight},
      {B::kFigureEight, B::kBrakeCycle},
      {B::kFigureEight, B::kFigureEight, B::kBrakeCycle},
      {B::kCirclePair},
      {B::kCirclePair, B::kCirclePair},
      {B::kCirclePair, B::kBrakeCycle},
      {B::kSlalom},
      {B::kSlalom, B::kSlalom},
      {B::kSlalom, B::kBrakeCycle},
      {B::kLaneChange, B::kBrakeCycle},
      {B::kFigureEight, B::kSlalom},
      {B::kWeaveCourse},
  };
  std::vector<std::vector<B>> out;
  for (const std::vector<B>& t : all) {
    if (std::all_of(t.begin(), t.end(), [&](B b) { return BlockAllowed(spec, b); }))
      out.push_back(t);
  }
  return out;
}

int ParameterCount(const std::vector<BlockKind>& blocks) {
  int n = 0;
  for (BlockKind b : blocks) n += BlockParameters(b);
  return n;
}

std::vector<sim::DriveSegment> TemplateSegments(const DesignSpec& spec,
                                                const std::vector<BlockKind>& blocks,
                                                const std::vector<double>& u) {
  std::vector<sim::DriveSegment> out;
  std::size_t i = 0;
  const double a_lat = spec.limits.max_lateral_accel_mps2;
  const double a_long = spec.limits.max_longitudinal_accel_mps2;
  const double d_hi = spec.max_duration_s / static_cast<double>(blocks.size());
  int turn = 0;
  for (BlockKind b : blocks) {
    const double v = Lerp(spec.min_speed_mps, spec.limits.max_speed_mps, u[i++]);
    sim::DriveSegment s;
    s.speed_mps = v;
    switch (b) {
      case BlockKind::kFigureEight:
      case BlockKind::kCirclePair: {
        const bool eight = b == BlockKind::kFigureEight;
        const double r_lo = std::max(5.0, v * v / a_lat);
        s.radius_m = Lerp(r_lo, std::max(r_lo, MaxRadius(spec, eight)), u[i++]);
        const double lap_s = (eight ? 4.0 : 2.0) * kPi * s.radius_m / v;
        const double d = Lerp(std::max(kMinBlockS, lap_s), std::max(lap_s, d_hi), u[i++]);
        s.direction = turn++ % 2 == 0 ? 1 : -1;
        if (eight) {
          // Whole laps: a part lap leaves the turns unbalanced, which confounds yaw with the lever
          // arm's x (CONVENTIONS fact 2).
          s.manoeuvre = sim::ManoeuvreKind::kFigureEight;
          s.count = std::max(1, static_cast<int>(std::lround(d / lap_s)));
          out.push_back(s);
        } else {
          s.manoeuvre = sim::ManoeuvreKind::kCircle;
          s.duration_s = 0.5 * d;
          out.push_back(s);
          s.direction = -s.direction;
          out.push_back(s);
        }
        break;
      }
      case BlockKind::kSlalom: {
        s.manoeuvre = sim::ManoeuvreKind::kSlalom;
        WeaveShape(spec, u[i], u[i + 1], &s);
        i += 2;
        const double d = Lerp(kMinBlockS, d_hi, u[i++]);
        s.count = std::max(2, static_cast<int>(std::lround(d * v / s.wavelength_m)));
        s.direction = turn++ % 2 == 0 ? 1 : -1;
        out.push_back(s);
        break;
      }
      case BlockKind::kLaneChange: {
        s.manoeuvre = sim::ManoeuvreKind::kLaneChange;
        s.amplitude_m = spec.area.road ? spec.area.lane_width_m : 3.5;
        const double lambda_lo = std::max(20.0, 2.0 * kPi * v * std::sqrt(s.amplitude_m / a_lat));
        s.wavelength_m = Lerp(lambda_lo, std::max(lambda_lo, 150.0), u[i++]);
        const double d = Lerp(kMinBlockS, d_hi, u[i++]);
        s.count = std::max(1, static_cast<int>(std::lround(d * v / (2.0 * s.wavelength_m))));
        s.direction = turn++ % 2 == 0 ? 1 : -1;
        out.push_back(s);
        break;
      }
      case BlockKind::kStraight:
        s.manoeuvre = sim::ManoeuvreKind::kStraight;
        s.duration_s = Lerp(kMinBlockS, d_hi, u[i++]);
        out.push_back(s);
        break;
      case BlockKind::kWeaveCourse:
        // the block's speed parameter (u[i - 1], v above) over the speeds whose u-turns fit across
        // the area (CourseFitSpeed), not up to the limit
        WeaveCourseSegments(spec, Lerp(spec.min_speed_mps, CourseFitSpeed(spec), u[i - 1]), &u[i],
                            &out);
        i += 5;
        break;
      case BlockKind::kBrakeCycle: {
        // 3 s straight at v, brake to the low speed, accelerate back: pitch under braking
        const double low = std::max(spec.min_speed_mps, v * (1.0 - Lerp(0.2, 0.7, u[i++])));
        const double accel = Lerp(0.5, a_long, u[i++]);
        s.manoeuvre = sim::ManoeuvreKind::kStraight;
        s.duration_s = 3.0;
        out.push_back(s);
        sim::DriveSegment brake;
        brake.manoeuvre = sim::ManoeuvreKind::kBrake;
        brake.speed_mps = low;
        brake.accel_mps2 = accel;
        if (low < v - 0.5) out.push_back(brake);
        sim::DriveSegment go = brake;
        go.manoeuvre = sim::ManoeuvreKind::kAccelerate;
        go.speed_mps = v;
        if (low < v - 0.5) out.push_back(go);
        break;
      }
    }
  }
  return out;
}

std::vector<sim::DriveSegment> RoundedForDriver(std::vector<sim::DriveSegment> segments) {
  const auto round = [](double x, double step) {
    return std::isnan(x) ? x : std::round(x / step) * step;
  };
  for (sim::DriveSegment& s : segments) {
    // a turning cruise's speed and amplitude down, its radius and wavelength up: the lateral
    // acceleration stays within the limit
    const bool turn = !std::isnan(s.radius_m) || !std::isnan(s.wavelength_m);
    s.speed_mps = turn ? std::floor(s.speed_mps * 10.0) / 10.0 : round(s.speed_mps, 0.1);
    s.radius_m = std::ceil(s.radius_m * 10.0) / 10.0;
    s.amplitude_m = std::floor(s.amplitude_m * 20.0) / 20.0;
    s.accel_mps2 = round(s.accel_mps2, 0.1);
    s.wavelength_m = std::ceil(s.wavelength_m);
    if (!std::isnan(s.duration_s)) s.duration_s = std::ceil(s.duration_s - 1e-9);
  }
  return segments;
}

Experiment PlanExperiment(const DesignSpec& spec, const std::vector<sim::DriveSegment>& segments) {
  Experiment e = spec.experiment;
  sim::DriveConfig& drive = e.points[0].config.drive;
  drive.segments = segments;
  drive.duration_s = sim::DrivePlanDuration(segments, spec.limits);
  return e;
}

Candidate EvaluatePlan(const DesignSpec& spec, const std::vector<sim::DriveSegment>& segments) {
  Candidate c;
  c.segments = segments;
  try {
    const sim::DrivePlan plan = sim::BuildDrivePlan(segments, spec.limits);
    c.duration_s = plan.duration_s;
    FitArea(spec, plan, &c);
    c.prediction = PredictPoint(PlanExperiment(spec, segments), 0, 0.0, false);
    c.valid = c.prediction.status == Status::kConverged;
    if (!c.valid) c.error = std::string("noise-free solve ") + StatusName(c.prediction.status);
  } catch (const std::exception& e) {
    c.valid = false;
    c.error = e.what();
  }
  if (c.valid) Score(spec, &c);
  return c;
}

namespace {

// What sets parameter k's reported sigma on a plan (its largest source in the sigma budget, when
// it carries at least a third of the variance) and what would change it, as a clause for the
// reasons a target is not reached: "; its reported sigma is 69 % K_z held at its prior: speed
// changes (accelerate, brake) determine the squat".
std::string LimitingSource(const PointPrediction& p, int k) {
  const auto [largest, share] = LargestSigmaSource(p.reported_sigma_budget, k);
  if (largest < 0 || share < 1.0 / 3.0) return "";
  static const char* kRemedy[kSigmaSourceCount] = {
      "more excitation or drive time",
      "the priors (roll's: a roll reference, not more driving)",
      "the drive resistance's prior (a constant squat no drive separates from the pitch)",
      "turns at two speeds separate the tyre slip from the lever arm's x",
      "speed changes (accelerate, brake) determine the squat",
      "pitching (braking, bumps) determines the pitch centre",
      "turns at two speeds separate the cornering rise from the dive",
      "turns at two speeds separate the cornering dive from the rise",
      "turns both ways, with straights between them, determine the roll-axis shift",
      "the roll-centre height's prior (a measured height, not more driving)",
      "the tyres' saturation (a measured grip limit, not more driving)",
      "the slip's lag (turns held longer, at steady speed and steering)",
      "a better-known nominal lever arm, or turns both ways (which determine the lever arm)",
      "a level test area (a road's cross slope is a yaw offset no drive separates)",
      "a level test area, or a loop (a road's mean grade is a squat no drive separates)"};
  const bool held = IsHeldTermSource(largest);
  char text[256];
  std::snprintf(text, sizeof text, "; its reported sigma is %.0f %% %s%s: %s", 100.0 * share,
                SigmaSourceName(largest), held ? " held at its prior" : "", kRemedy[largest]);
  return text;
}

}  // namespace

DesignResult RunDesign(const DesignSpec& spec, const std::function<void(int, int)>& progress) {
  const std::vector<std::vector<BlockKind>> templates = DesignTemplates(spec);
  DesignResult result;
  result.templates.resize(templates.size());
  std::vector<std::exception_ptr> failed(templates.size());
  int done = 0;
  const long n = static_cast<long>(templates.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long t = 0; t < n; ++t) {
    try {
      result.templates[static_cast<std::size_t>(t)] =
          SearchTemplate(spec, templates[static_cast<std::size_t>(t)]);
    } catch (...) {
      failed[static_cast<std::size_t>(t)] = std::current_exception();
    }
#pragma omp critical(vfe_design_progress)
    {
      ++done;
      if (progress) progress(done, static_cast<int>(n));
    }
  }
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);

  // The feasible template with the best objective (the shortest, or the best criterion within the
  // budget); ties to the earlier template.
  for (std::size_t t = 0; t < result.templates.size(); ++t) {
    const Candidate& c = result.templates[t].best;
    if (!c.Feasible(spec)) continue;
    if (result.chosen < 0) {
      result.chosen = static_cast<int>(t);
      continue;
    }
    const Candidate& b = result.templates[static_cast<std::size_t>(result.chosen)].best;
    const bool better =
        spec.time_budget_s > 0.0 ? c.criterion < b.criterion : c.duration_s < b.duration_s;
    if (better) result.chosen = static_cast<int>(t);
  }
  if (result.chosen >= 0 && spec.time_budget_s > 0.0) {
    // Within a budget every target may still be missed: say which.
    const Candidate& b = result.templates[static_cast<std::size_t>(result.chosen)].best;
    if (b.worst_ratio <= 1.0) return result;
  } else if (result.chosen >= 0) {
    return result;
  }
  // Why a target is not reached: the smallest bias and RMSE any template's best got, and what
  // sets the reported sigma of the plan with that RMSE (LimitingSource).
  static const char* kNames[6] = {"roll",        "pitch",       "yaw",
                                  "lever arm x", "lever arm y", "lever arm z"};
  for (int k : Targeted(spec)) {
    double best_rmse = kInf, best_bias = kInf;
    const PointPrediction* best_plan = nullptr;
    for (const TemplateResult& t : result.templates) {
      if (!t.best.valid || !t.best.prediction.determined[k]) continue;
      if (t.best.prediction.rmse[k] < best_rmse) best_plan = &t.best.prediction;
      best_rmse = std::min(best_rmse, t.best.prediction.rmse[k]);
      best_bias = std::min(best_bias, std::abs(t.best.prediction.bias[k]));
    }
    const double target = spec.prediction_margin * spec.target[k];
    if (best_rmse <= target) continue;
    const double scale = k < 3 ? 180.0 / kPi : 1.0;
    const char* unit = k < 3 ? "deg" : "m";
    char text[512];
    if (!std::isfinite(best_rmse)) {
      std::snprintf(text, sizeof text,
                    "%s: not determined by any plan the allowed manoeuvres and area give",
                    kNames[k]);
    } else if (best_bias > target) {
      std::snprintf(text, sizeof text,
                    "%s: target %.3g %s (x prediction_margin %.2g) is below the systematic bias of "
                    "every plan tried (at least %.3g %s: NHC violations the estimator's model does "
                    "not capture; more driving does not remove them)",
                    kNames[k], spec.target[k] * scale, unit, spec.prediction_margin,
                    best_bias * scale, unit);
    } else {
      std::snprintf(text, sizeof text,
                    "%s: target %.3g %s (x prediction_margin %.2g) not reached within "
                    "max_duration_s = %.0f s, the limits and the area (best RMSE %.3g %s)",
                    kNames[k], spec.target[k] * scale, unit, spec.prediction_margin,
                    spec.max_duration_s, best_rmse * scale, unit);
    }
    result.unreachable.push_back(text + (best_plan ? LimitingSource(*best_plan, k) : ""));
  }
  if (result.unreachable.empty()) {
    // Every target is reached by some template's best plan, but not all by one.
    const int closest = ClosestTemplate(result);
    char text[256];
    std::snprintf(
        text, sizeof text,
        "no single plan reaches every target: each is reached by some plan tried, not "
        "all by one (the closest plan's largest RMSE / target is %.3g)",
        closest >= 0 ? result.templates[static_cast<std::size_t>(closest)].best.worst_ratio : kInf);
    result.unreachable.push_back(text);
  }
  return result;
}

}  // namespace vfe::experiments
