#include "experiments/design/design_output.h"

#include <toml++/toml.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "experiments/io/json_numbers.h"
#include "experiments/results/drive_clustered_mean.h"
#include "experiments/results/results_file.h"
#include "experiments/sweep/drive_segments_toml.h"
#include "experiments/sweep/monte_carlo.h"
#include "sim/drive_plan.h"
#include "sim/drive_simulator.h"
#include "sim/imu_model.h"
#include "sim/random_stream.h"

namespace vfe::experiments {
namespace {

constexpr const char* kNamesV[6] = {"roll",          "pitch",         "yaw",
                                    "lever_arm_x_V", "lever_arm_y_V", "lever_arm_z_V"};

toml::table SegmentTable(const nlohmann::json& j) {
  toml::table t;
  for (const auto& [key, value] : j.items()) {
    if (value.is_string())
      t.insert(key, value.get<std::string>());
    else if (value.is_number_integer())
      t.insert(key, value.get<std::int64_t>());
    else
      t.insert(key, value.get<double>());
  }
  return t;
}

}  // namespace

std::string PlanExperimentToml(const DesignSpec& spec,
                               const std::vector<sim::DriveSegment>& segments,
                               std::int64_t trials) {
  toml::table root = toml::parse(spec.experiment.text, spec.experiment.source);
  root.insert_or_assign("name", spec.experiment.name + "_design");
  root.insert_or_assign("description", "designed by vfe design from " + spec.source);
  root.insert_or_assign("trials", trials);
  root.erase("sweep");
  toml::table* drive = root["drive"].as_table();
  if (drive == nullptr) {
    root.insert("drive", toml::table{});
    drive = root["drive"].as_table();
  }
  drive->erase("manoeuvre");
  drive->erase("duration_s");
  toml::array tables;
  for (const nlohmann::json& s : DriveSegmentsJson(segments)) tables.push_back(SegmentTable(s));
  drive->insert_or_assign("segments", std::move(tables));
  std::ostringstream out;
  out << "# Designed by `vfe design " << spec.source << "` (docs/design.md): the car, IMU, "
      << "mountings, nominal and\n# estimator of " << spec.experiment_path
      << ", driven through the designed plan. Run it: vfe sweep THIS_FILE -o out.h5\n"
      << toml::toml_formatter(root) << "\n";
  return out.str();
}

std::vector<Vector6d> SegmentInformationShares(const DesignSpec& spec,
                                               const std::vector<sim::DriveSegment>& segments) {
  const Experiment e = PlanExperiment(spec, segments);
  const PointConfig& config = e.points[0].config;
  const sim::DrivePlan plan = sim::BuildDrivePlan(segments, spec.limits);
  const sim::Drive drive =
      sim::SimulateDrive(config.drive, sim::StreamSeed(e.seed, 0, 0, sim::RandomPurpose::kDrive));
  sim::ImuErrorModel clean = config.imu;
  clean.enabled = false;
  const sim::Mounting truth = MeanMounting(config.mounting);
  const ImuLog log = sim::MakeImuLog(drive, truth, clean, e.seed, 0, 0);
  EstimatorOptions options = ResolvedEstimatorOptions(config);
  options.noise_free_input = true;
  options.nominal_l_B = truth.l_B;
  if (config.nominal.mode != NominalMode::kNone) options.nominal_R_VB = truth.R_VB;
  // The noise-only variances in V, none when the solve is not usable.
  const auto noise_variance = [&](const ImuLog& l) -> std::optional<Vector6d> {
    const NoiseFreeSolve d = SolveNoiseFree(options, l, truth);
    if (!d.summary.IsSolutionUsable()) return std::nullopt;
    return Vector6d(d.noise_covariance_V.diagonal());
  };
  const std::optional<Vector6d> all = noise_variance(log);
  std::vector<Vector6d> shares;
  for (const sim::SegmentSpan& span : plan.spans) {
    ImuLog without;
    const double t0 = log.empty() ? 0.0 : log.front().t;
    for (const ImuSample& s : log) {
      const double t = s.t - t0;
      if (t < span.begin_s || t >= span.end_s) without.push_back(s);
    }
    const std::optional<Vector6d> rest =
        without.size() > 20 ? noise_variance(without) : std::nullopt;
    Vector6d share = Vector6d::Zero();
    for (int k = 0; k < 6; ++k) {
      if (!all || !std::isfinite((*all)[k])) continue;
      share[k] = (!rest || !std::isfinite((*rest)[k]) || !((*rest)[k] > 0.0))
                     ? 1.0
                     : std::clamp(1.0 - (*all)[k] / (*rest)[k], 0.0, 1.0);
    }
    shares.push_back(share);
  }
  return shares;
}

std::vector<std::string> InstructionCard(const std::vector<sim::DriveSegment>& segments,
                                         const sim::VehicleLimits& limits) {
  const sim::DrivePlan plan = sim::BuildDrivePlan(segments, limits);
  std::vector<std::string> lines;
  for (const sim::SegmentSpan& span : plan.spans) {
    char head[96];
    std::snprintf(head, sizeof head, "%zu. %.0f-%.0f s: ", span.index + 1, span.begin_s,
                  span.end_s);
    lines.push_back(head + sim::DescribeSegment(segments[span.index]));
  }
  return lines;
}

Verification VerifyFromResults(const std::string& results_path) {
  const ResultsContents contents = ReadResults(results_path);
  Verification v;
  v.results_path = results_path;
  v.trials = static_cast<std::int64_t>(contents.rows.size());
  Vector6d sum = Vector6d::Zero(), square = Vector6d::Zero();
  std::array<std::vector<double>, 6> errors;
  std::vector<std::int64_t> drives;
  for (const TrialRow& row : contents.rows) {
    if (!row.Usable()) continue;
    Vector6d e;
    e << row.error.head<3>(), row.lever_arm_error_V;
    sum += e;
    square += e.cwiseProduct(e);
    for (int k = 0; k < 6; ++k) errors[static_cast<std::size_t>(k)].push_back(e[k]);
    drives.push_back(row.drive_index);
    ++v.usable;
  }
  if (v.usable < 2) return v;
  const double n = static_cast<double>(v.usable);
  v.bias = sum / n;
  v.rmse = (square / n).cwiseSqrt();
  v.spread = ((square - n * v.bias.cwiseProduct(v.bias)) / (n - 1.0)).cwiseMax(0.0).cwiseSqrt();
  // Over the drives, the independent units (trials share a drive's NHC violations).
  for (int k = 0; k < 6; ++k)
    v.bias_se[k] = DriveClusteredMean(errors[static_cast<std::size_t>(k)], drives).standard_error;
  return v;
}

nlohmann::json DesignJson(const DesignSpec& spec, const DesignResult& result,
                          const Candidate& chosen, const PointPrediction& with_curve,
                          const std::vector<Vector6d>& shares,
                          const std::optional<Verification>& verification) {
  const sim::DrivePlan plan = sim::BuildDrivePlan(chosen.segments, spec.limits);
  nlohmann::json segments = DriveSegmentsJson(chosen.segments);
  for (std::size_t s = 0; s < plan.spans.size(); ++s) {
    segments[s]["begin_s"] = plan.spans[s].begin_s;
    segments[s]["end_s"] = plan.spans[s].end_s;
    segments[s]["information_share"] = VectorJson(shares[s]);
  }
  // The path rotated into the area's frame (its best orientation), with its segment per sample.
  nlohmann::json path = {{"x_m", nlohmann::json::array()},
                         {"y_m", nlohmann::json::array()},
                         {"segment", nlohmann::json::array()}};
  const double cs = std::cos(chosen.area_rotation_rad), sn = std::sin(chosen.area_rotation_rad);
  for (const sim::PlanSample& p : sim::SamplePlan(plan, 0.5)) {
    path["x_m"].push_back(cs * p.x_m - sn * p.y_m);
    path["y_m"].push_back(sn * p.x_m + cs * p.y_m);
    path["segment"].push_back(p.segment);
  }
  nlohmann::json times = nlohmann::json::array(), sigmas = nlohmann::json::array();
  for (const ConvergencePoint& c : with_curve.sigma_vs_time) {
    times.push_back(c.drive_time_s);
    sigmas.push_back(VectorJson(c.sigma_V));
  }
  nlohmann::json templates = nlohmann::json::array();
  for (const TemplateResult& t : result.templates) {
    nlohmann::json blocks = nlohmann::json::array();
    for (BlockKind b : t.blocks) blocks.push_back(BlockName(b));
    templates.push_back({{"blocks", blocks},
                         {"evaluations", t.evaluations},
                         {"feasible", t.best.Feasible(spec)},
                         {"drive_duration_s", t.best.duration_s},
                         {"worst_rmse_over_target", std::isfinite(t.best.worst_ratio)
                                                        ? nlohmann::json(t.best.worst_ratio)
                                                        : nlohmann::json(nullptr)},
                         {"segments", DriveSegmentsJson(t.best.segments)},
                         {"error", t.best.error}});
  }
  nlohmann::json j = {
      {"design", spec.source},
      {"experiment", spec.experiment_path},
      {"criterion", DesignCriterionName(spec.criterion)},
      {"mode", spec.time_budget_s > 0.0 ? "budget" : "shortest"},
      {"time_budget_s", spec.time_budget_s},
      {"reached", result.unreachable.empty()},
      {"unreachable", result.unreachable},
      {"names", kNamesV},
      {"target", VectorJson(spec.target)},
      {"prediction_margin", spec.prediction_margin},
      {"drive_duration_s", chosen.duration_s},
      {"predicted",
       {{"sigma", VectorJson(chosen.prediction.sigma)},
        {"bias", VectorJson(chosen.prediction.bias)},
        {"rmse", VectorJson(chosen.prediction.rmse)},
        {"determined", chosen.prediction.determined}}},
      {"criterion_value", chosen.criterion},
      {"segments", segments},
      {"instruction_card", InstructionCard(chosen.segments, spec.limits)},
      {"area",
       {{"kind", spec.area.road ? "road" : "lot"},
        {"length_m", spec.area.road ? spec.area.straight_length_m : spec.area.length_m},
        {"width_m", spec.area.road ? 2.0 * spec.area.lane_width_m : spec.area.width_m},
        {"excess_m", chosen.area_excess_m}}},
      {"limits",
       {{"max_speed_mps", spec.limits.max_speed_mps},
        {"min_speed_mps", spec.min_speed_mps},
        {"max_lateral_accel_mps2", spec.limits.max_lateral_accel_mps2},
        {"max_longitudinal_accel_mps2", spec.limits.max_longitudinal_accel_mps2}}},
      {"path", path},
      {"sigma_vs_time", {{"drive_time_s", times}, {"sigma", sigmas}}},
      {"templates", templates},
  };
  if (verification) {
    j["verification"] = {{"trials", verification->trials},
                         {"usable", verification->usable},
                         {"results", verification->results_path},
                         {"rmse", VectorJson(verification->rmse)},
                         {"spread", VectorJson(verification->spread)},
                         {"bias", VectorJson(verification->bias)},
                         {"bias_se", VectorJson(verification->bias_se)}};
  }
  return j;
}

}  // namespace vfe::experiments
